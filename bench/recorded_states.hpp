#pragma once
// Controller inputs recorded from a closed-loop run (Fig. 2: plant, inverter, flux estimator,
// ENMPC), so that benchmarks and tests can replay real states of the paper's experiments.

#include <vector>

#include "enmpc/control/enmpc.hpp"
#include "enmpc/estimation/voltage_model_flux_estimator.hpp"
#include "sim/plant.hpp"
#include "sim/scenario.hpp"

namespace enmpc::bench {

// What the controller saw at one instant k, and its own state just before deciding.
struct RecordedStep {
  EnmpcInput<double> input;
  double integral_error;  // E(k) of eq (14)
  SwitchIndex previous;   // u(k-1)
};

// The controller settings a scenario runs with: its Vdc is the inverter's (sim::Scenario).
inline EnmpcParams<double> controller_params(const sim::Scenario& scenario) {
  EnmpcParams<double> params = scenario.controller;
  params.vdc = scenario.vdc;
  return params;
}

// Runs `scenario` in closed loop as sim::simulate does and keeps every controller input.
// Replaying the inputs in order through a fresh controller with the same settings reproduces
// the run's decisions exactly (the controller is deterministic).
inline std::vector<RecordedStep> record_steps(const sim::Scenario& scenario) {
  const EnmpcParams<double> params = controller_params(scenario);
  const double Ts = params.Ts;
  const long steps = sim::step_count(scenario);
  sim::Plant plant(scenario.plant, scenario.plant_substeps);
  Enmpc<double> controller(params);
  VoltageModelFluxEstimator<double> estimator(params.model, Ts);  // eq 15
  estimator.reset({plant.state().i_alpha, plant.state().i_beta});
  const auto voltages = voltage_table(params.vdc);
  std::vector<RecordedStep> recorded;
  recorded.reserve(static_cast<std::size_t>(steps));
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * Ts;
    RecordedStep r;
    r.input.measured = plant.state();
    if (scenario.flux_source == sim::FluxSource::kEstimated) {
      r.input.measured.lambda_alpha = estimator.secondary_flux().alpha;
      r.input.measured.lambda_beta = estimator.secondary_flux().beta;
    }
    r.input.load_force = scenario.load(t);
    for (int i = 0; i < controller.reference_count(); ++i)
      r.input.w[i] = scenario.reference(t + controller.reference_time(i) * Ts);
    r.integral_error = controller.integral_error();
    r.previous = controller.applied();
    recorded.push_back(r);
    controller.step(r.input);
    const SwitchIndex applied = controller.applied();
    if (!plant.advance(voltages[applied], r.input.load_force, Ts)) break;
    estimator.update(voltages[applied], {plant.state().i_alpha, plant.state().i_beta});
  }
  return recorded;
}

// The paper's two experiments (Section V): 0 -> 2 m/s and 0 -> 0.1 m/s, 1 s each, with the
// paper's objective (13) unless told otherwise, and switching weight P_j = pj.
inline sim::Scenario experiment(double speed, int control_horizon,
                                CostFormulation formulation = CostFormulation::kPaper,
                                double pj = 1) {
  sim::Scenario s;
  s.reference = sim::ramp_then_hold(speed, 0.2);
  s.controller.control_horizon = control_horizon;
  s.controller.formulation = formulation;
  s.controller.P.fill(pj);
  set_default_schedule(s.controller);
  return s;
}

}  // namespace enmpc::bench
