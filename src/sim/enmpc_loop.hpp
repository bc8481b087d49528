#pragma once
// ENMPC (control/enmpc.hpp) as the simulator runs it: the settings a run resolves
// (controllers/enmpc.cpp), and the paper's loop on the LIM and the two-level inverter that
// `enmpc rt` times and recorded_steps.hpp records. Every ENMPC run goes through the one loop
// adapter of core controllers, controller_loop.hpp.

#include "closed_loop.hpp"
#include "controller_loop.hpp"
#include "enmpc/control/enmpc.hpp"
#include "flux_estimator.hpp"
#include "precision.hpp"
#include "scenario.hpp"

namespace enmpc::sim {

// What an ENMPC run resolves: its settings with the run's limits (Q_np included, read on a
// converter with a neutral point); the machine model it predicts with on the LIM family and the
// dc link it measures (the machine and converter models of Enmpc::configure); where its flux
// comes from; its arithmetic.
struct EnmpcSettings {
  EnmpcParams<double> params;
  LimParameters<double> model{};  // the nominal LIM-structured model (Table 2 for the LIM)
  double vdc = 400.0;             // [V]
  FluxSource flux_source = FluxSource::kEstimated;
  EstimatorSettings estimator;
  ControllerPrecision precision = ControllerPrecision::kDouble;
};

// The resolved settings of a run's ENMPC (a validated run whose controller is ENMPC).
EnmpcSettings enmpc_settings(const Scenario& scenario);

// The paper's controller in `Scalar` arithmetic, configured from `settings`.
template <typename Scalar>
LimEnmpc<Scalar> make_lim_enmpc(const EnmpcSettings& settings) {
  LimEnmpc<Scalar> controller;
  controller.configure(with_scalar<Scalar>(settings.params),
                       LimMachine<Scalar>(with_scalar<Scalar>(settings.model)),
                       TwoLevelConverter<Scalar>({Scalar(settings.vdc)}));
  return controller;
}

// Sees what the paper's controller is given at each step (its E(k) of eq 14 and u(k-1) are
// the controller's at that moment).
using EnmpcInputProbe = StepProbe<LimEnmpc<double>>;
using EnmpcLoop = ControllerLoop<LimMachine<double>, TwoLevelConverter<double>, LimEnmpc<double>>;

// The paper's loop for a validated run of ENMPC on the LIM and the two-level inverter, with
// `probe` (not owned; nullptr for none) on the controller.
LimClosedLoop make_lim_enmpc_loop(const Scenario& scenario, EnmpcInputProbe* probe = nullptr);

}  // namespace enmpc::sim
