// PI controller (anti-windup), and indirect rotor-flux-oriented control with SVPWM in the
// product's closed loop: tracking, field orientation against the plant's true secondary flux,
// transitions.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "enmpc/control/foc.hpp"
#include "enmpc/control/pi_controller.hpp"
#include "sim/closed_loop.hpp"
#include "sim/metrics.hpp"
#include "sim/simulate_loop.hpp"
#include "sim/simulation.hpp"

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

// The product's FOC adapter (sim/baseline_loops.hpp) with what the test needs of the core
// controller recorded: its angle against the plant's true secondary flux and the true flux
// magnitude after 0.3 s, and the overmodulated periods.
class RecordingFoc final
    : public sim::BasicLoopController<LimMachine<double>, TwoLevelConverter<double>> {
 public:
  RecordingFoc(const FocParams<double>& p, const sim::PiecewiseLinearProfile& reference)
      : foc_(p), reference_(&reference) {}
  double period() const override { return foc_.carrier_period(); }
  SwitchingPattern<double> step(double t, const LimState<double>& x, double) override {
    const FocDecision<double> d = foc_.step(measured_current_and_speed<double>({x.i_alpha, x.i_beta}, x.v, (*reference_)(t)));
    overmodulated += d.overmodulated;
    if (t > 0.3) {
      const double true_angle = std::atan2(x.lambda_beta, x.lambda_alpha);
      worst_angle_error = std::max(
          worst_angle_error, std::abs(std::remainder(d.angle - true_angle, 2 * std::numbers::pi)));
      flux_min = std::min(flux_min, x.flux_magnitude());
      flux_max = std::max(flux_max, x.flux_magnitude());
    }
    return d.pattern;
  }
  void observe(const SwitchingPattern<double>&, const LimState<double>&) override {}
  AlphaBeta<double> secondary_flux_estimate() const override { return {}; }
  sim::LoopCounters counters() const override { return {0, foc_.fault_steps(), 0, 0}; }

  double worst_angle_error = 0;  // |controller angle - true lambda_r angle| after 0.3 s [rad]
  double flux_min = 1e9, flux_max = 0;  // true |lambda_r| after 0.3 s [Wb]
  int overmodulated = 0;

 private:
  Foc<double> foc_;
  const sim::PiecewiseLinearProfile* reference_;
};

struct FocRun {
  sim::Metrics metrics;
  double final_speed = 0;  // at the last control instant [m/s]
  double worst_angle_error = 0, flux_min = 0, flux_max = 0;
  int overmodulated = 0;
};

// The paper's experiment (Section V) at `speed` with the run's FOC (carrier of `p`) on the
// plant of Table 2, in the product's closed loop (sim::ClosedLoop, sim::simulate_loop) and
// judged by its metrics; the controller's model is p.model.
FocRun run_foc(double speed, FocParams<double> p = {}) {
  sim::Scenario s;
  s.label = "FOC";
  s.controller = {"foc", {}};
  s.controller.set("carrier_frequency", p.carrier_frequency);
  s.reference = sim::ramp_then_hold(speed, 0.2);
  EXPECT_EQ(sim::validate(s), "");
  p.vdc = s.vdc;
  auto adapter = std::make_unique<RecordingFoc>(p, s.reference);
  RecordingFoc& foc = *adapter;
  sim::LimClosedLoop loop(LimMachine<double>(LimParameters<double>{}),
                          TwoLevelConverter<double>({s.vdc}), std::move(adapter), s);
  sim::TraceRecorder rows;
  const sim::SimulationResult r = sim::simulate_loop(loop, s, &rows);
  EXPECT_FALSE(r.failed) << r.failure;
  FocRun run;
  run.metrics = sim::compute_metrics(s, r);
  run.final_speed = rows.rows.empty() ? NAN : rows.rows.back().x.v;
  run.worst_angle_error = foc.worst_angle_error;
  run.flux_min = foc.flux_min;
  run.flux_max = foc.flux_max;
  run.overmodulated = foc.overmodulated;
  const sim::Metrics& f = run.metrics;
  std::printf(
      "FOC fc=%g Hz v*=%g: rms %.5f max %.4f settle(+-%.3f) start %.4f load %.4f "
      "transitions/s %.0f |i|max %.1f |lambda_r| %.4f..%.4f angle err %.4f rad\n",
      p.carrier_frequency, speed, f.rms_speed_error, f.max_speed_error, s.settle_band,
      f.settling_time_start, f.settling_time_load, f.transitions_per_s, f.max_current, run.flux_min,
      run.flux_max, run.worst_angle_error);
  return run;
}

// Bounds: measured with the defaults in the product's loop (10 RK4 sub-steps a period), 2 and
// 0.1 m/s: rms 0.00123 / 0.00118 m/s, mostly the load-step dip of 0.032 m/s (max error); load
// settling within +-0.003 m/s after 0.0066 s; true |lambda_r| 0.1975..0.2000 Wb, angle error
// 0.006 / 0.009 rad. The rms bound is 1.5 x, the max-error bound 1.25 x the measured.
void expect_foc_tracks(const FocRun& run, double speed) {
  const sim::Metrics& f = run.metrics;
  EXPECT_NEAR(run.final_speed, speed, 0.005);
  EXPECT_LT(f.rms_speed_error, 0.0018);
  EXPECT_LT(f.max_speed_error, 0.04);
  EXPECT_GE(f.settling_time_load, 0);
  EXPECT_LT(f.settling_time_load, 0.05);
  EXPECT_GE(f.settling_time_start, 0);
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

// The adapter is the product's FOC loop with a recorder: the same run by sim::simulate (its
// FOC plug-in) gives the same figures to the bit.
TEST(FocClosedLoop, TheRecordingAdapterIsTheProductsLoop) {
  const FocRun adapter = run_foc(2.0);
  sim::Scenario s;
  s.controller = {"foc", {}};
  ASSERT_EQ(sim::validate(s), "");
  const sim::Metrics product = sim::compute_metrics(s, sim::simulate(s));
  EXPECT_EQ(adapter.metrics.rms_speed_error, product.rms_speed_error);
  EXPECT_EQ(adapter.metrics.max_current, product.max_current);
  EXPECT_EQ(adapter.metrics.transitions_per_s, product.transitions_per_s);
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
  EXPECT_NEAR(run.metrics.transitions_per_s, 12000, 100);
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
  const FocDecision<double> d = foc.step(measured_current_and_speed<double>({NAN, 0}, 0, 1));
  EXPECT_TRUE(d.fault);
  ASSERT_EQ(d.pattern.count, 1);
  EXPECT_EQ(d.pattern.segments[0].state, kZeroLow);
  EXPECT_DOUBLE_EQ(d.pattern.period(), 200e-6);
  FocParams<double> bad;
  bad.rotor_flux_reference = 2.0;  // id* = 83 A > 50 A
  EXPECT_EQ(bad.validate(), Error::kFocFluxNeedsTooMuchCurrent);
  EXPECT_TRUE(Foc<double>(bad).step(measured_current_and_speed<double>({0, 0}, 0, 1)).fault);
}

TEST(Foc, FloatCompiles) {
  Foc<float> foc(FocParams<float>{});
  const FocDecision<float> d = foc.step(measured_current_and_speed<float>({1.0f, 0.0f}, 0.5f, 1.0f));
  EXPECT_FALSE(d.fault);
  EXPECT_NEAR(d.pattern.period(), 2e-4f, 1e-8f);
}

}  // namespace
}  // namespace enmpc
