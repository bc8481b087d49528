#pragma once
// One experiment: plant, inverter, controller, reference, load, duration.

#include <map>
#include <string>

#include "enmpc/control/dtc.hpp"
#include "enmpc/control/enmpc_params.hpp"
#include "enmpc/control/foc_params.hpp"
#include "enmpc/control/lmpc_params.hpp"
#include "precision.hpp"
#include "profiles.hpp"

namespace enmpc::sim {

// Where the controller's secondary flux comes from (Fig. 2 uses the estimator of eq 15).
enum class FluxSource { kEstimated, kTrue };

// Which secondary-flux estimator runs beside the controller.
enum class FluxEstimatorKind {
  kVoltageModel,       // eq (15): pure integrator, nominal parameters
  kCurrentModelBlend,  // eq (15) corrected towards the current model, eqs 3-4 (drift-safe)
};

// Which controller drives the inverter.
enum class ControllerKind {
  kEnmpc,  // the paper's ENMPC
  kDtc,    // classical DTC with a PI speed loop (the paper's baseline, its ref. [29])
  kFoc,    // indirect rotor-flux-oriented control with SVPWM (what industry would use)
  kLmpc,   // linearised continuous-set MPC with SVPWM, the paper's "MPC of [10]" (docs/lmpc.md)
};

// A plug-in a run chooses (plugin_registry.hpp): its type and the keys of its [machine] or
// [converter] table beyond what a Scenario holds already (the LIM's [plant], the inverter's
// vdc). A key not given takes the plug-in's default.
struct PluginSettings {
  std::string type;
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> choices;
  double number(const std::string& key, double fallback) const {
    const auto it = numbers.find(key);
    return it == numbers.end() ? fallback : it->second;
  }
  std::string choice(const std::string& key, const std::string& fallback) const {
    const auto it = choices.find(key);
    return it == choices.end() ? fallback : it->second;
  }
};

// One run: plant, inverter, reference, load and the controller that drives them. A scenario
// file with several controllers gives one Scenario per controller.
struct Scenario {
  std::string name = "high-speed";
  std::string label = "ENMPC";  // names the controller in outputs and plots
  // The simulated motor: Table 2, changed only where an experiment says so (Rs +-50 %).
  LimParameters<double> plant{};
  // DC-link voltage of eq (9) [V], the same for the plant's inverter and every controller,
  // which measures it (docs/model.md).
  double vdc = 400.0;
  // ENMPC's prediction model of the machine (Table 2; the induction plug-in gives its own).
  LimParameters<double> controller_model{};
  ControllerKind controller_kind = ControllerKind::kEnmpc;
  // ENMPC settings, with the controller's own nominal model. Its flux and current limits are
  // the drive's: every run's plant is checked against them.
  // The default objective is the paper's (13); formulation = "tradeoff" selects the one of
  // docs/TRADEOFF.md, which is not the default until it tracks as well at low speed.
  EnmpcParams<double> controller{};
  DtcParams<double> dtc{};  // used when controller_kind == kDtc
  FocParams<double> foc{};  // used when controller_kind == kFoc
  // Used when controller_kind == kLmpc; its vdc and limits are overwritten with the run's.
  LmpcParams<double> lmpc{};
  // 0 -> 2 m/s in 0.2 s, then hold (Fig. 3).
  PiecewiseLinearProfile reference = ramp_then_hold(2.0, 0.2);
  // 350 N stepping to 500 N at 0.5 s (Section V).
  StepProfile load{350.0, {{0.5, 500.0}}};
  double duration = 1.0;    // [s]
  int plant_substeps = 10;  // RK4 sub-steps per sampling period (step <= Ts/10)
  FluxSource flux_source = FluxSource::kEstimated;
  FluxEstimatorKind flux_estimator = FluxEstimatorKind::kVoltageModel;
  // ENMPC's copper-loss weight Q_i [1/A^2] (EnmpcParams::current_weight, copied in by every
  // ENMPC loop), 0 = objective (13) alone.
  double current_weight = 0;
  double flux_crossover = 300.0;  // [rad/s] of the drift-safe estimator
  // Settled: the speed error averaged over `settle_window` [s] stays within +-`settle_band`
  // [m/s]. The 5 ms window removes the switching ripple of the speed, about +-0.015 m/s at
  // every speed, which no band narrower than the ripple could otherwise tell from a transient
  // (docs/metrics.md).
  double settle_band = 0.003;
  double settle_window = 5e-3;
  // Arithmetic of the ENMPC controller and its estimator (the plant is always double).
  ControllerPrecision controller_precision = ControllerPrecision::kDouble;
  // The plant's machine and the converter that drives it (issue 12): the paper's LIM (whose
  // parameters are `plant`) on the two-level inverter (whose parameter is `vdc`) by default.
  PluginSettings machine{"lim", {}, {}};
  PluginSettings converter{"2l", {}, {}};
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
