// Soak: 60 s of simulated operation at 2 m/s with the load stepping every second
// (350 N <-> 500 N), ENMPC on each flux estimator. The heap stays flat (all allocations are
// setup and the reserved trace, the same number as for a 6 s run), the secondary-flux estimate
// stays within a bound of the true flux, and the speed keeps tracking second after second.
// The figures are printed; docs/HARDENING.md quotes them.

#include <gtest/gtest.h>

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "counting_allocator.hpp"
#include "sim/flux_estimator.hpp"
#include "sim/simulation.hpp"

namespace enmpc::sim {
namespace {

Scenario soak(double duration, FluxEstimatorKind estimator) {
  Scenario s;
  s.name = "soak";
  s.duration = duration;
  s.controller.set("flux_estimator", std::string(flux_estimator_name(estimator)));
  std::vector<Breakpoint> steps;
  for (int second = 1; second < static_cast<int>(duration); ++second)
    steps.push_back({static_cast<double>(second), second % 2 ? 500.0 : 350.0});
  s.load = StepProfile(350.0, steps);
  return s;
}

struct SoakFigures {
  double worst_rms_per_second = 0;  // [m/s], over seconds 1..59
  double last_rms = 0;              // [m/s], second 59..60
  double worst_flux_error = 0;      // max |lambda_est - lambda| after 0.2 s [Wb]
  double first_flux_error = 0;      // max over second 1..2 [Wb]
  double last_flux_error = 0;       // max over second 59..60 [Wb]
  double worst_relative_flux = 0;   // max |lambda_est - lambda| / |lambda| after 0.2 s
};

// The per-second figures, gathered row by row as the run streams them.
class SoakSink : public TraceSink {
 public:
  explicit SoakSink(double duration)
      : seconds_(static_cast<int>(duration)),
        sum_(seconds_, 0.0),
        flux_(seconds_, 0.0),
        count_(seconds_, 0) {}
  void row(const TraceRow& row) override {
    ++rows;
    const int second = std::min(seconds_ - 1, static_cast<int>(row.t));
    const double e = row.w - row.x.v;
    sum_[second] += e * e;
    ++count_[second];
    if (row.t < 0.2) return;
    const double flux_error = std::hypot(row.lambda_est.alpha - row.x.lambda_alpha,
                                         row.lambda_est.beta - row.x.lambda_beta);
    flux_[second] = std::max(flux_[second], flux_error);
    f_.worst_relative_flux = std::max(f_.worst_relative_flux, flux_error / row.x.flux_magnitude());
  }
  SoakFigures figures() const {
    SoakFigures f = f_;
    for (int s = 1; s < seconds_; ++s)
      f.worst_rms_per_second =
          std::max(f.worst_rms_per_second, std::sqrt(sum_[s] / static_cast<double>(count_[s])));
    f.last_rms = std::sqrt(sum_[seconds_ - 1] / static_cast<double>(count_[seconds_ - 1]));
    f.worst_flux_error = *std::max_element(flux_.begin(), flux_.end());
    f.first_flux_error = flux_[1];
    f.last_flux_error = flux_[seconds_ - 1];
    return f;
  }
  long rows = 0;

 private:
  int seconds_;
  std::vector<double> sum_, flux_;
  std::vector<long> count_;
  SoakFigures f_;
};

struct Heap {
  std::uint64_t allocations, bytes;
};

Heap run(const Scenario& s, SimulationResult& result, TraceSink* sink) {
  test::CountAllocations count;
  result = simulate(s, sink);
  return {count.allocations(), count.bytes()};
}

// `tracks`: assert the speed and flux bounds (false: figures printed only).
void soak_with(FluxEstimatorKind estimator, bool tracks, double rms_bound, double flux_bound) {
  const double duration = 60;
  const Scenario s = soak(duration, estimator);
  ASSERT_EQ(validate(s), "");
  const std::size_t in_use_before = mallinfo2().uordblks;
  SimulationResult shorter, result;
  SoakSink short_sink(6), sink(duration);
  const Heap short_heap = run(soak(6, estimator), shorter, &short_sink);
  const Heap heap = run(s, result, &sink);
  ASSERT_FALSE(result.failed) << result.failure;
  ASSERT_EQ(sink.rows, 600000);
  ASSERT_EQ(result.statistics.steps, 600000);
  // All the run's heap is setup (the rows stream to the sink): no more allocations and no
  // more bytes than a 6 s run but its result's strings, and less than 2 MB in all.
  // The two runs' results may differ by a few strings (a metric null in one with its reason,
  // summary.json's null_reasons); anything per step or per second would be thousands.
  constexpr std::size_t kResultAllocations = 64, kResultBytes = 64u << 10;
  EXPECT_LE(heap.allocations, short_heap.allocations + kResultAllocations);
  EXPECT_LE(heap.bytes, short_heap.bytes + kResultBytes);
  EXPECT_LE(heap.bytes, 2u << 20);
  const SoakFigures f = sink.figures();
  std::printf(
      "soak %s: %llu allocations (%llu for 6 s), %.2f MB (%.2f MB for 6 s); speed rms "
      "error per second worst %.5f m/s, last %.5f m/s; |flux estimate - flux| worst %.5f Wb "
      "(%.2f %%), second 1-2 %.5f Wb, second 59-60 %.5f Wb; fault %ld infeasible %ld "
      "violations %ld\n",
      flux_estimator_name(estimator), static_cast<unsigned long long>(heap.allocations),
      static_cast<unsigned long long>(short_heap.allocations),
      static_cast<double>(heap.bytes) / 1e6, static_cast<double>(short_heap.bytes) / 1e6,
      f.worst_rms_per_second, f.last_rms, f.worst_flux_error, 100 * f.worst_relative_flux,
      f.first_flux_error, f.last_flux_error, result.fault_steps, result.infeasible_steps,
      result.constraint_violations);
  EXPECT_EQ(result.fault_steps, 0);
  if (tracks) {
    EXPECT_LT(f.worst_rms_per_second, rms_bound);
    EXPECT_LT(f.last_rms, rms_bound);
    EXPECT_LT(f.worst_flux_error, flux_bound);
    EXPECT_LT(f.last_flux_error, flux_bound);
    EXPECT_EQ(result.constraint_violations, 0);
  }
  result = {};
  shorter = {};
  // Nothing outlives the runs (gtest's own bookkeeping aside: 64 kB of slack).
  const std::size_t in_use_after = mallinfo2().uordblks;
  if (test::kCountsMalloc) {
    EXPECT_LE(in_use_after, in_use_before + (64u << 10)) << in_use_before << " -> " << in_use_after;
  }
}

// Bounds: measured 0.0052 m/s and 0.00019 Wb (voltage model), 0.0052 m/s and 0.00023 Wb
// (current-model blend), with margin; no drift: the last second is as good as the first.
TEST(Soak, SixtySecondsVoltageModel) {
  soak_with(FluxEstimatorKind::kVoltageModel, true, 0.008, 0.001);
}
TEST(Soak, SixtySecondsCurrentModelBlend) {
  soak_with(FluxEstimatorKind::kCurrentModelBlend, true, 0.008, 0.001);
}

}  // namespace
}  // namespace enmpc::sim
