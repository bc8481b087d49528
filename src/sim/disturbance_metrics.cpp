#include "disturbance_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace enmpc::sim {

DisturbanceAccumulator::DisturbanceAccumulator(const Scenario& scenario)
    : scenario_(scenario), evaluation_start_(scenario.reference.settled_from()) {
  has_load_step_ = !scenario.load.steps().empty();
  if (has_load_step_) load_time_ = scenario.load.steps()[0].t;
  const double Tc = control_period(scenario);
  period_ = Tc;
  const auto rows = static_cast<std::size_t>(std::ceil(kRecoveryWindow / Tc)) + 1;
  t_.reserve(rows);
  mean_.reserve(rows);
}

void DisturbanceAccumulator::add(double t, double error, double windowed_error,
                                 const PeriodIntegrals& period) {
  const auto& points = scenario_.reference.points();
  const auto& steps = scenario_.load.steps();
  for (; next_point_ < points.size() && points[next_point_].t <= t; ++next_point_)
    excluded_until_ = std::max(excluded_until_, points[next_point_].t + kExclusion);
  for (; next_step_ < steps.size() && steps[next_step_].t <= t; ++next_step_)
    excluded_until_ = std::max(excluded_until_, steps[next_step_].t + kExclusion);
  if (t >= evaluation_start_) {
    if (t >= excluded_until_) {
      sum_sq_ += error * error;
      sum_sq_continuous_ += period.sum_sq;
      ++count_;
    }
  }
  if (!has_load_step_ || t < load_time_) return;
  dip_ = std::max(dip_, std::abs(error));
  dip_continuous_ = std::max(dip_continuous_, period.peak);
  ++periods_after_step_;
  if (t < load_time_ + kRecoveryWindow && t_.size() < t_.capacity()) {
    t_.push_back(t);
    mean_.push_back(windowed_error);
  }
}

DisturbanceFigures DisturbanceAccumulator::finish() const {
  DisturbanceFigures f;
  f.ripple_rms = count_ > 0 ? std::sqrt(sum_sq_ / static_cast<double>(count_)) : 0.0;
  // Mean square over the periods the sampled figure counts: each row stands for its period.
  if (count_ > 0)
    f.ripple_rms_continuous =
        std::sqrt(sum_sq_continuous_ / (static_cast<double>(count_) * period_));
  if (!has_load_step_) return f;
  if (periods_after_step_ > 0) f.load_dip_continuous = dip_continuous_;
  f.load_dip = dip_;
  // The windowed error enters and stays within max(10 % of the dip, 3 mm/s, 2 x ripple_rms)
  // within the recovery window: a controller's own ripple is not the disturbance still acting.
  const double band = std::max({0.1 * dip_, kBandFloor, 2 * f.ripple_rms});
  long last_outside = -1;
  for (std::size_t i = 0; i < mean_.size(); ++i)
    if (std::abs(mean_[i]) > band) last_outside = static_cast<long>(i);
  if (last_outside < 0) {
    f.load_recovery_time = 0;
  } else if (static_cast<std::size_t>(last_outside) + 1 >= mean_.size()) {
    f.load_recovery_time = kNever;
  } else {
    f.load_recovery_time = t_[static_cast<std::size_t>(last_outside) + 1] - load_time_;
  }
  return f;
}

}  // namespace enmpc::sim
