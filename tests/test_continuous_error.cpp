// The speed error between the control instants (docs/metrics.md, "Continuous-time
// error"). The quadrature and the accumulators against signals of known integral; the closed
// loop's per-period integral against the analytic one of a motor held at rest under a ramp
// reference; and closed-loop figures of FOC and ENMPC against their sampled ones.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <string>

#include "sim/closed_loop.hpp"
#include "sim/error_quadrature.hpp"
#include "sim/metrics.hpp"
#include "sim/simulation.hpp"

namespace enmpc::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// The rule over n intervals of [0, 1] applied to f, by its weights.
double integrate(const std::function<double(double)>& f, int n) {
  double sum = 0;
  for (int j = 0; j <= n; ++j) sum += quadrature_weight(j, n) * f(double(j) / n) / n;
  return sum;
}

TEST(ErrorQuadrature, WeightsSumToTheIntervalCountAndArePositive) {
  for (int n = 1; n <= 40; ++n) {
    double sum = 0;
    for (int j = 0; j <= n; ++j) {
      EXPECT_GT(quadrature_weight(j, n), 0) << j << " of " << n;
      sum += quadrature_weight(j, n);
    }
    EXPECT_NEAR(sum, n, 1e-12) << n;
  }
}

TEST(ErrorQuadrature, ExactForCubicsFromTwoIntervalsOnAndTrapezoidForOne) {
  // integral over [0, 1] of 1 + 2x - 3x^2 + 5x^3 = 1 + 1 - 1 + 5/4.
  const auto cubic = [](double x) { return 1 + 2 * x - 3 * x * x + 5 * x * x * x; };
  for (int n = 2; n <= 21; ++n) EXPECT_NEAR(integrate(cubic, n), 2.25, 1e-13) << n;
  EXPECT_NEAR(integrate(cubic, 1), (cubic(0) + cubic(1)) / 2, 1e-15);
  // Not exact for a quartic: the rules are the ones claimed, not a finer one.
  const auto quartic = [](double x) { return x * x * x * x; };
  EXPECT_GT(std::abs(integrate(quartic, 2) - 0.2), 1e-3);
  EXPECT_GT(std::abs(integrate(quartic, 3) - 0.2), 1e-3);
}

// The speed error [m/s] and primary-current magnitude [A] at one sub-point of a period.
struct SubPoint {
  double error;
  double current;
};

// A scenario's statistics from synthetic periods: the rows' v - w = row_error(t) at the control
// instants, and the continuous figures from sub_point(t, j) at the n + 1 points of n equal
// sub-steps of the period that starts at t.
Metrics synthetic_periods(const Scenario& s, int n, const std::function<double(double)>& row_error,
                          const std::function<SubPoint(double, int)>& sub_point) {
  SimulationResult r;
  StatisticsAccumulator statistics(s);
  const double Ts = control_period(s);
  const long steps = step_count(s);
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * Ts;
    TraceRow row{};
    row.t = t;
    row.w = s.reference(t);
    row.x.v = row.w + row_error(t);
    PeriodIntegrals period;
    for (int j = 0; j <= n; ++j) {
      const SubPoint p = sub_point(t, j);
      period.add(p.error, p.current, j, n, Ts / n);
    }
    statistics.add(row, 100, period);
  }
  r.statistics = statistics.finish();
  return compute_metrics(s, r);
}

// The same for a synthetic speed error v - w = error(t), at the instants and the sub-points.
Metrics synthetic(const Scenario& s, const std::function<double(double)>& error, int n = 10) {
  const double dt = control_period(s) / n;
  return synthetic_periods(s, n, error, [&](double t, int j) {
    return SubPoint{error(t + j * dt), 0.0};
  });
}

TEST(ContinuousError, SineSynchronousToThePeriodIsInvisibleSampledButNotContinuous) {
  Scenario s;  // Ts = 100 us, ramp to 0.2 s, load step at 0.5 s, 1 s
  const double A = 0.01, f = 1 / control_period(s);  // [m/s], [Hz]: one cycle per period
  const Metrics m = synthetic(s, [&](double t) { return A * std::sin(2 * kPi * f * t); });
  // Sampled at t = k Ts the sine is 0 (to the rounding of sin(2 pi k)).
  EXPECT_LT(m.rms_speed_error, 1e-9);
  EXPECT_LT(m.ripple_rms, 1e-9);
  EXPECT_LT(m.load_dip, 1e-9);
  // Composite Simpson on 10 points of one cycle integrates sin^2 exactly: rms A / sqrt 2.
  EXPECT_NEAR(m.rms_speed_error_continuous, A / std::sqrt(2.0), 1e-9 * A);
  EXPECT_NEAR(m.ripple_rms_continuous, A / std::sqrt(2.0), 1e-9 * A);
  // The largest |e| at the points t = k Ts + j Ts/10: A sin(0.4 pi) (j = 2, 3).
  EXPECT_NEAR(m.load_dip_continuous, A * std::sin(0.4 * kPi), 1e-9 * A);
}

TEST(ContinuousError, SineOfAnotherFrequencyIsWithinTheQuadratureError) {
  Scenario s;
  const double A = 0.01, f = 1 / (7.3 * control_period(s));
  // 7 odd sub-steps: Simpson and the 3/8 rule mixed.
  const Metrics m = synthetic(
      s, [&](double t) { return A * std::sin(2 * kPi * f * t); }, 7);
  // Over 0.8 s (5479.5 cycles) the rms of a sine is A / sqrt 2 within 1e-4 relative.
  EXPECT_NEAR(m.rms_speed_error_continuous, A / std::sqrt(2.0), 1e-4 * A);
  EXPECT_NEAR(m.rms_speed_error, A / std::sqrt(2.0), 2e-3 * A);
}

TEST(ContinuousError, LinearDriftBetweenInstantsIsIntegratedExactly) {
  // The error grows by c Ts within each period and is 0 at each instant (a sawtooth): sampled
  // 0, continuous sqrt(c^2 Ts^2 / 3), exact for Simpson and 3/8 (a quadratic integrand).
  Scenario s;
  const double Ts = control_period(s), c = 50;  // [m/s^2]
  const auto saw = [&](double t) {
    const double k = std::floor(t / Ts + 1e-9);
    return c * (t - k * Ts);
  };
  for (int n : {2, 3, 5, 10}) {
    // The period's own sub-points: drift from the period's start, whatever floor() says at
    // its end point.
    const Metrics m = synthetic_periods(s, n, saw, [&](double, int j) {
      return SubPoint{c * j * Ts / n, 0.0};
    });
    EXPECT_LT(m.rms_speed_error, 1e-9) << n;
    EXPECT_NEAR(m.rms_speed_error_continuous, c * Ts / std::sqrt(3.0), 1e-12) << n;
    EXPECT_NEAR(m.ripple_rms_continuous, c * Ts / std::sqrt(3.0), 1e-12) << n;
    EXPECT_NEAR(m.load_dip_continuous, c * Ts, 1e-12) << n;
  }
}

TEST(ContinuousError, RmsCurrentIsTheCurrentsContinuousRmsOverTheEvaluationWindow) {
  // |i_s| = 10 A before 0.2 s (outside the window) and 5 + 4 (t - t_k) / Ts A within each
  // period after: the mean of (5 + 4 x)^2 over x in [0, 1] is 25 + 20 + 16/3, exact for
  // Simpson and 3/8.
  Scenario s;
  const double Ts = control_period(s);
  for (int n : {3, 10}) {
    const Metrics m = synthetic_periods(
        s, n, [](double) { return 0.0; },
        [&](double t, int j) {
          return SubPoint{0.0, t < 0.2 - Ts / 2 ? 10.0 : 5.0 + 4.0 * j / n};
        });
    EXPECT_NEAR(m.rms_current, std::sqrt(25 + 20 + 16.0 / 3), 1e-9) << n;
    EXPECT_NEAR(m.rms_speed_error_continuous, 0, 1e-15);
  }
}

TEST(ContinuousError, RippleWindowLeavesOutTheTransientsLikeTheSampledOne) {
  // 0.5 m/s within the excluded 50 ms after the load step (0.5 s; the burst starts and ends
  // half a period inside, so no included period touches it), 0.01 m/s elsewhere: both
  // ripples see 0.01, both rms see the burst.
  Scenario s;
  const double Ts = control_period(s);
  const Metrics m =
      synthetic(s, [&](double t) { return t >= 0.5 + Ts / 2 && t < 0.55 - Ts / 2 ? 0.5 : 0.01; });
  EXPECT_NEAR(m.ripple_rms, 0.01, 1e-12);
  EXPECT_NEAR(m.ripple_rms_continuous, 0.01, 1e-12);
  EXPECT_NEAR(m.rms_speed_error_continuous, m.rms_speed_error, 1e-3 * m.rms_speed_error);
  EXPECT_NEAR(m.load_dip_continuous, 0.5, 1e-12);
}

TEST(ContinuousError, EmptyWindowsAreNaNWrittenAsNull) {
  Scenario s;
  s.duration = 0.1;  // ends before the ramp (0.2 s) and the load step (0.5 s)
  const Metrics m = synthetic(s, [](double) { return 0.01; });
  EXPECT_TRUE(std::isnan(m.rms_speed_error_continuous));
  EXPECT_TRUE(std::isnan(m.ripple_rms_continuous));
  EXPECT_TRUE(std::isnan(m.load_dip_continuous));
  EXPECT_TRUE(std::isnan(m.rms_current));
  EXPECT_TRUE(std::isnan(m.rms_speed_error));  // the sampled keys too (docs/metrics.md)
  EXPECT_TRUE(std::isnan(m.ripple_rms));
  EXPECT_TRUE(std::isnan(m.load_dip));
  Scenario no_step;
  no_step.load = StepProfile(350, {});
  EXPECT_TRUE(std::isnan(synthetic(no_step, [](double) { return 0.01; }).load_dip_continuous));
}

// Holds the inverter at a zero-voltage state (000, or alternately 111 in `segments` parts of
// the period): from rest with no load the motor does not move, so v - w = -w exactly.
class ZeroVoltage final : public LoopController {
 public:
  ZeroVoltage(double period, int segments) : period_(period), segments_(segments) {}
  double period() const override { return period_; }
  SwitchingPattern<double> step(double, const LimState<double>&, double) override {
    // Unequal parts (0.3, 0.45, 0.25 of the period for three): odd and even sub-step counts.
    static constexpr double kShares[] = {0.3, 0.45, 0.25};
    if (segments_ == 1) return SwitchingPattern<double>::hold(0, period_);
    SwitchingPattern<double> p;
    for (int i = 0; i < segments_; ++i)
      p.segments[i] = {SwitchIndex(i % 2 == 0 ? 0 : 7), kShares[i] * period_};
    p.count = segments_;
    return p;
  }
  void observe(const SwitchingPattern<double>&, const LimState<double>&) override {}
  AlphaBeta<double> secondary_flux_estimate() const override { return {}; }
  LoopCounters counters() const override { return {}; }

 private:
  double period_;
  int segments_;
};

TEST(ContinuousError, ClosedLoopTakesTheReferenceAtEachSubStep) {
  // w = a t during the ramp: the integral of w^2 over [t, t + Tc] is a^2 ((t + Tc)^3 - t^3) / 3,
  // which the rules integrate exactly; the peak is a (t + Tc). Taking w at t for the whole
  // period instead gives a^2 t^2 Tc, far off.
  for (int segments : {1, 3}) {
    Scenario s;
    s.load = StepProfile(0, {});
    s.reference = ramp_then_hold(2.0, 0.2);
    const double a = 2.0 / 0.2, Tc = 100e-6;  // [m/s^2], [s]
    LimClosedLoop loop(LimMachine<double>(LimParameters<double>{}),
                       TwoLevelConverter<double>({s.vdc}),
                       std::make_unique<ZeroVoltage>(Tc, segments), s);
    for (long k = 0; k < 600; ++k) {
      const StepOutcome& o = loop.step();
      ASSERT_FALSE(o.failed);
      ASSERT_EQ(o.row.x.v, 0.0);
      const double t = static_cast<double>(k) * Tc;
      const double exact = a * a * (std::pow(t + Tc, 3) - std::pow(t, 3)) / 3;
      ASSERT_NEAR(o.error_sq_integral, exact, 1e-9 * exact + 1e-18) << k << ", " << segments;
      ASSERT_NEAR(o.peak_error, a * (t + Tc), 1e-12) << k;
    }
  }
}

// Closed loops: the paper's experiments with the tuned baselines and ENMPC.
Scenario experiment(double speed, const std::string& controller) {
  Scenario s;
  s.reference = ramp_then_hold(speed, 0.2);
  s.controller = {controller, {}};
  return s;
}

Metrics run(const Scenario& s, double* sampled_rms_current = nullptr) {
  EXPECT_EQ(validate(s), "");
  TraceRecorder rows;
  const SimulationResult r = simulate(s, &rows);
  EXPECT_FALSE(r.failed) << r.failure;
  if (sampled_rms_current) {
    // The rms of |i_s| at the instants from the evaluation start, as
    // studies/tradeoff/tradeoff_study.py reads it from trace.csv.
    double sum = 0;
    long count = 0;
    for (const TraceRow& row : rows.rows)
      if (row.t >= s.reference.settled_from()) {
        sum += row.x.i_alpha * row.x.i_alpha + row.x.i_beta * row.x.i_beta;
        ++count;
      }
    *sampled_rms_current = std::sqrt(sum / static_cast<double>(count));
  }
  return compute_metrics(s, r);
}

TEST(ContinuousError, FocRippleBetweenCarrierInstantsIsSeen) {
  // FOC at 2 kHz, 0.1 m/s: sampled at the carrier instants its ripple is aliased to ~0.
  // Measured: sampled 4.73e-5 m/s, continuous 8.08e-4 m/s (17 x; docs/metrics.md).
  Scenario s = experiment(0.1, "foc");
  s.controller.set("carrier_frequency", 2000.0);
  const Metrics m = run(s);
  EXPECT_GT(m.ripple_rms_continuous, 10 * m.ripple_rms);
  EXPECT_GT(m.ripple_rms_continuous, 5e-4);
  EXPECT_GE(m.load_dip_continuous, m.load_dip);  // the instants are among the points
  EXPECT_GE(m.rms_speed_error_continuous, m.ripple_rms_continuous);
}

TEST(ContinuousError, ContinuousFocRippleConvergesWithTheSubSteps) {
  // Each doubling of the plant's sub-steps per carrier period (10, 20, 40) changes the
  // continuous ripple by less than the one before: measured at 2 kHz, 0.1 m/s, 8.083e-4,
  // 8.281e-4, 8.302e-4 m/s (160 sub-steps: 8.301e-4), so 10 sub-steps are 2.6 % low, 20 are
  // 0.25 % low. The sampled figures do not change (the RK4 plant has converged at 10): what
  // converges is the resolution of the ripple between the instants.
  Scenario s = experiment(0.1, "foc");
  s.controller.set("carrier_frequency", 2000.0);
  double ripple[3], rms[3];
  for (int i = 0; i < 3; ++i) {
    s.plant_substeps = 10 << i;
    const Metrics m = run(s);
    ripple[i] = m.ripple_rms_continuous;
    rms[i] = m.rms_speed_error_continuous;
  }
  EXPECT_LT(std::abs(ripple[2] - ripple[1]), 0.3 * std::abs(ripple[1] - ripple[0]));
  EXPECT_NEAR(ripple[1], ripple[2], 0.005 * ripple[2]);
  EXPECT_NEAR(ripple[0], ripple[2], 0.04 * ripple[2]);
  EXPECT_NEAR(rms[0], rms[2], 0.04 * rms[2]);
}

TEST(ContinuousError, EnmpcSwitchingOnlyAtItsInstantsLosesLittleToSampling) {
  // ENMPC (paper objective, Ts = 100 us) switches at its instants only, so the error between
  // them adds little. Measured (studies/continuous_error/README.md): ripple 0.004619 sampled,
  // 0.004642 continuous at 2 m/s (+0.5 %), 0.003932 / 0.003940 at 0.1 m/s (+0.2 %); every DTC and
  // ENMPC point of that table is within 0.5 %, FOC's ripple 35 % to 17 x off. The bound, 3 %, is
  // six times the largest measured difference and a tenth of FOC's smallest. (The bound that always
  // holds, |rms_c - rms_s| <= rms of v(t) - v(t_k) over the periods (Minkowski), is ~0.0015 m/s
  // here if v drifts linearly between instants (rms of the per-period change of v - w, 0.0026 m/s
  // at 2 m/s, over sqrt 3): a third of the rms, too loose to test anything.)
  for (double speed : {2.0, 0.1}) {
    double sampled_current = 0;
    const Metrics m = run(experiment(speed, "enmpc"), &sampled_current);
    EXPECT_NEAR(m.ripple_rms_continuous, m.ripple_rms, 0.03 * m.ripple_rms) << speed;
    EXPECT_NEAR(m.rms_speed_error_continuous, m.rms_speed_error, 0.03 * m.rms_speed_error);
    EXPECT_GE(m.load_dip_continuous, m.load_dip);
    // The current too: measured 10.66 A continuous against 10.80 A at the instants at 2 m/s
    // (-1.3 %), 18.40 / 18.48 A at 0.1 m/s (-0.4 %).
    EXPECT_NEAR(m.rms_current, sampled_current, 0.03 * sampled_current) << speed;
  }
}

}  // namespace
}  // namespace enmpc::sim
