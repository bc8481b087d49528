#include "profiles.hpp"

#include <cmath>
#include <utility>

namespace enmpc::sim {
namespace {

std::string check_breakpoints(const std::vector<Breakpoint>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].t) || !std::isfinite(points[i].value))
      return "breakpoint times and values must be finite numbers";
    if (points[i].t < 0) return "breakpoint times must be >= 0 s";
    if (i > 0 && points[i].t < points[i - 1].t) return "breakpoint times must not decrease";
  }
  return {};
}

}  // namespace

PiecewiseLinearProfile::PiecewiseLinearProfile(std::vector<Breakpoint> points)
    : points_(std::move(points)) {}

double PiecewiseLinearProfile::operator()(double t) const {
  if (points_.empty()) return 0.0;
  if (t <= points_.front().t) return points_.front().value;
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const Breakpoint& a = points_[i - 1];
    const Breakpoint& b = points_[i];
    if (t < b.t) return a.value + (b.value - a.value) * (t - a.t) / (b.t - a.t);
  }
  return points_.back().value;
}

std::string PiecewiseLinearProfile::check() const {
  if (points_.empty()) return "a profile needs at least one breakpoint";
  return check_breakpoints(points_);
}

StepProfile::StepProfile(double initial, std::vector<Breakpoint> steps)
    : initial_(initial), steps_(std::move(steps)) {}

double StepProfile::operator()(double t) const {
  double value = initial_;
  for (const Breakpoint& step : steps_) {
    if (t >= step.t) value = step.value;
  }
  return value;
}

std::string StepProfile::check() const {
  if (!std::isfinite(initial_)) return "the initial value must be a finite number";
  return check_breakpoints(steps_);
}

PiecewiseLinearProfile ramp_then_hold(double speed, double ramp_time) {
  return PiecewiseLinearProfile({{0.0, 0.0}, {ramp_time, speed}});
}

}  // namespace enmpc::sim
