// ENMPC in the loop of Fig. 2: flux estimator (eq 15) feeding the controller.

#include "enmpc_loop.hpp"

#include "precision.hpp"

namespace enmpc::sim {

template <typename Scalar>
BasicEnmpcLoop<Scalar>::BasicEnmpcLoop(const Scenario& scenario)
    : period_(scenario.controller.Ts),
      reference_(scenario.reference),
      flux_source_(scenario.flux_source),
      estimator_(scenario.flux_estimator, scenario.controller_model, scenario.controller.Ts,
                 scenario.vdc, scenario.flux_crossover) {
  EnmpcParams<double> params = scenario.controller;
  params.current_weight = scenario.current_weight;  // Q_i: one setting for every machine
  // The controller knows its model of the motor and the DC link.
  controller_.configure(with_scalar<Scalar>(params),
                        LimMachine<Scalar>(with_scalar<Scalar>(scenario.controller_model)),
                        TwoLevelConverter<Scalar>({Scalar(scenario.vdc)}));
}

template <typename Scalar>
SwitchingPattern<double> BasicEnmpcLoop<Scalar>::step(double t, const LimState<double>& plant,
                                                      double load) {
  // Measurements and references reach the controller rounded to its arithmetic.
  EnmpcInput<Scalar> input;
  input.measured = {Scalar(plant.i_alpha), Scalar(plant.i_beta), Scalar(plant.lambda_alpha),
                    Scalar(plant.lambda_beta), Scalar(plant.v)};
  if (flux_source_ == FluxSource::kEstimated) {
    const AlphaBeta<Scalar> flux = estimator_.secondary_flux();
    input.measured.lambda_alpha = flux.alpha;
    input.measured.lambda_beta = flux.beta;
  }
  input.load = Scalar(load);
  for (int i = 0; i < controller_.reference_count(); ++i)
    input.w[i] = Scalar(reference_(t + controller_.reference_time(i) * period_));
  if (probe_) probe_->before_step(input, controller_.integral_error(), controller_.applied());
  controller_.step(input);
  return SwitchingPattern<double>::hold(controller_.applied(), period_);
}

template <typename Scalar>
void BasicEnmpcLoop<Scalar>::observe(const SwitchingPattern<double>& applied,
                                     const LimState<double>& plant) {
  estimator_.update(applied, plant);
}

template <typename Scalar>
AlphaBeta<double> BasicEnmpcLoop<Scalar>::secondary_flux_estimate() const {
  const AlphaBeta<Scalar> flux = estimator_.secondary_flux();
  return {double(flux.alpha), double(flux.beta)};
}

template <typename Scalar>
LoopCounters BasicEnmpcLoop<Scalar>::counters() const {
  const StepCounters c = controller_.counters();
  return {c.infeasible_steps, c.fault_steps, c.nodes, c.budget_exhausted_steps};
}

template class BasicEnmpcLoop<double>;
template class BasicEnmpcLoop<float>;

}  // namespace enmpc::sim
