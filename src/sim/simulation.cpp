#include "simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "loop_controller.hpp"
#include "plant.hpp"

namespace enmpc::sim {
namespace {

// A plant state this far beyond the drive's limits is no longer a motor but a diverging
// integration (a stiff plant with too few sub-steps, absurd parameters): the run stops there
// rather than going on until the numbers overflow.
constexpr double kDivergenceFactor = 100;  // x the flux and current limits
constexpr double kDivergenceSpeed = 1000;  // [m/s]

std::string divergence(const Scenario& s, double peak_flux, double peak_current, double speed) {
  if (peak_current > kDivergenceFactor * s.controller.current_max)
    return fmt::format("|i_s| = {:.4g} A, beyond {} x the current limit {} A", peak_current,
                       kDivergenceFactor, s.controller.current_max);
  if (peak_flux > kDivergenceFactor * s.controller.flux_max)
    return fmt::format("|lambda_r| = {:.4g} Wb, beyond {} x the flux limit {} Wb", peak_flux,
                       kDivergenceFactor, s.controller.flux_max);
  if (std::fabs(speed) > kDivergenceSpeed)
    return fmt::format("|v| = {:.4g} m/s, beyond {} m/s", std::fabs(speed), kDivergenceSpeed);
  return {};
}

std::array<double, 3> leg_duty(const SwitchingPattern<double>& pattern) {
  std::array<double, 3> duty{};
  const double period = pattern.period();
  for (int i = 0; i < pattern.count; ++i) {
    const SwitchVector u = kSwitchStates[pattern.segments[i].state];
    const double share = pattern.segments[i].duration / period;
    duty[0] += u.u1 * share;
    duty[1] += u.u2 * share;
    duty[2] += u.u3 * share;
  }
  return duty;
}

}  // namespace

SimulationResult simulate(const Scenario& scenario, TraceSink* sink) {
  const std::unique_ptr<LoopController> controller = make_loop_controller(scenario);
  const double Tc = controller->period();
  const long steps = step_count(scenario);
  const auto voltages = voltage_table(scenario.vdc);
  Plant plant(scenario.plant, scenario.plant_substeps);

  SimulationResult result;
  StatisticsAccumulator statistics(scenario);
  SwitchIndex previous = kZeroLow;  // the inverter starts with all lower switches on

  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * Tc;
    const LimState<double> x = plant.state();
    const double load = scenario.load(t);
    const AlphaBeta<double> lambda_est = controller->secondary_flux_estimate();

    const auto started = std::chrono::steady_clock::now();
    const SwitchingPattern<double> pattern = controller->step(t, x, load);
    const auto finished = std::chrono::steady_clock::now();
    const std::int64_t controller_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(finished - started).count();

    int period_transitions = 0;
    double peak_flux = 0, peak_current = 0;
    bool finite = true;
    for (int i = 0; i < pattern.count && finite; ++i) {
      const SwitchSegment<double>& segment = pattern.segments[i];
      period_transitions += transitions(previous, segment.state);
      result.state_changes += segment.state != previous;
      previous = segment.state;
      if (segment.duration <= 0) continue;
      // Sub-steps no longer than Tc / plant_substeps, whatever the segment's length.
      const int substeps = std::max(
          1, static_cast<int>(std::ceil(scenario.plant_substeps * segment.duration / Tc - 1e-9)));
      finite = plant.advance(voltages[segment.state], load, segment.duration, substeps);
      peak_flux = std::max(peak_flux, plant.peak_flux());
      peak_current = std::max(peak_current, plant.peak_current());
    }
    result.leg_transitions += period_transitions;
    const TraceRow row{t,
                       scenario.reference(t),
                       x,
                       lambda_est,
                       leg_duty(pattern),
                       period_transitions,
                       electromagnetic_force(plant.coefficients(), x),
                       load};
    statistics.add(row, controller_ns);
    if (sink) sink->row(row);
    if (!finite) {
      result.failed = true;
      result.failure =
          fmt::format("plant state became non-finite between t = {:.6f} s and {:.6f} s", t, t + Tc);
      break;
    }
    if (std::string why = divergence(scenario, peak_flux, peak_current, plant.state().v);
        !why.empty()) {
      result.failed = true;
      result.failure =
          fmt::format("plant state diverged between t = {:.6f} s and {:.6f} s: {}", t, t + Tc, why);
      break;
    }
    result.peak_flux = std::max(result.peak_flux, peak_flux);
    result.peak_current = std::max(result.peak_current, peak_current);
    result.constraint_violations +=
        peak_flux > scenario.controller.flux_max || peak_current > scenario.controller.current_max;
    controller->observe(pattern, plant.state());
  }
  result.statistics = statistics.finish();
  const LoopCounters counters = controller->counters();
  result.infeasible_steps = counters.infeasible_steps;
  result.fault_steps = counters.fault_steps;
  result.nodes = counters.nodes;
  result.budget_exhausted_steps = counters.budget_exhausted_steps;
  return result;
}

}  // namespace enmpc::sim
