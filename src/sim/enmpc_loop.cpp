// ENMPC in the loop of Fig. 2: flux estimator (eq 15) feeding the controller.

#include "enmpc_loop.hpp"

namespace enmpc::sim {

EnmpcLoop::EnmpcLoop(const Scenario& scenario)
    : reference_(scenario.reference),
      flux_source_(scenario.flux_source),
      estimator_(scenario.flux_estimator, scenario.controller.model, scenario.controller.Ts,
                 scenario.vdc, scenario.flux_crossover) {
  EnmpcParams<double> params = scenario.controller;
  params.vdc = scenario.vdc;  // the controller knows the DC link
  controller_.configure(params);
}

SwitchingPattern<double> EnmpcLoop::step(double t, const LimState<double>& plant, double load) {
  const double Ts = controller_.params().Ts;
  EnmpcInput<double> input;
  input.measured = plant;
  if (flux_source_ == FluxSource::kEstimated) {
    const AlphaBeta<double> flux = estimator_.secondary_flux();
    input.measured.lambda_alpha = flux.alpha;
    input.measured.lambda_beta = flux.beta;
  }
  input.load_force = load;
  for (int i = 0; i < controller_.reference_count(); ++i)
    input.w[i] = reference_(t + controller_.reference_time(i) * Ts);
  nodes_ += controller_.step(input).nodes;
  return SwitchingPattern<double>::hold(controller_.applied(), Ts);
}

void EnmpcLoop::observe(const SwitchingPattern<double>& applied, const LimState<double>& plant) {
  estimator_.update(applied, plant);
}

LoopCounters EnmpcLoop::counters() const {
  return {controller_.infeasible_steps(), controller_.fault_steps(), nodes_,
          controller_.budget_exhausted_steps()};
}

}  // namespace enmpc::sim
