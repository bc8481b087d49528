#pragma once
// Reference and load profiles of an experiment: functions of time given as breakpoints.

#include <string>
#include <vector>

namespace enmpc::sim {

struct Breakpoint {
  double t;      // [s]
  double value;  // unit of the profile ([m/s] for speed, [N] for load)
};

// Linear between breakpoints, constant before the first and after the last: a ramp then
// hold is {(0, 0), (0.2, 2)}; a step is two breakpoints at the same time.
class PiecewiseLinearProfile {
 public:
  PiecewiseLinearProfile() = default;
  explicit PiecewiseLinearProfile(std::vector<Breakpoint> points);

  double operator()(double t) const;
  const std::vector<Breakpoint>& points() const { return points_; }
  // Time of the last breakpoint: where the profile stops changing [s].
  double settled_from() const { return points_.empty() ? 0.0 : points_.back().t; }
  // Empty if usable, else what is wrong (times must not decrease, values finite).
  std::string check() const;

 private:
  std::vector<Breakpoint> points_;
};

// Piecewise constant: `initial` until the first step, then each step's value from its time.
class StepProfile {
 public:
  StepProfile() = default;
  StepProfile(double initial, std::vector<Breakpoint> steps);

  double operator()(double t) const;
  double initial() const { return initial_; }
  const std::vector<Breakpoint>& steps() const { return steps_; }
  std::string check() const;

 private:
  double initial_ = 0.0;
  std::vector<Breakpoint> steps_;
};

// The paper's speed reference: 0 -> `speed` [m/s] in `ramp_time` [s], then hold (Section V).
PiecewiseLinearProfile ramp_then_hold(double speed, double ramp_time);

}  // namespace enmpc::sim
