#pragma once
// simulate() for any Machine x Converter: steps a ClosedLoop through a scenario's duration,
// timing each decision, accumulating the figures of docs/metrics.md (the drive-quality ones
// from every plant sub-step point) and handing each row to a sink as it is produced.

#include <chrono>
#include <cstdint>

#include "closed_loop.hpp"
#include "run_statistics.hpp"
#include "simulation.hpp"

namespace enmpc::sim {

// Every plant point to the drive-quality figures and to the trace sink's, if it wants them.
class PointTee final : public PlantPointSink {
 public:
  PointTee(PlantPointSink* first, PlantPointSink* second) : first_(first), second_(second) {}
  void point(const PlantPoint& p) override {
    first_->point(p);
    if (second_) second_->point(p);
  }

 private:
  PlantPointSink *first_, *second_;
};

template <Machine M, Converter C>
SimulationResult simulate_loop(ClosedLoop<M, C>& loop, const Scenario& scenario, TraceSink* sink) {
  const long steps = step_count(scenario);
  SimulationResult result;
  StatisticsAccumulator statistics(scenario);
  DriveQualityAccumulator quality(drive_quality_setup(scenario));
  PointTee points(&quality, sink ? sink->plant_points() : nullptr);
  loop.set_point_sink(&points);
  loop.set_energy_accounting(true);  // the losses of the drive-quality figures
  for (long k = 0; k < steps; ++k) {
    const auto started = std::chrono::steady_clock::now();
    loop.decide();
    const auto finished = std::chrono::steady_clock::now();
    const std::int64_t controller_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(finished - started).count();
    const StepOutcome& step = loop.apply();
    result.leg_transitions += step.row.transitions;
    result.state_changes += step.state_changes;
    statistics.add(step.row, controller_ns,
                   {step.error_sq_integral, step.peak_error, step.current_sq_integral});
    quality.period(step.row.t, loop.period(), step.row.transitions, step.energy);
    result.energy += step.energy;
    if (sink) sink->row(step.row);
    if (step.failed) {
      result.failed = true;
      result.failure = step.failure;
      break;
    }
    result.peak_flux = std::max(result.peak_flux, step.peak_flux);
    result.peak_current = std::max(result.peak_current, step.peak_current);
    result.peak_neutral_point = std::max(result.peak_neutral_point, step.peak_neutral_point);
    result.constraint_violations += step.violation;
  }
  loop.set_point_sink(nullptr);
  result.statistics = statistics.finish();
  result.drive_quality = quality.finish();
  const LoopCounters counters = loop.controller().counters();
  result.infeasible_steps = counters.infeasible_steps;
  result.fault_steps = counters.fault_steps;
  result.nodes = counters.nodes;
  result.budget_exhausted_steps = counters.budget_exhausted_steps;
  result.solver_failures = counters.solver_failures;
  return result;
}

}  // namespace enmpc::sim
