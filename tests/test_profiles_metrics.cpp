// Profiles and the metrics of a run, on hand-made traces with known answers.

#include <gtest/gtest.h>

#include <cmath>

#include "sim/metrics.hpp"
#include "sim/profiles.hpp"
#include "sim/writers.hpp"

namespace enmpc::sim {
namespace {

TEST(Profiles, RampThenHold) {
  const auto w = ramp_then_hold(2.0, 0.2);
  EXPECT_DOUBLE_EQ(w(0), 0);
  EXPECT_DOUBLE_EQ(w(0.1), 1.0);
  EXPECT_DOUBLE_EQ(w(0.2), 2.0);
  EXPECT_DOUBLE_EQ(w(5), 2.0);
  EXPECT_DOUBLE_EQ(w.settled_from(), 0.2);
}

TEST(Profiles, StepsAndChecks) {
  const StepProfile load(350, {{0.5, 500}, {0.8, 100}});
  EXPECT_EQ(load(0.4999), 350);
  EXPECT_EQ(load(0.5), 500);
  EXPECT_EQ(load(0.9), 100);
  EXPECT_FALSE(StepProfile(0, {{0.5, 1}, {0.4, 2}}).check().empty());
  EXPECT_FALSE(PiecewiseLinearProfile({{0, NAN}}).check().empty());
  EXPECT_TRUE(PiecewiseLinearProfile({{0, 0}, {0.1, 1}, {0.1, 2}}).check().empty());
}

// A trace whose speed error is `error(t)` and whose switch state toggles leg 1 every step.
SimulationResult synthetic(const Scenario& s, double (*error)(double)) {
  SimulationResult r;
  StatisticsAccumulator statistics(s);
  const long steps = step_count(s);
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * control_period(s);
    TraceRow row{};
    row.t = t;
    row.w = s.reference(t);
    row.x.v = row.w + error(t);
    statistics.add(row, k % 100 == 0 ? 1000 : 100, PeriodIntegrals{});
  }
  r.statistics = statistics.finish();
  r.leg_transitions = steps;
  r.state_changes = steps;
  return r;
}

TEST(Metrics, SwitchingAndErrorsOnAKnownTrace) {
  Scenario s;
  s.duration = 1.0;
  const auto r = synthetic(s, [](double t) { return t >= 0.2 ? 0.01 : 1.0; });
  const Metrics m = compute_metrics(s, r);
  EXPECT_NEAR(m.transitions_per_s, 10000, 1e-6);
  EXPECT_NEAR(m.device_switching_hz, 10000.0 / 6, 1e-6);
  EXPECT_NEAR(m.rms_speed_error, 0.01, 1e-12);
  EXPECT_NEAR(m.max_speed_error, 0.01, 1e-12);
  EXPECT_NEAR(m.controller_ns.max_ns, 1000, 0);
  EXPECT_NEAR(m.controller_ns.p50_ns, 100, 0);
}

TEST(Metrics, SettlingTimesFromStartAndAfterTheLoadStep) {
  Scenario s;  // load step at 0.5 s, band 3 mm/s on the 5 ms mean
  const auto r = synthetic(s, [](double t) {
    if (t < 0.02) return -0.5;               // far off for 20 ms
    if (t >= 0.5 && t < 0.53) return -0.02;  // a 30 ms dip after the load step
    return 0.0;
  });
  const Metrics m = compute_metrics(s, r);
  // The 5 ms window mean of a step from -0.5 to 0 enters +-0.003 within 5 ms of 0.02 s.
  EXPECT_GT(m.settling_time_start, 0.02);
  EXPECT_LT(m.settling_time_start, 0.025 + 1e-9);
  EXPECT_GT(m.settling_time_load, 0.03);
  EXPECT_LT(m.settling_time_load, 0.035 + 1e-9);
}

// "Never" is no number (kNever, NaN): null in summary.json, never -1 (docs/metrics.md).
TEST(Metrics, NeverSettledIsNoNumber) {
  Scenario s;
  const auto r = synthetic(s, [](double) { return 0.1; });
  const Metrics m = compute_metrics(s, r);
  EXPECT_TRUE(std::isnan(m.settling_time_start));
  EXPECT_TRUE(std::isnan(m.settling_time_load));
  const nlohmann::json summary = summary_json(s, r, m);
  EXPECT_EQ(summary["settling_time_start"].dump(), "null");  // as summary.json writes it
  EXPECT_EQ(summary["settling_time_load"].dump(), "null");
}

}  // namespace
}  // namespace enmpc::sim
