#pragma once
// One run: the settings of the run itself (reference, load, duration, limits, metrics) and
// the three plug-ins it chooses, each as its type and the keys given for it: the machine
// (with the simulated plant's deviations from it), the converter and the controller. What a
// plug-in's keys mean is the plug-in's (plugin_registry.hpp, controller_table.hpp); a
// Scenario holds what the user said, and each plug-in resolves its typed parameters from it.

#include <limits>
#include <string>

#include "profiles.hpp"
#include "setting.hpp"

namespace enmpc::sim {

// The drive's limits (Section II-C): the plant is checked against them in every run and the
// controllers that constrain read them (a controller's own flux_max/current_max keys, where
// it has them, override them for its run: effective_limits()).
struct DriveLimits {
  double flux_max = 0.45;   // secondary flux [Wb]
  double current_max = 50;  // primary current [A]
};

// The steady window of the drive-quality figures ([analysis], docs/scenarios.md): NaN means
// "not given": from then defaults to kSteadyMargin after the later of the last reference
// change and the last load step, until to the end of the run (steady_window()).
struct AnalysisSettings {
  double steady_from = std::numeric_limits<double>::quiet_NaN();   // [s]
  double steady_until = std::numeric_limits<double>::quiet_NaN();  // [s]
  // Tracking (docs/metrics.md): |v - w| stays within +-tracking_band [speed unit] over the
  // evaluation window (NaN: 20 % of the largest |reference|, at least kTrackingBandFloor),
  // and the mover gets at most reverse_travel_max [position unit] behind its start.
  double tracking_band = std::numeric_limits<double>::quiet_NaN();
  double reverse_travel_max = 0.02;
};

// The default tracking band: kTrackingBandFraction of the largest |reference|, at least
// kTrackingBandFloor [m/s or rad/s] (docs/metrics.md "Tracking").
inline constexpr double kTrackingBandFraction = 0.2;
inline constexpr double kTrackingBandFloor = 0.2;

// What the mover needs after the last reference change or load step before its figures are
// steady: 0.1 s, 1.3 mechanical time constants M/D = 77 ms of the paper's LIM (docs/metrics.md).
inline constexpr double kSteadyMargin = 0.1;  // [s]

struct Scenario {
  std::string name = "high-speed";
  std::string label = "ENMPC";  // names the controller in outputs and plots
  // The machine: its type and [machine] keys (its nominal parameters, which the controllers
  // know); the paper's LIM with Table 2 by default.
  PluginSettings machine{"lim", {}};
  // The simulated plant's deviations from the machine ([plant] keys, the machine's own keys
  // plus rs_scale): what the controllers do not know (Rs +-50 %, Monte-Carlo plants).
  PluginSettings plant{"", {}};
  PluginSettings converter{"2l", {}};
  PluginSettings controller{"enmpc", {}};
  // DC-link voltage of eq (9) [V], the same for the plant's converter and every controller,
  // which measures it (docs/model.md).
  double vdc = 400.0;
  // 0 -> 2 m/s in 0.2 s, then hold (Fig. 3).
  PiecewiseLinearProfile reference = ramp_then_hold(2.0, 0.2);
  // 350 N stepping to 500 N at 0.5 s (Section V).
  StepProfile load{350.0, {{0.5, 500.0}}};
  double duration = 1.0;    // [s]
  int plant_substeps = 10;  // RK4 sub-steps per control period (step <= Tc/10)
  DriveLimits limits{};
  // Settled: the speed error averaged over `settle_window` [s] stays within +-`settle_band`
  // [m/s]. The 5 ms window removes the switching ripple of the speed, about +-0.015 m/s at
  // every speed, which no band narrower than the ripple could otherwise tell from a transient
  // (docs/metrics.md).
  double settle_band = 0.003;
  double settle_window = 5e-3;
  AnalysisSettings analysis{};
};

// The steady window a run's drive-quality figures are taken over, resolved from its
// [analysis] keys and defaults; from >= until when it is empty.
struct SteadyWindow {
  double from = 0, until = 0;  // [s]
  bool from_given = false;     // steady_from was given, not derived
};
SteadyWindow steady_window(const Scenario& scenario);

// The tracking band of a run [its machine's speed unit], resolved from [analysis] and the default.
double tracking_band(const Scenario& scenario);

// The limits the run's plant is checked against and its controller constrains.
DriveLimits effective_limits(const Scenario& scenario);

// Empty if the scenario can run, else one sentence naming the setting and what is allowed.
std::string validate(const Scenario& scenario);

// Sampling period of the scenario's controller [s] (of a validated scenario).
double control_period(const Scenario& scenario);

// Number of control periods simulated.
long step_count(const Scenario& scenario);

}  // namespace enmpc::sim
