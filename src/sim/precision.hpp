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
// EnmpcParams or to an objective changes its size and stops the build here until it is copied.
static_assert(sizeof(EnmpcParams<double>) == 208 && sizeof(PaperObjective<double>) == 32 &&
                  sizeof(TradeoffObjective<double>) == 32,
              "EnmpcParams changed: copy the new fields in with_scalar() and in the C interface "
              "(include/enmpc/enmpc.h, src/capi/enmpc_c.cpp), then update these sizes");

template <typename Scalar>
EnmpcParams<Scalar> with_scalar(const EnmpcParams<double>& p) {
  EnmpcParams<Scalar> q;
  q.Ts = Scalar(p.Ts);
  q.control_horizon = p.control_horizon;
  q.step_multiples = p.step_multiples;
  q.prediction_steps = p.prediction_steps;
  q.Q = Scalar(p.Q);
  for (int j = 0; j < kMaxControlHorizon; ++j) q.P[j] = Scalar(p.P[j]);
  q.flux_max = Scalar(p.flux_max);
  q.current_max = Scalar(p.current_max);
  q.load_knowledge = p.load_knowledge;
  q.reference_preview = p.reference_preview;
  q.computation_delay = p.computation_delay;
  q.node_budget = p.node_budget;
  q.current_weight = Scalar(p.current_weight);
  q.neutral_point_weight = Scalar(p.neutral_point_weight);
  if (const PaperObjective<double>* o = p.paper_objective())
    q.objective = PaperObjective<Scalar>{Scalar(o->Pi), Scalar(o->K), Scalar(o->integral_limit),
                                         Scalar(o->flux_weight)};
  if (const TradeoffObjective<double>* o = p.tradeoff_objective())
    q.objective = TradeoffObjective<Scalar>{Scalar(o->flux_weight), Scalar(o->flux_reference),
                                            Scalar(o->load_observer_time), Scalar(o->offset_time)};
  q.flux_reference_rule = p.flux_reference_rule;
  q.loss_minimising_flux = {Scalar(p.loss_minimising_flux.flux_min),
                            Scalar(p.loss_minimising_flux.flux_max),
                            Scalar(p.loss_minimising_flux.time_constant)};
  return q;
}

}  // namespace enmpc::sim
