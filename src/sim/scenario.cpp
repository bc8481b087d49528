#include "scenario.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "controller_table.hpp"
#include "plugin_registry.hpp"

namespace enmpc::sim {

DriveLimits effective_limits(const Scenario& s) {
  DriveLimits limits = s.limits;
  // A controller's own limit keys (ENMPC's), where given, are the drive's for its run.
  if (const std::optional<double> x = s.controller.number("flux_max")) limits.flux_max = *x;
  if (const std::optional<double> x = s.controller.number("current_max")) limits.current_max = *x;
  return limits;
}

double control_period(const Scenario& scenario) {
  const ControllerEntry* e = find_controller(scenario.controller.type);
  return e ? e->period(scenario) : 0.0;
}

long step_count(const Scenario& scenario) {
  const double period = control_period(scenario);
  return period > 0 ? std::lround(scenario.duration / period) : 0;
}

double tracking_band(const Scenario& s) {
  if (std::isfinite(s.analysis.tracking_band)) return s.analysis.tracking_band;
  double largest = 0;
  for (const Breakpoint& b : s.reference.points()) largest = std::max(largest, std::abs(b.value));
  return std::max(kTrackingBandFraction * largest, kTrackingBandFloor);
}

SteadyWindow steady_window(const Scenario& s) {
  SteadyWindow w;
  const double end = static_cast<double>(step_count(s)) * control_period(s);
  w.from_given = std::isfinite(s.analysis.steady_from);
  if (w.from_given) {
    w.from = s.analysis.steady_from;
  } else {
    double last_change = s.reference.settled_from();
    for (const Breakpoint& b : s.load.steps()) last_change = std::max(last_change, b.t);
    w.from = last_change + kSteadyMargin;
  }
  w.until = std::isfinite(s.analysis.steady_until) ? std::min(s.analysis.steady_until, end) : end;
  return w;
}

std::string validate(const Scenario& s) {
  if (!std::isfinite(s.vdc) || s.vdc <= 0) return "Vdc must be a finite number > 0 V";
  // Machine x converter x controller and their keys.
  if (std::string e = check_plugins(s); !e.empty()) return e;
  const DriveLimits limits = effective_limits(s);
  if (!std::isfinite(limits.flux_max) || limits.flux_max <= 0 ||
      !std::isfinite(limits.current_max) || limits.current_max <= 0)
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
  // NaN is "not given"; a given value is checked by its setting's range where it is read.
  for (const auto& [key, value] : {std::pair{"analysis.steady_from", s.analysis.steady_from},
                                   std::pair{"analysis.steady_until", s.analysis.steady_until}})
    if (std::isinf(value) || value < 0 || value > 3600)
      return fmt::format("{} must be a time in [0, 3600] s (got {})", key, value);
  if (s.analysis.steady_until <= s.analysis.steady_from)
    return fmt::format(
        "analysis.steady_until ({} s) must be later than analysis.steady_from ({} s)",
        s.analysis.steady_until, s.analysis.steady_from);
  return {};
}

}  // namespace enmpc::sim
