// The drive-quality figures (src/sim/drive_quality.*) on synthetic trajectories whose spectrum
// is known: a fundamental with 5th and 7th harmonics fed point by point as the closed loop
// would, the analytic phase rms values as reference; trimming to whole periods; null with the
// reason for an empty, short or unsteady window; reverse travel of a known speed trace.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <numbers>
#include <string>

#include "sim/drive_quality.hpp"
#include "sim/scenario.hpp"

namespace enmpc::sim {
namespace {

using C = std::complex<double>;
constexpr double kPi = std::numbers::pi;

AlphaBeta<double> ab(C z) {
  return {z.real(), z.imag()};
}

// A trajectory at f1: flux along angle theta = 2 pi f1 t, current, secondary current and
// voltage given as functions of theta.
struct Synthetic {
  double f1 = 20;                          // [Hz]
  double duration = 1.0, segment = 50e-6;  // [s]
  int substeps = 10;
  std::function<C(double)> current = [](double) { return C{}; };
  std::function<C(double)> secondary = [](double) { return C{}; };
  std::function<C(double)> voltage = [](double) { return C{}; };
  std::function<double(double)> speed = [](double) { return 2.0; };  // of t [m/s]
  double reference = 2.0;
  EnergyLedger power{};  // per second of every control period: the ledger of 1 s [J]

  void feed(DriveQualityAccumulator& q) const {
    const long segments = std::lround(duration / segment);
    const double dt = segment / substeps;
    for (long k = 0; k < segments; ++k) {
      const double start = static_cast<double>(k) * segment;
      for (int j = 0; j <= substeps; ++j) {
        PlantPoint p;
        p.t = start + j * dt;
        p.j = j;
        p.n = substeps;
        p.dt = dt;
        const double theta = 2 * kPi * f1 * p.t;
        p.flux = ab(std::polar(0.2, theta));
        p.primary_current = ab(current(theta));
        p.secondary_current = ab(secondary(theta));
        p.voltage = ab(voltage(theta));
        p.speed = speed(p.t);
        p.reference = reference;
        q.point(p);
      }
      EnergyLedger e;
      e.dc_input = power.dc_input * segment;
      e.stator_copper = power.stator_copper * segment;
      e.secondary_copper = power.secondary_copper * segment;
      e.switching_loss = power.switching_loss * segment;
      e.conduction_loss = power.conduction_loss * segment;
      e.mechanical_output = power.mechanical_output * segment;
      e.friction = power.friction * segment;
      // One transition of one leg every other segment: 1/(2 segment) transitions/s.
      q.period(start, segment, static_cast<int>(k % 2), e);
    }
  }
};

DriveQualitySetup window(double from, double until) {
  DriveQualitySetup s;
  s.steady_from = from;
  s.steady_until = until;
  s.rated_current = 14.2;
  s.harmonic_inductance = 7.9e-3;  // about sigma Ls of Table 2 [H]
  s.vdc = 400;
  s.settle_band = 0.003;
  return s;
}

std::string reason_of(const DriveQuality& q, const std::string& key) {
  for (const NullReason& r : q.null_reasons)
    if (r.key == key) return *r.why;
  return {};
}

// Amplitudes (amplitude-invariant, so phase amplitude) of the synthetic current.
constexpr double kI1 = 20, kI5 = 3, kI7 = 2, kI2_1 = 15, kI2_5 = 1.5, kV1 = 200, kV11 = 30;

Synthetic harmonic_drive() {
  Synthetic s;
  s.current = [](double th) {
    return std::polar(kI1, th - 0.7) + std::polar(kI5, -5 * th + 0.3) + std::polar(kI7, 7 * th);
  };
  s.secondary = [](double th) {
    return std::polar(kI2_1, th + 2.0) + std::polar(kI2_5, -5 * th - 1.0);
  };
  s.voltage = [](double th) { return std::polar(kV1, th + 0.4) + std::polar(kV11, -11 * th); };
  s.power.dc_input = 2000;
  s.power.stator_copper = 300;
  s.power.secondary_copper = 150;
  s.power.switching_loss = 40;
  s.power.conduction_loss = 25;
  s.power.mechanical_output = 1000;
  s.power.friction = 150;
  return s;
}

TEST(DriveQuality, KnownHarmonicsGiveTheirPhaseRmsAndCopperSplit) {
  DriveQualityAccumulator q(window(0.5, 1.0));
  harmonic_drive().feed(q);
  const DriveQuality r = q.finish();
  EXPECT_TRUE(r.null_reasons.empty())
      << r.null_reasons.front().key << ": " << *r.null_reasons.front().why;
  const double tol = 1e-5;  // relative
  EXPECT_EQ(r.electrical_periods, 10);
  EXPECT_NEAR(r.fundamental_frequency, 20, 20 * tol);
  const double i1 = kI1 / std::sqrt(2.0), ih = std::hypot(kI5, kI7) / std::sqrt(2.0);
  EXPECT_NEAR(r.fundamental_current, i1, i1 * tol);
  EXPECT_NEAR(r.harmonic_current, ih, ih * tol);
  EXPECT_NEAR(r.phase_current_rms, std::hypot(i1, ih), i1 * tol);
  EXPECT_NEAR(r.current_thd, 100 * ih / i1, 100 * ih / i1 * tol);
  EXPECT_NEAR(r.current_tdd, 100 * ih / 14.2, 100 * ih / 14.2 * tol);
  // m = v1 / (V_link / 2), V_link = 1.5 x 400 V.
  EXPECT_NEAR(r.modulation_index, kV1 / 300, kV1 / 300 * tol);
  // Harmonic share of the mean square current: (I5^2 + I7^2) / (I1^2 + I5^2 + I7^2).
  const double share = (kI5 * kI5 + kI7 * kI7) / (kI1 * kI1 + kI5 * kI5 + kI7 * kI7);
  EXPECT_NEAR(r.stator_copper_loss, 300, 300 * 1e-9);
  EXPECT_NEAR(r.stator_copper_harmonic, 300 * share, 300 * share * tol);
  EXPECT_NEAR(r.stator_copper_fundamental, 300 * (1 - share), 300 * tol);
  const double share2 = kI2_5 * kI2_5 / (kI2_1 * kI2_1 + kI2_5 * kI2_5);
  EXPECT_NEAR(r.secondary_copper_harmonic, 150 * share2, 150 * share2 * tol);
  EXPECT_NEAR(r.harmonic_copper_loss, 300 * share + 150 * share2, 1e-3);
  EXPECT_NEAR(r.inverter_loss, 65, 1e-9);
  EXPECT_NEAR(r.total_loss, 300 + 150 + 150 + 65, 1e-9);  // friction is a loss
  EXPECT_NEAR(r.mechanical_output_power, 850, 1e-9);
  EXPECT_NEAR(r.efficiency, 100 * 850 / (850 + 665.0), 1e-9);
  // One leg transition per two 50 us periods: 10^4 / 3 / 2 Hz per device.
  EXPECT_NEAR(r.steady_switching_hz, 1e4 / 6, 1e-6);
  EXPECT_NEAR(r.pulse_number, 1e4 / 6 / 20, 1e-3);
}

TEST(DriveQuality, AWindowOfNoWholeNumberOfPeriodsIsTrimmed) {
  // 0.5 .. 0.93 s is 8.6 periods at 20 Hz; untrimmed, the 5th and 7th harmonics' leakage
  // would move I_1 by about I5 / (6 * 2 pi * 8.6) = 0.01 A.
  DriveQualityAccumulator q(window(0.5, 0.93));
  Synthetic s = harmonic_drive();
  s.f1 = 20;
  s.feed(q);
  const DriveQuality r = q.finish();
  EXPECT_EQ(r.electrical_periods, 8);
  EXPECT_NEAR(r.fundamental_frequency, 20, 20 * 1e-5);
  const double i1 = kI1 / std::sqrt(2.0), ih = std::hypot(kI5, kI7) / std::sqrt(2.0);
  EXPECT_NEAR(r.fundamental_current, i1, 1e-4);
  EXPECT_NEAR(r.harmonic_current, ih, 1e-4);
}

TEST(DriveQuality, AnIrrationalFrequencyIsTrimmedAtInterpolatedCrossings) {
  // f1 = 17.3 Hz: no revolution falls on a segment end.
  DriveQualityAccumulator q(window(0.5, 1.0));
  Synthetic s = harmonic_drive();
  s.f1 = 17.3;
  s.feed(q);
  const DriveQuality r = q.finish();
  EXPECT_EQ(r.electrical_periods, 8);  // 8.65 periods in the window
  EXPECT_NEAR(r.fundamental_frequency, 17.3, 17.3 * 1e-6);
  const double i1 = kI1 / std::sqrt(2.0), ih = std::hypot(kI5, kI7) / std::sqrt(2.0);
  EXPECT_NEAR(r.fundamental_current, i1, 1e-4);
  EXPECT_NEAR(r.harmonic_current, ih, 1e-4);
}

TEST(DriveQuality, AWindowShorterThanOnePeriodIsNullWithTheReason) {
  DriveQualityAccumulator q(window(0.97, 1.0));  // 0.6 periods at 20 Hz
  harmonic_drive().feed(q);
  const DriveQuality r = q.finish();
  EXPECT_TRUE(std::isnan(r.harmonic_current));
  EXPECT_TRUE(std::isnan(r.fundamental_frequency));
  EXPECT_TRUE(std::isnan(r.total_loss));
  EXPECT_NE(reason_of(r, "harmonic_current").find("less than one electrical period"),
            std::string::npos)
      << reason_of(r, "harmonic_current");
  EXPECT_FALSE(reason_of(r, "current_tdd").empty());
  EXPECT_TRUE(reason_of(r, "min_speed").empty());  // the run's figures stay
  EXPECT_EQ(r.min_speed, 2.0);
}

TEST(DriveQuality, AnEmptyWindowIsNullWithTheReason) {
  Scenario s;  // load step at 0.5 s: the default window starts at 0.6 s
  s.duration = 0.55;
  const DriveQualitySetup setup = drive_quality_setup(s);
  EXPECT_NE(setup.window_reason.find("no steady window"), std::string::npos) << setup.window_reason;
  DriveQualityAccumulator q(setup);
  Synthetic syn = harmonic_drive();
  syn.duration = 0.55;
  syn.feed(q);
  const DriveQuality r = q.finish();
  EXPECT_TRUE(std::isnan(r.harmonic_current));
  EXPECT_EQ(reason_of(r, "harmonic_current"), setup.window_reason);
  EXPECT_EQ(reason_of(r, "efficiency"), setup.window_reason);

  s.analysis.steady_from = 0.3;
  s.analysis.steady_until = 0.45;
  EXPECT_TRUE(drive_quality_setup(s).window_reason.empty());
  s.analysis.steady_until = 0.52;  // the load step at 0.5 s is inside
  EXPECT_NE(drive_quality_setup(s).window_reason.find("the load changes"), std::string::npos)
      << drive_quality_setup(s).window_reason;
  s.analysis.steady_from = 0.1;  // the ramp to 0.2 s is inside
  s.analysis.steady_until = 0.45;
  EXPECT_NE(drive_quality_setup(s).window_reason.find("the reference changes"), std::string::npos)
      << drive_quality_setup(s).window_reason;
}

TEST(DriveQuality, TheDefaultWindowFollowsTheLastChange) {
  Scenario s;  // ramp to 0.2 s, load step at 0.5 s, 1 s
  SteadyWindow w = steady_window(s);
  EXPECT_FALSE(w.from_given);
  EXPECT_DOUBLE_EQ(w.from, 0.5 + kSteadyMargin);
  EXPECT_NEAR(w.until, 1.0, 1e-12);
  s.load = StepProfile(350, {});
  EXPECT_DOUBLE_EQ(steady_window(s).from, 0.2 + kSteadyMargin);
  s.analysis.steady_from = 0.5;
  EXPECT_DOUBLE_EQ(steady_window(s).from, 0.5);
  EXPECT_TRUE(steady_window(s).from_given);
}

TEST(DriveQuality, ASpeedErrorOutsideTheBandIsNotSteady) {
  DriveQualityAccumulator q(window(0.5, 1.0));
  Synthetic s = harmonic_drive();
  s.speed = [](double) { return 2.01; };  // 10 mm/s off, band 3 mm/s
  s.feed(q);
  const DriveQuality r = q.finish();
  EXPECT_TRUE(std::isnan(r.harmonic_current));
  EXPECT_NE(reason_of(r, "harmonic_current").find("not steady"), std::string::npos)
      << reason_of(r, "harmonic_current");
}

TEST(DriveQuality, ReverseTravelAndPositionExcursionOfAKnownSpeedTrace) {
  // v = t - 1 m/s over 3 s: lowest speed -1 m/s at 0, position t^2/2 - t, lowest -0.5 m at 1 s.
  DriveQualityAccumulator q(window(2.0, 3.0));
  Synthetic s;
  s.duration = 3.0;
  s.segment = 1e-3;
  s.speed = [](double t) { return t - 1; };
  s.feed(q);
  const DriveQuality r = q.finish();
  EXPECT_NEAR(r.min_speed, -1.0, 1e-12);
  EXPECT_NEAR(r.max_reverse_excursion, 0.5, 1e-9);
}

TEST(DriveQuality, AnEmptyLedgerLeavesTheLossesNullWithTheReason) {
  DriveQualityAccumulator q(window(0.5, 1.0));
  Synthetic s = harmonic_drive();
  s.power = {};
  s.feed(q);
  const DriveQuality r = q.finish();
  EXPECT_FALSE(std::isnan(r.harmonic_current));
  EXPECT_TRUE(std::isnan(r.total_loss));
  EXPECT_NE(reason_of(r, "total_loss").find("energy ledger is empty"), std::string::npos);
}

}  // namespace
}  // namespace enmpc::sim
