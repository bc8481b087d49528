#include "run_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace enmpc::sim {

StatisticsAccumulator::StatisticsAccumulator(const Scenario& scenario)
    : evaluation_start_(scenario.reference.settled_from()),
      band_(scenario.settle_band),
      has_load_step_(!scenario.load.steps().empty()),
      disturbance_(scenario) {
  const double Ts = control_period(scenario);
  window_.assign(static_cast<std::size_t>(std::max(1L, std::lround(scenario.settle_window / Ts))),
                 0.0);
  const auto& steps = scenario.load.steps();
  const double inf = std::numeric_limits<double>::infinity();
  const double first_step = steps.empty() ? inf : steps[0].t;
  const double second_step = steps.size() < 2 ? inf : steps[1].t;
  start_ = {0.0, first_step};
  load_ = {first_step, second_step};
}

void StatisticsAccumulator::add(const TraceRow& row, std::int64_t controller_ns,
                                const PeriodIntegrals& period) {
  const long i = stats_.steps++;
  const double e = row.x.v - row.w;
  stats_.max_any_error = std::max(stats_.max_any_error, std::abs(e));
  if (row.t >= evaluation_start_) {
    stats_.sum_sq_error += e * e;
    stats_.sum_sq_error_continuous += period.sum_sq;
    stats_.sum_sq_current += period.current_sq;
    stats_.max_speed_error = std::max(stats_.max_speed_error, std::abs(e));
    ++stats_.error_samples;
  }
  // Mean of v - w over the `window` rows ending at this one (fewer at the start).
  const auto window = static_cast<long>(window_.size());
  double& slot = window_[static_cast<std::size_t>(i % window)];
  window_sum_ += e;
  if (i >= window) window_sum_ -= slot;
  slot = e;
  const double mean = window_sum_ / static_cast<double>(std::min(i + 1, window));
  start_.add(row.t, mean, band_);
  load_.add(row.t, mean, band_);
  disturbance_.add(row.t, e, mean, period);

  stats_.max_flux_estimate_error =
      std::max(stats_.max_flux_estimate_error, std::hypot(row.lambda_est.alpha - row.x.lambda_alpha,
                                                          row.lambda_est.beta - row.x.lambda_beta));
  timing_.add(controller_ns);
}

void StatisticsAccumulator::Settling::add(double t, double windowed_error, double band) {
  if (t < from || t >= until) return;
  any = true;
  if (std::abs(windowed_error) > band) {
    outside = true;
    next_known = false;
  } else if (outside && !next_known) {
    next_known = true;
    next_t = t;
  }
}

// 0 if the error never leaves the band, kNever (NaN) if no row falls in the interval or the
// error is still outside at its last row.
double StatisticsAccumulator::Settling::result() const {
  if (!any) return kNever;
  if (!outside) return 0;
  if (!next_known) return kNever;
  return next_t - from;
}

RunStatistics StatisticsAccumulator::finish() const {
  RunStatistics s = stats_;
  s.settling_time_start = start_.result();
  s.settling_time_load = has_load_step_ ? load_.result() : 0.0;
  s.disturbance = disturbance_.finish();
  s.controller_ns = {timing_.mean(), timing_.quantile(0.50), timing_.quantile(0.99), timing_.max()};
  return s;
}

}  // namespace enmpc::sim
