// Classical DTC: the switching table against Takahashi & Noguchi's published table written here
// in its textbook form, the sectors, the zero-vector choice, faults, and the closed loop of the
// paper's experiment through the product's loop (sim::simulate).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <numbers>
#include <utility>

#include "enmpc/control/dtc.hpp"
#include "sim/metrics.hpp"
#include "sim/simulation.hpp"
#include "sim/trace_sink.hpp"

namespace enmpc {
namespace {

constexpr double kPi = std::numbers::pi;

// The U index (eq 10) whose eq-9 voltage points at `degrees`, found from the voltages
// themselves, independently of kActiveStatesByAngle.
int state_at_angle(double degrees) {
  for (int i = 0; i < 6; ++i) {
    const AlphaBeta<double> v = primary_voltage(kSwitchStates[i], 1.0);
    double a = std::atan2(v.beta, v.alpha) * 180 / kPi;
    if (a < 0) a += 360;
    if (std::abs(a - degrees) < 1e-9 || std::abs(a - degrees - 360) < 1e-9) return i;
  }
  return -1;
}

TEST(Dtc, ActiveStatesByAngleFollowEq9) {
  // Eq (9): phase b at -120 deg, c at +120 deg, so (1,0,1) is at 60 deg and (1,1,0) at 300.
  EXPECT_EQ(state_at_angle(0), 0);    // (1,0,0)
  EXPECT_EQ(state_at_angle(60), 5);   // (1,0,1)
  EXPECT_EQ(state_at_angle(120), 2);  // (0,0,1)
  EXPECT_EQ(state_at_angle(180), 4);  // (0,1,1)
  EXPECT_EQ(state_at_angle(240), 1);  // (0,1,0)
  EXPECT_EQ(state_at_angle(300), 3);  // (1,1,0)
  for (int k = 0; k < 6; ++k) EXPECT_EQ(kActiveStatesByAngle[k], state_at_angle(60.0 * k));
}

TEST(Dtc, SwitchingTableIsTakahashis) {
  // Takahashi & Noguchi (1986) / Vas, "Sensorless vector and direct torque control" (1998),
  // Table 3.1: V1..V6 at 0, 60, ..., 300 deg, sector n centred on Vn; 0 = a zero vector.
  // Rows: (flux up, torque up), (up, zero), (up, down), (down, up), (down, zero), (down, down).
  constexpr int kTable[6][6] = {
      {2, 3, 4, 5, 6, 1}, {0, 0, 0, 0, 0, 0}, {6, 1, 2, 3, 4, 5},
      {3, 4, 5, 6, 1, 2}, {0, 0, 0, 0, 0, 0}, {5, 6, 1, 2, 3, 4},
  };
  const FluxDemand flux[6] = {FluxDemand::kIncrease, FluxDemand::kIncrease, FluxDemand::kIncrease,
                              FluxDemand::kDecrease, FluxDemand::kDecrease, FluxDemand::kDecrease};
  const ForceDemand force[6] = {ForceDemand::kIncrease, ForceDemand::kHold, ForceDemand::kDecrease,
                                ForceDemand::kIncrease, ForceDemand::kHold, ForceDemand::kDecrease};
  for (int row = 0; row < 6; ++row) {
    for (int sector = 1; sector <= 6; ++sector) {
      const int vn = kTable[row][sector - 1];
      const SwitchIndex got = takahashi_vector(sector - 1, flux[row], force[row]);
      if (vn == 0) {
        EXPECT_TRUE(got == kZeroLow || got == kZeroHigh) << row << " " << sector;
      } else {
        EXPECT_EQ(got, state_at_angle(60.0 * (vn - 1))) << "row " << row << " sector " << sector;
      }
    }
  }
}

TEST(Dtc, SectorsAreCentredOnTheActiveVectors) {
  for (int k = 0; k < 6; ++k) {
    for (double offset : {-29.9, 0.0, 29.9}) {
      const double a = (60.0 * k + offset) * kPi / 180;
      EXPECT_EQ(sector_of(AlphaBeta<double>{0.2 * std::cos(a), 0.2 * std::sin(a)}), k)
          << k << " " << offset;
    }
  }
  // Anti-test: 31 deg belongs to the next sector.
  EXPECT_EQ(sector_of(AlphaBeta<double>{std::cos(31 * kPi / 180), std::sin(31 * kPi / 180)}), 1);
}

TEST(Dtc, ZeroVectorNeedsFewestTransitions) {
  for (int from = 0; from < kSwitchStateCount; ++from) {
    const auto s = kSwitchStates[from];
    const int ones = s.u1 + s.u2 + s.u3;
    EXPECT_EQ(nearest_zero_state(static_cast<SwitchIndex>(from)), ones >= 2 ? kZeroHigh : kZeroLow);
  }
}

TEST(Dtc, ForceAndFluxComparatorsPickTheTableVector) {
  DtcParams<double> p;
  Dtc<double> dtc(p);
  ASSERT_EQ(dtc.error(), Error::kNone);
  // Flux zero (below the reference), speed far below its reference: flux up, force up, sector 0.
  const DtcDecision<double> d = dtc.step(measured_current_and_speed<double>({0, 0}, 0, 1));
  EXPECT_FALSE(d.fault);
  EXPECT_EQ(d.flux_demand, FluxDemand::kIncrease);
  EXPECT_EQ(d.force_demand, ForceDemand::kIncrease);
  EXPECT_EQ(d.switch_state, 5);  // V2 = (1,0,1) at 60 deg
  // Reference below the speed: force down, flux still up -> V6 = (1,1,0) at 300 deg.
  dtc.reset();
  EXPECT_EQ(dtc.step(measured_current_and_speed<double>({0, 0}, 1, 0)).switch_state, 3);
}

TEST(Dtc, NonFiniteInputGivesAZeroStateAndAFault) {
  Dtc<double> dtc(DtcParams<double>{});
  dtc.reset(3);  // (1,1,0) applied: (1,1,1) is one transition away
  const DtcDecision<double> d = dtc.step(measured_current_and_speed<double>({NAN, 0}, 0, 1));
  EXPECT_TRUE(d.fault);
  EXPECT_EQ(d.switch_state, kZeroHigh);
  EXPECT_EQ(dtc.fault_steps(), 1u);
  DtcParams<double> bad;
  bad.Ts = -1;
  Dtc<double> broken(bad);
  EXPECT_EQ(broken.error(), Error::kDtcNonPositiveTs);
  EXPECT_TRUE(broken.step(measured_current_and_speed<double>({0, 0}, 0, 1)).fault);
  EXPECT_STRNE(describe(Error::kDtcNegativeBand), "unknown");
}

TEST(Dtc, FloatCompiles) {
  Dtc<float> dtc(DtcParams<float>{});
  EXPECT_FALSE(dtc.step(measured_current_and_speed<float>({1.0f, 0.0f}, 0.0f, 1.0f)).fault);
}

// The paper's experiment (Section V: ramp to `speed` in 0.2 s, 350 N stepping to 500 N at
// 0.5 s, 1 s) with DTC at period `Ts` and the given keys, run by the product's loop
// (sim::simulate) and judged by its metrics (docs/metrics.md).
struct DtcRun {
  sim::Metrics metrics;
  double final_speed = 0;  // at the last control instant [m/s]
};

DtcRun run_dtc(double speed, double Ts,
               std::initializer_list<std::pair<const char*, double>> keys = {}) {
  sim::Scenario s;
  s.label = "DTC";
  s.controller = {"dtc", {}};
  s.controller.set("period", Ts);
  for (const auto& [key, value] : keys) s.controller.set(key, value);
  s.reference = sim::ramp_then_hold(speed, 0.2);
  s.settle_band = 0.02;  // the 5 ms mean of the DTC speed ripple stays above 0.003 m/s
  EXPECT_EQ(sim::validate(s), "");
  sim::TraceRecorder rows;
  const sim::SimulationResult r = sim::simulate(s, &rows);
  EXPECT_FALSE(r.failed) << r.failure;
  DtcRun run;
  run.metrics = sim::compute_metrics(s, r);
  run.final_speed = rows.rows.empty() ? NAN : rows.rows.back().x.v;
  const sim::Metrics& m = run.metrics;
  std::printf(
      "DTC Ts=%g us v*=%g: rms %.4f max %.4f settle(+-0.02) start %.4f load %.4f "
      "transitions/s %.0f |i|max %.1f |lambda_r|max %.3f\n",
      Ts * 1e6, speed, m.rms_speed_error, m.max_speed_error, m.settling_time_start,
      m.settling_time_load, m.transitions_per_s, m.max_current, m.max_flux);
  return run;
}

// Bounds: measured with the defaults in the product's loop (10 RK4 sub-steps a period), 2 and
// 0.1 m/s: at 100 us rms 0.0096 / 0.0095 m/s, max 0.080 / 0.090 m/s, load settling 0.018 s,
// 8269 / 4232 transitions/s; at 25 us rms 0.0081 / 0.0083 m/s, 11408 / 5039 transitions/s. The
// rms bound is 1.5 x the largest; the load settling bound is the paper's (about 0.1 s).
void expect_dtc_tracks(const DtcRun& run, double speed, double max_transitions) {
  const sim::Metrics& f = run.metrics;
  EXPECT_NEAR(run.final_speed, speed, 0.03);
  EXPECT_LT(f.rms_speed_error, 0.015);
  EXPECT_LT(f.max_speed_error, 0.25);
  EXPECT_GE(f.settling_time_load, 0);
  EXPECT_LT(f.settling_time_load, 0.1);  // the paper: about 0.1 s after the load step
  EXPECT_LT(f.max_current, 50);
  EXPECT_LT(f.max_flux, 0.45);
  EXPECT_GT(f.transitions_per_s, 1000);
  EXPECT_LT(f.transitions_per_s, max_transitions);
}

TEST(DtcClosedLoop, TracksTwoMetresPerSecondAt100us) {
  // At 100 us and 2 m/s the 5 ms mean error hovers near the +-0.02 m/s band until ~0.49 s, so
  // the start settling time is printed but not asserted.
  expect_dtc_tracks(run_dtc(2.0, 100e-6), 2.0, 12000);
}
TEST(DtcClosedLoop, TracksATenthOfAMetrePerSecondAt100us) {
  const auto f = run_dtc(0.1, 100e-6);
  expect_dtc_tracks(f, 0.1, 8000);
  EXPECT_GE(f.metrics.settling_time_start, 0);
  EXPECT_LT(f.metrics.settling_time_start, 0.1);
}
TEST(DtcClosedLoop, TracksAt25us) {
  expect_dtc_tracks(run_dtc(2.0, 25e-6), 2.0, 16000);
  expect_dtc_tracks(run_dtc(0.1, 25e-6), 0.1, 8000);
}
TEST(DtcClosedLoop, At100usTransitionsCannotExceed30000PerSecond) {
  // 3 legs at most per period: 3/Ts. Narrow bands push towards the bound.
  const auto f = run_dtc(2.0, 100e-6, {{"force_band", 1}, {"flux_band", 0.001}});
  EXPECT_LE(f.metrics.transitions_per_s, 30000);
}
TEST(DtcClosedLoop, NarrowBandsAt10usSwitchFarMore) {
  // How a DTC reaches the paper's tens of thousands of transitions per second: fast sampling
  // and narrow bands (printed for studies/reproduction/README.md).
  const auto f = run_dtc(2.0, 10e-6, {{"force_band", 20}, {"flux_band", 0.002}});
  EXPECT_GT(f.metrics.transitions_per_s, 2 * run_dtc(2.0, 10e-6).metrics.transitions_per_s);
}

}  // namespace
}  // namespace enmpc
