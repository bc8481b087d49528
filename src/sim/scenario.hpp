#pragma once
// One experiment: plant, inverter, controller, reference, load, duration.

#include <string>

#include "enmpc/control/dtc.hpp"
#include "enmpc/control/enmpc_params.hpp"
#include "enmpc/control/foc_params.hpp"
#include "precision.hpp"
#include "profiles.hpp"

namespace enmpc::sim {

// Where the controller's secondary flux comes from (Fig. 2 uses the estimator of eq 15).
enum class FluxSource { kEstimated, kTrue };

// Which secondary-flux estimator runs beside the controller.
enum class FluxEstimatorKind {
  kVoltageModel,       // eq (15): pure integrator, nominal parameters
  kLowPass,            // eq (15) with a low-pass-corrected integrator (drift-safe)
  kCurrentModelBlend,  // eq (15) corrected towards the current model, eqs 3-4 (drift-safe)
};

// Which controller drives the inverter.
enum class ControllerKind {
  kEnmpc,  // the paper's ENMPC
  kDtc,    // classical DTC with a PI speed loop (the paper's baseline, its ref. [29])
  kFoc,    // indirect rotor-flux-oriented control with SVPWM (what industry would use)
};

// One run: plant, inverter, reference, load and the controller that drives them. A scenario
// file with several controllers gives one Scenario per controller.
struct Scenario {
  std::string name = "high-speed";
  std::string label = "ENMPC";  // names the controller in outputs and plots
  // The simulated motor: Table 2, changed only where an experiment says so (Rs +-50 %).
  LimParameters<double> plant{};
  // DC-link voltage of eq (9) [V], the same for the plant's inverter and every controller,
  // which measures it (docs/model.md); controller.vdc is overwritten with it.
  double vdc = 400.0;
  ControllerKind controller_kind = ControllerKind::kEnmpc;
  // ENMPC settings, with the controller's own nominal model. Its flux and current limits are
  // the drive's: every run's plant is checked against them.
  EnmpcParams<double> controller{};
  DtcParams<double> dtc{};  // used when controller_kind == kDtc
  FocParams<double> foc{};  // used when controller_kind == kFoc
  // 0 -> 2 m/s in 0.2 s, then hold (Fig. 3).
  PiecewiseLinearProfile reference = ramp_then_hold(2.0, 0.2);
  // 350 N stepping to 500 N at 0.5 s (Section V).
  StepProfile load{350.0, {{0.5, 500.0}}};
  double duration = 1.0;    // [s]
  int plant_substeps = 10;  // RK4 sub-steps per sampling period (step <= Ts/10)
  FluxSource flux_source = FluxSource::kEstimated;
  FluxEstimatorKind flux_estimator = FluxEstimatorKind::kVoltageModel;
  double flux_crossover = 300.0;  // [rad/s] of the drift-safe estimators
  // Settled: the speed error averaged over `settle_window` [s] stays within +-`settle_band`
  // [m/s]. The 5 ms window removes the switching ripple of the speed, about +-0.015 m/s at
  // every speed, which no band narrower than the ripple could otherwise tell from a transient
  // (docs/metrics.md).
  double settle_band = 0.003;
  double settle_window = 5e-3;
  // Arithmetic of the ENMPC controller and its estimator (the plant is always double).
  ControllerPrecision controller_precision = ControllerPrecision::kDouble;
};

const char* flux_estimator_name(FluxEstimatorKind kind);
const char* controller_kind_name(ControllerKind kind);

// Empty if the scenario can run, else one sentence naming the setting and what is allowed.
std::string validate(const Scenario& scenario);

// Sampling period of the scenario's controller [s].
double control_period(const Scenario& scenario);

// Number of control periods simulated.
long step_count(const Scenario& scenario);

}  // namespace enmpc::sim
