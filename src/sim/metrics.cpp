#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace enmpc::sim {
namespace {

TimingStats timing_stats(std::vector<std::int64_t> ns) {
  TimingStats stats;
  if (ns.empty()) return stats;
  double sum = 0;
  for (std::int64_t value : ns) sum += static_cast<double>(value);
  std::sort(ns.begin(), ns.end());
  const auto at = [&](double q) {
    const auto index = static_cast<std::size_t>(std::ceil(q * static_cast<double>(ns.size())) - 1);
    return static_cast<double>(ns[std::min(index, ns.size() - 1)]);
  };
  stats.mean_ns = sum / static_cast<double>(ns.size());
  stats.p50_ns = at(0.50);
  stats.p99_ns = at(0.99);
  stats.max_ns = static_cast<double>(ns.back());
  return stats;
}

// Mean of v - w over the `window` samples ending at each row (fewer at the start).
std::vector<double> windowed_error(const std::vector<TraceRow>& rows, std::size_t window) {
  std::vector<double> mean(rows.size());
  double sum = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    sum += rows[i].x.v - rows[i].w;
    if (i >= window) sum -= rows[i - window].x.v - rows[i - window].w;
    mean[i] = sum / static_cast<double>(std::min(i + 1, window));
  }
  return mean;
}

// Time from `from` until the windowed error stays within `band` up to `until` (exclusive):
// 0 if it never leaves the band, -1 if it is still outside at the last sample.
double settling_time(const std::vector<TraceRow>& rows, const std::vector<double>& error,
                     double from, double until, double band) {
  std::size_t first = rows.size(), last_outside = rows.size(), end = rows.size();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].t < from) continue;
    if (rows[i].t >= until) {
      end = i;
      break;
    }
    if (first == rows.size()) first = i;
    if (std::abs(error[i]) > band) last_outside = i;
  }
  if (first == rows.size()) return -1;
  if (last_outside == rows.size()) return 0;
  if (last_outside + 1 >= end) return -1;
  return rows[last_outside + 1].t - from;
}

}  // namespace

Metrics compute_metrics(const Scenario& scenario, const SimulationResult& result) {
  Metrics m;
  const double Ts = control_period(scenario);
  m.simulated_time = static_cast<double>(result.rows.size()) * Ts;
  if (m.simulated_time > 0) {
    m.transitions_per_s = static_cast<double>(result.leg_transitions) / m.simulated_time;
    m.state_changes_per_s = static_cast<double>(result.state_changes) / m.simulated_time;
  }
  // Each leg transition turns one device of the leg on and the other off; a device's cycle
  // is one turn-on and one turn-off, so its frequency is transitions per leg per s / 2.
  m.device_switching_hz = m.transitions_per_s / 3.0 / 2.0;

  m.evaluation_start = scenario.reference.settled_from();
  double sum_sq = 0;
  long count = 0;
  for (const TraceRow& row : result.rows) {
    if (row.t < m.evaluation_start) continue;
    const double e = row.x.v - row.w;
    sum_sq += e * e;
    m.max_speed_error = std::max(m.max_speed_error, std::abs(e));
    ++count;
  }
  m.rms_speed_error = count > 0 ? std::sqrt(sum_sq / static_cast<double>(count)) : 0;

  m.settle_band = scenario.settle_band;
  const auto window =
      static_cast<std::size_t>(std::max(1L, std::lround(scenario.settle_window / Ts)));
  const std::vector<double> error = windowed_error(result.rows, window);
  const auto& steps = scenario.load.steps();
  const double first_step = steps.empty() ? std::numeric_limits<double>::infinity() : steps[0].t;
  const double second_step =
      steps.size() < 2 ? std::numeric_limits<double>::infinity() : steps[1].t;
  m.settling_time_start = settling_time(result.rows, error, 0.0, first_step, m.settle_band);
  m.settling_time_load =
      steps.empty() ? 0.0
                    : settling_time(result.rows, error, first_step, second_step, m.settle_band);

  for (const TraceRow& row : result.rows)
    m.max_flux_estimate_error =
        std::max(m.max_flux_estimate_error, std::hypot(row.lambda_est.alpha - row.x.lambda_alpha,
                                                       row.lambda_est.beta - row.x.lambda_beta));
  m.max_flux = result.peak_flux;
  m.max_current = result.peak_current;
  m.constraint_violations = result.constraint_violations;
  m.infeasible_steps = result.infeasible_steps;
  m.fault_steps = result.fault_steps;
  m.budget_exhausted_steps = result.budget_exhausted_steps;
  m.solver_failures = result.solver_failures;
  m.nodes_per_step = result.rows.empty() ? 0
                                         : static_cast<double>(result.nodes) /
                                               static_cast<double>(result.rows.size());
  m.controller_ns = timing_stats(result.controller_ns);
  return m;
}

}  // namespace enmpc::sim
