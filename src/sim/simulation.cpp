#include "simulation.hpp"

#include <chrono>

#include <fmt/format.h>

#include "enmpc/control/enmpc.hpp"
#include "enmpc/estimation/voltage_model_flux_estimator.hpp"
#include "plant.hpp"

namespace enmpc::sim {

SimulationResult simulate(const Scenario& scenario) {
  const EnmpcParams<double>& params = scenario.controller;
  const double Ts = params.Ts;
  const long steps = step_count(scenario);

  Plant plant(scenario.plant, scenario.plant_substeps);
  Enmpc<double> controller(params);
  VoltageModelFluxEstimator<double> estimator(params.model, Ts);  // nominal parameters (eq 15)
  estimator.reset({plant.state().i_alpha, plant.state().i_beta});
  const auto voltages = voltage_table(params.vdc);

  SimulationResult result;
  result.rows.reserve(static_cast<std::size_t>(steps));
  result.controller_ns.reserve(static_cast<std::size_t>(steps));
  SwitchIndex previous = controller.applied();

  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * Ts;
    const LimState<double>& x = plant.state();
    const AlphaBeta<double> lambda_est = estimator.secondary_flux();
    const double load = scenario.load(t);

    EnmpcInput<double> input;
    input.measured = x;
    if (scenario.flux_source == FluxSource::kEstimated) {
      input.measured.lambda_alpha = lambda_est.alpha;
      input.measured.lambda_beta = lambda_est.beta;
    }
    input.load_force = load;
    for (int i = 0; i < controller.reference_count(); ++i)
      input.w[i] = scenario.reference(t + controller.reference_time(i) * Ts);

    const auto started = std::chrono::steady_clock::now();
    const EnmpcDecision<double> decision = controller.step(input);
    const auto finished = std::chrono::steady_clock::now();
    result.controller_ns.push_back(
        std::chrono::duration_cast<std::chrono::nanoseconds>(finished - started).count());
    result.nodes += decision.nodes;

    const SwitchIndex applied = controller.applied();
    result.leg_transitions += transitions(previous, applied);
    result.state_changes += applied != previous;
    previous = applied;

    result.rows.push_back({t, input.w[0], x, lambda_est, kSwitchStates[applied],
                           electromagnetic_force(plant.coefficients(), x), load});

    if (!plant.advance(voltages[applied], load, Ts)) {
      result.failed = true;
      result.failure =
          fmt::format("plant state became non-finite between t = {:.6f} s and {:.6f} s", t, t + Ts);
      break;
    }
    result.peak_flux = std::max(result.peak_flux, plant.peak_flux());
    result.peak_current = std::max(result.peak_current, plant.peak_current());
    result.constraint_violations +=
        plant.peak_flux() > params.flux_max || plant.peak_current() > params.current_max;
    estimator.update(voltages[applied], {plant.state().i_alpha, plant.state().i_beta});
  }
  result.infeasible_steps = controller.infeasible_steps();
  result.fault_steps = controller.fault_steps();
  return result;
}

}  // namespace enmpc::sim
