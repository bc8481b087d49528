// The closed loop of Fig. 2 at the paper's two speeds: tracking within measured bounds, the
// limits held, and runs repeatable to the byte.

#include <gtest/gtest.h>

#include "sim/metrics.hpp"
#include "sim/simulation.hpp"
#include "sim/writers.hpp"

namespace enmpc::sim {
namespace {

// The paper's objective (13); the trade-off formulation has its own tests (test_tradeoff.cpp).
Scenario at_speed(double speed) {
  Scenario s;
  s.controller.set("formulation", "paper");
  s.reference = ramp_then_hold(speed, 0.2);
  return s;
}

// Bounds: measured with Vdc = 400 V (docs/metrics.md gives the measured values), with margin.
void expect_tracks(const Scenario& s, double rms_bound) {
  ASSERT_EQ(validate(s), "");
  const SimulationResult r = simulate(s);
  ASSERT_FALSE(r.failed) << r.failure;
  const Metrics m = compute_metrics(s, r);
  EXPECT_LT(m.rms_speed_error, rms_bound);
  EXPECT_LT(m.max_speed_error, 0.04);
  EXPECT_GE(m.settling_time_start, 0);
  EXPECT_LT(m.settling_time_start, 0.02);
  EXPECT_GE(m.settling_time_load, 0);
  EXPECT_LT(m.settling_time_load, 0.02);
  EXPECT_LE(m.max_flux, 0.45);
  EXPECT_LE(m.max_current, 50);
  EXPECT_EQ(m.constraint_violations, 0);
  EXPECT_EQ(m.infeasible_steps, 0);
  EXPECT_EQ(m.fault_steps, 0);
  EXPECT_GT(m.transitions_per_s, 500);
  EXPECT_LT(m.transitions_per_s, 20000);
}

TEST(ClosedLoop, HighSpeed2MetresPerSecondTracks) {
  expect_tracks(at_speed(2.0), 0.008);
}
TEST(ClosedLoop, LowSpeedTenthMetrePerSecondTracks) {
  expect_tracks(at_speed(0.1), 0.008);
}

TEST(ClosedLoop, TrueFluxAlsoTracks) {
  Scenario s = at_speed(2.0);
  s.controller.set("flux_source", "true");
  expect_tracks(s, 0.008);
}

TEST(ClosedLoop, WithoutLoadKnowledgeTheIntegralTermRemovesTheOffset) {
  // Anti-test: with Pi = 0 the unknown 350-500 N load leaves a large steady error.
  Scenario s = at_speed(2.0);
  s.controller.set("Pi", 0.0);
  const Metrics without = compute_metrics(s, simulate(s));
  const Metrics with = compute_metrics(at_speed(2.0), simulate(at_speed(2.0)));
  EXPECT_GT(without.rms_speed_error, 5 * with.rms_speed_error);
}

TEST(ClosedLoop, IdenticalInputsGiveIdenticalTraces) {
  const Scenario s = at_speed(2.0);
  TraceRecorder a, b, c;
  simulate(s, &a);
  simulate(s, &b);
  EXPECT_EQ(trace_csv(a.rows), trace_csv(b.rows));
  Scenario other = s;
  other.load = StepProfile(351, {{0.5, 500}});
  simulate(other, &c);
  EXPECT_NE(trace_csv(a.rows), trace_csv(c.rows));
}

TEST(ClosedLoop, TraceHasTheDocumentedColumnsAndOneRowPerStep) {
  Scenario s = at_speed(2.0);
  s.duration = 0.01;
  TraceRecorder rows;
  simulate(s, &rows);
  const std::string csv = trace_csv(rows.rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,w,v,i_alpha,i_beta,lambda_alpha,lambda_beta,lambda_alpha_est,lambda_beta_est,u1,u2,"
            "u3,F_e,F_L");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 100);
}

}  // namespace
}  // namespace enmpc::sim
