// Classical DTC: the switching table against Takahashi & Noguchi's published table written here
// in its textbook form, the sectors, the zero-vector choice, faults, and the closed loop of the
// paper's experiment on sim::Plant.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "baseline_harness.hpp"
#include "enmpc/control/dtc.hpp"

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
  const DtcDecision<double> d = dtc.step({{0, 0}, 0, 1});
  EXPECT_FALSE(d.fault);
  EXPECT_EQ(d.flux_demand, FluxDemand::kIncrease);
  EXPECT_EQ(d.force_demand, ForceDemand::kIncrease);
  EXPECT_EQ(d.switch_state, 5);  // V2 = (1,0,1) at 60 deg
  // Reference below the speed: force down, flux still up -> V6 = (1,1,0) at 300 deg.
  dtc.reset();
  EXPECT_EQ(dtc.step({{0, 0}, 1, 0}).switch_state, 3);
}

TEST(Dtc, NonFiniteInputGivesAZeroStateAndAFault) {
  Dtc<double> dtc(DtcParams<double>{});
  dtc.reset(3);  // (1,1,0) applied: (1,1,1) is one transition away
  const DtcDecision<double> d = dtc.step({{NAN, 0}, 0, 1});
  EXPECT_TRUE(d.fault);
  EXPECT_EQ(d.switch_state, kZeroHigh);
  EXPECT_EQ(dtc.fault_steps(), 1u);
  DtcParams<double> bad;
  bad.Ts = -1;
  Dtc<double> broken(bad);
  EXPECT_EQ(broken.error(), Error::kDtcNonPositiveTs);
  EXPECT_TRUE(broken.step({{0, 0}, 0, 1}).fault);
  EXPECT_STRNE(describe(Error::kDtcNegativeBand), "unknown");
}

TEST(Dtc, FloatCompiles) {
  Dtc<float> dtc(DtcParams<float>{});
  EXPECT_FALSE(dtc.step({{1.0f, 0.0f}, 0.0f, 1.0f}).fault);
}

test::RunFigures run_dtc(double speed, double Ts, DtcParams<double> p = {}) {
  p.Ts = Ts;
  Dtc<double> dtc(p);
  test::Experiment e;
  e.final_speed = speed;
  e.settle_band = 0.02;  // the 5 ms mean of the DTC speed ripple stays above 0.003 m/s
  e.substeps = Ts > 50e-6 ? 4 : 1;
  const test::RunFigures f =
      test::run_experiment(e, p.vdc, [&](const LimState<double>& x, double w, double) {
        const DtcDecision<double> d = dtc.step({{x.i_alpha, x.i_beta}, x.v, w});
        return SwitchingPattern<double>::hold(d.switch_state, p.Ts);
      });
  std::printf(
      "DTC Ts=%g us v*=%g: rms %.4f max %.4f settle(+-0.02) start %.4f load %.4f "
      "transitions/s %.0f |i|max %.1f |lambda_r|max %.3f\n",
      Ts * 1e6, speed, f.rms_speed_error, f.max_speed_error, f.settling_start, f.settling_load,
      f.transitions_per_s, f.max_current, f.max_flux);
  return f;
}

// Bounds: measured with the defaults (rms ~0.020-0.021 m/s, load settling 0.034-0.038 s,
// 8262 / 4159 transitions/s at 100 us, 11461 / 5032 at 25 us), with margin.
void expect_dtc_tracks(const test::RunFigures& f, double speed, double max_transitions) {
  ASSERT_TRUE(f.finite);
  EXPECT_NEAR(f.final_speed, speed, 0.03);
  EXPECT_LT(f.rms_speed_error, 0.03);
  EXPECT_LT(f.max_speed_error, 0.25);
  EXPECT_GE(f.settling_load, 0);
  EXPECT_LT(f.settling_load, 0.1);  // the paper: about 0.1 s after the load step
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
  EXPECT_GE(f.settling_start, 0);
  EXPECT_LT(f.settling_start, 0.1);
}
TEST(DtcClosedLoop, TracksAt25us) {
  expect_dtc_tracks(run_dtc(2.0, 25e-6), 2.0, 16000);
  expect_dtc_tracks(run_dtc(0.1, 25e-6), 0.1, 8000);
}
TEST(DtcClosedLoop, At100usTransitionsCannotExceed30000PerSecond) {
  // 3 legs at most per period: 3/Ts. Narrow bands push towards the bound.
  DtcParams<double> p;
  p.force_band = 1;
  p.flux_band = 0.001;
  const auto f = run_dtc(2.0, 100e-6, p);
  EXPECT_LE(f.transitions_per_s, 30000);
}
TEST(DtcClosedLoop, NarrowBandsAt10usSwitchFarMore) {
  // How a DTC reaches the paper's tens of thousands of transitions per second: fast sampling
  // and narrow bands (printed for studies/reproduction/README.md).
  DtcParams<double> p;
  p.force_band = 20;
  p.flux_band = 0.002;
  const auto f = run_dtc(2.0, 10e-6, p);
  EXPECT_GT(f.transitions_per_s, 2 * run_dtc(2.0, 10e-6).transitions_per_s);
}

}  // namespace
}  // namespace enmpc
