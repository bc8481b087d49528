// PI controller (anti-windup), and indirect rotor-flux-oriented control with SVPWM on
// sim::Plant: tracking, field orientation against the plant's true secondary flux, transitions.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "baseline_harness.hpp"
#include "enmpc/control/foc.hpp"
#include "enmpc/control/pi_controller.hpp"

namespace enmpc {
namespace {

TEST(PiController, ProportionalPlusForwardEulerIntegral) {
  PiController<double> pi(PiParams<double>{2.0, 10.0, -100, 100});
  EXPECT_DOUBLE_EQ(pi.step(1.0, 0.1), 2.0);  // u = Kp e + I(k) with I(0) = 0
  EXPECT_DOUBLE_EQ(pi.integral(), 1.0);      // I += Ki dt e
  EXPECT_DOUBLE_EQ(pi.step(1.0, 0.1), 3.0);
  EXPECT_DOUBLE_EQ(pi.step(0.0, 0.1, 5.0), 7.0);  // feed-forward added
}

TEST(PiController, ConditionalIntegrationStopsWindup) {
  PiController<double> pi(PiParams<double>{1.0, 100.0, -10, 10});
  for (int k = 0; k < 1000; ++k) pi.step(50.0, 0.01);  // saturated high for 10 s
  EXPECT_TRUE(pi.saturated());
  EXPECT_LE(pi.integral(), 10.0);
  // Error reversal leaves saturation at once (a wound-up integral would hold it at +10).
  EXPECT_LT(pi.step(-15.0, 0.01), 0.0);
  // Anti-test: limits far away, the same sequence winds the integral up.
  PiController<double> loose(PiParams<double>{1.0, 100.0, -1e9, 1e9});
  for (int k = 0; k < 1000; ++k) loose.step(50.0, 0.01);
  EXPECT_GT(loose.integral(), 1e4);
}

TEST(PiController, ValidatesAndIgnoresNonFinite) {
  EXPECT_EQ((PiParams<double>{-1, 0, -1, 1}.validate()), Error::kPiNegativeGain);
  EXPECT_EQ((PiParams<double>{1, 0, 1, -1}.validate()), Error::kPiLimitsReversed);
  PiController<double> pi(PiParams<double>{1, 1, -1, 1});
  EXPECT_DOUBLE_EQ(pi.step(NAN, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(pi.integral(), 0.0);
}

struct FocRun {
  test::RunFigures figures;
  double worst_angle_error = 0;  // |controller angle - true lambda_r angle| after 0.3 s [rad]
  double flux_min = 1e9, flux_max = 0;  // true |lambda_r| after 0.3 s [Wb]
  int overmodulated = 0;
};

FocRun run_foc(double speed, FocParams<double> p = {}) {
  Foc<double> foc(p);
  test::Experiment e;
  e.final_speed = speed;
  FocRun run;
  run.figures = test::run_experiment(e, p.vdc, [&](const LimState<double>& x, double w, double t) {
    const FocDecision<double> d = foc.step({{x.i_alpha, x.i_beta}, x.v, w});
    run.overmodulated += d.overmodulated;
    if (t > 0.3) {
      const double true_angle = std::atan2(x.lambda_beta, x.lambda_alpha);
      run.worst_angle_error =
          std::max(run.worst_angle_error,
                   std::abs(std::remainder(d.angle - true_angle, 2 * std::numbers::pi)));
      run.flux_min = std::min(run.flux_min, x.flux_magnitude());
      run.flux_max = std::max(run.flux_max, x.flux_magnitude());
    }
    return d.pattern;
  });
  const auto& f = run.figures;
  std::printf(
      "FOC fc=%g Hz v*=%g: rms %.5f max %.4f settle(+-%.3f) start %.4f load %.4f "
      "transitions/s %.0f |i|max %.1f |lambda_r| %.4f..%.4f angle err %.4f rad\n",
      p.carrier_frequency, speed, f.rms_speed_error, f.max_speed_error, e.settle_band,
      f.settling_start, f.settling_load, f.transitions_per_s, f.max_current, run.flux_min,
      run.flux_max, run.worst_angle_error);
  return run;
}

// Bounds: measured with the defaults (rms 0.011 m/s at both speeds, mostly the load-step dip
// of ~0.10 m/s; settling within +-0.003 m/s), with margin.
void expect_foc_tracks(const FocRun& run, double speed) {
  const auto& f = run.figures;
  ASSERT_TRUE(f.finite);
  EXPECT_NEAR(f.final_speed, speed, 0.005);
  EXPECT_LT(f.rms_speed_error, 0.015);
  EXPECT_LT(f.max_speed_error, 0.12);
  EXPECT_GE(f.settling_load, 0);
  EXPECT_LT(f.settling_load, 0.05);
  EXPECT_GE(f.settling_start, 0);
  EXPECT_LT(f.max_current, 50);
  EXPECT_LT(f.max_flux, 0.45);
  // 3 legs x 2 transitions x 5 kHz.
  EXPECT_NEAR(f.transitions_per_s, 30000, 100);
  EXPECT_EQ(run.overmodulated, 0);
  // Indirect orientation with the nominal model holds the true flux on the d axis.
  EXPECT_LT(run.worst_angle_error, 0.05);
  EXPECT_GT(run.flux_min, 0.19);
  EXPECT_LT(run.flux_max, 0.21);
}

TEST(FocClosedLoop, TracksTwoMetresPerSecond) {
  expect_foc_tracks(run_foc(2.0), 2.0);
}
TEST(FocClosedLoop, TracksATenthOfAMetrePerSecond) {
  expect_foc_tracks(run_foc(0.1), 0.1);
}

TEST(FocClosedLoop, TransitionsScaleWithTheCarrier) {
  FocParams<double> p;
  p.carrier_frequency = 2000;
  const FocRun run = run_foc(2.0, p);
  EXPECT_NEAR(run.figures.transitions_per_s, 12000, 100);
}

TEST(FocClosedLoop, WithoutOrientationTheFluxIsLost) {
  // Anti-test: the slip term is what orients the flux; a controller model with Rr x 3 puts
  // the angle elsewhere and the true flux leaves its reference.
  FocParams<double> p;
  p.model.Rr *= 3;
  const FocRun run = run_foc(2.0, p);
  EXPECT_GT(run.worst_angle_error, 0.1);
}

TEST(Foc, FaultsAndValidation) {
  Foc<double> foc(FocParams<double>{});
  const FocDecision<double> d = foc.step({{NAN, 0}, 0, 1});
  EXPECT_TRUE(d.fault);
  ASSERT_EQ(d.pattern.count, 1);
  EXPECT_EQ(d.pattern.segments[0].state, kZeroLow);
  EXPECT_DOUBLE_EQ(d.pattern.period(), 200e-6);
  FocParams<double> bad;
  bad.rotor_flux_reference = 2.0;  // id* = 83 A > 50 A
  EXPECT_EQ(bad.validate(), Error::kFocFluxNeedsTooMuchCurrent);
  EXPECT_TRUE(Foc<double>(bad).step({{0, 0}, 0, 1}).fault);
}

TEST(Foc, FloatCompiles) {
  Foc<float> foc(FocParams<float>{});
  const FocDecision<float> d = foc.step({{1.0f, 0.0f}, 0.5f, 1.0f});
  EXPECT_FALSE(d.fault);
  EXPECT_NEAR(d.pattern.period(), 2e-4f, 1e-8f);
}

}  // namespace
}  // namespace enmpc
