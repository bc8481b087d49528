#pragma once
// The keys of the secondary-flux estimator (flux_estimator.hpp) that every controller of the
// LIM family has: the estimator runs beside it, feeding it (ENMPC, LMPC) or the trace (DTC,
// FOC). A machine without one (the PMSM: its controllers measure the rotor angle) reads neither.

#include "controller_plugin.hpp"
#include "sim/flux_estimator.hpp"

namespace enmpc::sim {

inline constexpr const char* kEstimatorNames[] = {"voltage-model", "low-pass",
                                                  "current-model-blend"};

// Whether the run's machine has a LIM-structured state (and so a flux estimator).
inline bool runs_estimator(const Scenario& s) {
  return MachinePlugins::with_type(
      s.machine.type, [&]<class MP>() { return LimStructuredPlugin<MP>; }, [] { return false; });
}

template <class Settings, EstimatorSettings Settings::*estimator>
struct EstimatorFields {
  static constexpr Setting kind_setting() {
    Setting s{"flux_estimator", "--flux-estimator", SettingKind::kChoice};
    s.allowed = kEstimatorNames;
    s.help =
        "Secondary-flux estimator: voltage-model (eq 15), or the drift-safe low-pass or "
        "current-model-blend variants";
    s.condition = "on a machine with a flux estimator (the LIM family, induction)";
    return s;
  }
  static constexpr Setting crossover_setting() {
    Setting s{"flux_crossover", nullptr, SettingKind::kNumber, 0, 1e5, true, false, "rad/s"};
    s.help = "Crossover of the drift-safe flux estimators";
    s.condition = "on a machine with a flux estimator (the LIM family, induction)";
    return s;
  }
  static bool read(const Scenario& s, const Settings&) { return runs_estimator(s); }
  static constexpr ControllerField<Settings> kind() {
    return {kind_setting(),
            [](Settings& x, const SettingValue& v) {
              const std::string& name = choice_of(v);
              (x.*estimator).kind = name == "low-pass" ? FluxEstimatorKind::kLowPass
                                    : name == "current-model-blend"
                                        ? FluxEstimatorKind::kCurrentModelBlend
                                        : FluxEstimatorKind::kVoltageModel;
            },
            [](const Settings& x) -> SettingValue {
              return std::string(flux_estimator_name((x.*estimator).kind));
            },
            "flux_estimator", read};
  }
  static constexpr ControllerField<Settings> crossover() {
    return {crossover_setting(),
            [](Settings& x, const SettingValue& v) { (x.*estimator).crossover = number_of(v); },
            [](const Settings& x) -> SettingValue { return (x.*estimator).crossover; },
            "flux_crossover", read};
  }
};

}  // namespace enmpc::sim
