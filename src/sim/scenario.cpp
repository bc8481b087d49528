#include "scenario.hpp"

#include <cmath>

#include <fmt/format.h>

#include "plugin_registry.hpp"

namespace enmpc::sim {

const char* flux_estimator_name(FluxEstimatorKind kind) {
  switch (kind) {
    case FluxEstimatorKind::kVoltageModel:
      return "voltage-model";

    case FluxEstimatorKind::kCurrentModelBlend:
      return "current-model-blend";
  }
  return "unknown";
}

const char* controller_kind_name(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kEnmpc:
      return "enmpc";
    case ControllerKind::kDtc:
      return "dtc";
    case ControllerKind::kFoc:
      return "foc";
    case ControllerKind::kLmpc:
      return "lmpc";
  }
  return "unknown";
}

double control_period(const Scenario& scenario) {
  switch (scenario.controller_kind) {
    case ControllerKind::kEnmpc:
      return scenario.controller.Ts;
    case ControllerKind::kDtc:
      return scenario.dtc.Ts;
    case ControllerKind::kFoc:
      return scenario.foc.carrier_period();
    case ControllerKind::kLmpc:
      return scenario.lmpc.period();
  }
  return scenario.controller.Ts;
}

long step_count(const Scenario& scenario) {
  return std::lround(scenario.duration / control_period(scenario));
}

std::string validate(const Scenario& s) {
  if (std::string e = check_plugins(s); !e.empty()) return e;  // machine x converter x controller
  if (Error e = s.plant.validate(); e != Error::kNone)
    return fmt::format("plant parameters: {}", describe(e));
  if (Error e = s.controller_model.validate(); e != Error::kNone)
    return fmt::format("controller model parameters: {}", describe(e));
  if (!std::isfinite(s.vdc) || s.vdc <= 0) return "Vdc must be a finite number > 0 V";
  if (s.controller_kind == ControllerKind::kEnmpc) {
    EnmpcParams<double> enmpc = s.controller;
    enmpc.current_weight = s.current_weight;
    if (Error e = enmpc.validate(); e != Error::kNone)
      return fmt::format("controller: {}", describe(e));
  }
  if (s.controller_kind == ControllerKind::kDtc) {
    DtcParams<double> dtc = s.dtc;
    dtc.vdc = s.vdc;
    if (Error e = dtc.validate(); e != Error::kNone) return fmt::format("DTC: {}", describe(e));
  }
  if (s.controller_kind == ControllerKind::kFoc) {
    FocParams<double> foc = s.foc;
    foc.vdc = s.vdc;
    if (Error e = foc.validate(); e != Error::kNone) return fmt::format("FOC: {}", describe(e));
  }
  if (s.controller_kind == ControllerKind::kLmpc) {
    LmpcParams<double> lmpc = s.lmpc;
    lmpc.vdc = s.vdc;
    lmpc.flux_max = s.controller.flux_max;
    lmpc.current_max = s.controller.current_max;
    if (Error e = lmpc.validate(); e != Error::kNone)
      return fmt::format("controller: {}", describe(e));
  }
  if (!std::isfinite(s.flux_crossover) || s.flux_crossover <= 0)
    return "flux estimator crossover must be a finite number > 0 rad/s";
  if (!std::isfinite(s.controller.flux_max) || s.controller.flux_max <= 0 ||
      !std::isfinite(s.controller.current_max) || s.controller.current_max <= 0)
    return "flux and current limits must be finite and > 0";
  if (!std::isfinite(s.duration) || s.duration <= 0 || s.duration > 3600)
    return "duration must be a finite number in (0, 3600] s";
  if (s.duration < control_period(s) * (1 - 1e-9) || step_count(s) < 1)
    return fmt::format(
        "duration (--duration) must cover at least one control period: in [{}, 3600] s here "
        "(got {} s)",
        control_period(s), s.duration);
  if (s.plant_substeps < 1 || s.plant_substeps > 1000)
    return "plant sub-steps per period must be in 1..1000";
  if (std::string e = s.reference.check(); !e.empty()) return "speed reference: " + e;
  if (std::string e = s.load.check(); !e.empty()) return "load profile: " + e;
  if (!std::isfinite(s.settle_band) || s.settle_band <= 0)
    return "settling band must be a finite number > 0 m/s";
  if (!std::isfinite(s.settle_window) || s.settle_window < 0)
    return "settling window must be a finite number >= 0 s";
  return {};
}

}  // namespace enmpc::sim
