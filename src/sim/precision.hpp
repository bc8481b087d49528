#pragma once
// The arithmetic a controller runs in (double on a PC, float on a microcontroller without a
// double-precision FPU), and the conversion of its settings from the scenario's doubles.

#include "enmpc/control/enmpc_params.hpp"
#include "enmpc/model/lim_parameters.hpp"

namespace enmpc::sim {

enum class ControllerPrecision { kDouble, kFloat };

template <typename Scalar>
LimParameters<Scalar> with_scalar(const LimParameters<double>& p) {
  LimParameters<Scalar> q;
  q.Rs = Scalar(p.Rs);
  q.Rr = Scalar(p.Rr);
  q.Ls = Scalar(p.Ls);
  q.Lr = Scalar(p.Lr);
  q.Lm = Scalar(p.Lm);
  q.h = Scalar(p.h);
  q.M = Scalar(p.M);
  q.D = Scalar(p.D);
  q.np = Scalar(p.np);
  return q;
}

// Every field is copied by name below (and in src/capi/enmpc_c.cpp): a field added to
// EnmpcParams changes its size and stops the build here until it is copied too.
// (The trade-off formulation's fields are copied here but not in the C interface, which runs
// objective (13) with their defaults: docs/TRADEOFF.md; nor is current_weight, Q_i, whose
// default 0 leaves objective (13) as printed.)
static_assert(sizeof(EnmpcParams<double>) == 224,
              "EnmpcParams changed: copy the new fields in with_scalar() and in the C interface "
              "(include/enmpc/enmpc.h, src/capi/enmpc_c.cpp), then update this size");

template <typename Scalar>
EnmpcParams<Scalar> with_scalar(const EnmpcParams<double>& p) {
  EnmpcParams<Scalar> q;
  q.Ts = Scalar(p.Ts);
  q.control_horizon = p.control_horizon;
  q.step_multiples = p.step_multiples;
  q.prediction_steps = p.prediction_steps;
  q.Q = Scalar(p.Q);
  q.Pi = Scalar(p.Pi);
  q.K = Scalar(p.K);
  for (int j = 0; j < kMaxControlHorizon; ++j) q.P[j] = Scalar(p.P[j]);
  q.integral_limit = Scalar(p.integral_limit);
  q.flux_max = Scalar(p.flux_max);
  q.current_max = Scalar(p.current_max);
  q.integral_prediction = p.integral_prediction;
  q.load_knowledge = p.load_knowledge;
  q.reference_preview = p.reference_preview;
  q.computation_delay = p.computation_delay;
  q.node_budget = p.node_budget;
  q.formulation = p.formulation;
  q.flux_weight = Scalar(p.flux_weight);
  q.flux_reference = Scalar(p.flux_reference);
  q.flux_time = Scalar(p.flux_time);
  q.terminal_weight = Scalar(p.terminal_weight);
  q.cost_to_go_time = Scalar(p.cost_to_go_time);
  q.load_observer_time = Scalar(p.load_observer_time);
  q.offset_time = Scalar(p.offset_time);
  q.current_weight = Scalar(p.current_weight);
  q.neutral_point_weight = Scalar(p.neutral_point_weight);
  return q;
}

}  // namespace enmpc::sim
