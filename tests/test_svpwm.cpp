// Carrier-based SVPWM: the average voltage of the pattern through eq (9), written out here,
// equals the command; 2 transitions per leg per carrier period; durations sum to the period;
// eq (9)'s orientation; over-modulation onto the hexagon.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "enmpc/inverter/space_vector_pwm.hpp"

namespace enmpc {
namespace {

constexpr double kVdc = 400, kPeriod = 200e-6;

// Eq (9) by hand: [Va; Vb] = Vdc 3/2 [2/3 -1/3 -1/3; 0 -1/sqrt3 1/sqrt3] u, averaged.
AlphaBeta<double> eq9_average(const SwitchingPattern<double>& p, double vdc) {
  double a = 0, b = 0, total = 0;
  for (int i = 0; i < p.count; ++i) {
    const SwitchVector s = kSwitchStates[p.segments[i].state];
    const double dt = p.segments[i].duration;
    a += dt * vdc * 1.5 * (2.0 / 3 * s.u1 - 1.0 / 3 * s.u2 - 1.0 / 3 * s.u3);
    b += dt * vdc * 1.5 * (-s.u2 + s.u3) / std::sqrt(3.0);
    total += dt;
  }
  return {a / total, b / total};
}

// Transitions of one leg over a period, including the step into the next period's start.
int leg_transitions(const SwitchingPattern<double>& p, int leg) {
  const auto u = [&](int i) {
    const SwitchVector s = kSwitchStates[p.segments[i % p.count].state];
    return leg == 0 ? s.u1 : (leg == 1 ? s.u2 : s.u3);
  };
  int n = 0;
  for (int i = 0; i < p.count; ++i) n += u(i) != u(i + 1);
  return n;
}

TEST(SpaceVectorPwm, AverageVoltageEqualsTheCommandInTheLinearRange) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> radius(0, 0.999 * std::sqrt(3.0) / 2 * kVdc);
  double worst = 0;
  for (int n = 0; n < 20000; ++n) {
    const double r = radius(rng), a = angle(rng);
    const AlphaBeta<double> cmd{r * std::cos(a), r * std::sin(a)};
    const auto result = space_vector_pwm(cmd, kVdc, kPeriod);
    ASSERT_FALSE(result.overmodulated);
    const AlphaBeta<double> avg = eq9_average(result.pattern, kVdc);
    worst = std::max({worst, std::abs(avg.alpha - cmd.alpha), std::abs(avg.beta - cmd.beta)});
    EXPECT_NEAR(result.pattern.period(), kPeriod, 1e-15);
    ASSERT_LE(result.pattern.count, 7);
    for (int leg = 0; leg < 3; ++leg) {
      // Duties strictly inside (0,1) in the linear range: exactly one on and one off edge.
      ASSERT_GT(result.duty[leg], 0);
      ASSERT_LT(result.duty[leg], 1);
      ASSERT_EQ(leg_transitions(result.pattern, leg), 2) << n << " leg " << leg;
    }
    // Every step inside the pattern changes exactly one leg (0 transitions at the wrap: it
    // starts and ends with (0,0,0)).
    for (int i = 0; i + 1 < result.pattern.count; ++i)
      ASSERT_EQ(transitions(result.pattern.segments[i].state, result.pattern.segments[i + 1].state),
                1);
    ASSERT_EQ(result.pattern.segments[0].state, kZeroLow);
    ASSERT_EQ(result.pattern.segments[result.pattern.count - 1].state, kZeroLow);
  }
  // Tolerance: rounding only, 1e-9 of Vdc.
  EXPECT_LT(worst, 1e-9 * kVdc);
}

TEST(SpaceVectorPwm, SequenceFollowsEq9Orientation) {
  // At -30 deg the command lies between (1,0,0) at 0 deg and (1,1,0) at -60 deg (eq 9 puts
  // phase b at -120 deg): 000, 100, 110, 111, 110, 100, 000.
  const double r = 200, a = -std::numbers::pi / 6 + 0.1;
  const auto result =
      space_vector_pwm(AlphaBeta<double>{r * std::cos(a), r * std::sin(a)}, kVdc, kPeriod);
  const SwitchIndex expected[7] = {6, 0, 3, 7, 3, 0, 6};
  ASSERT_EQ(result.pattern.count, 7);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(result.pattern.segments[i].state, expected[i]) << i;
  // Anti-test: at +30 deg it is (1,0,1) instead of (1,1,0).
  const double b = std::numbers::pi / 6 + 0.1;
  const auto other =
      space_vector_pwm(AlphaBeta<double>{r * std::cos(b), r * std::sin(b)}, kVdc, kPeriod);
  EXPECT_EQ(other.pattern.segments[2].state, 5);
}

TEST(SpaceVectorPwm, ZeroCommandSplitsTheZeroVectors) {
  const auto result = space_vector_pwm(AlphaBeta<double>{0, 0}, kVdc, kPeriod);
  ASSERT_EQ(result.pattern.count, 3);
  EXPECT_EQ(result.pattern.segments[1].state, kZeroHigh);
  EXPECT_NEAR(result.pattern.segments[1].duration, kPeriod / 2, 1e-18);
}

TEST(SpaceVectorPwm, OvermodulationProjectsRadiallyOntoTheHexagon) {
  // Beyond a vertex: (1,0,0) for the whole period.
  const auto vertex = space_vector_pwm(AlphaBeta<double>{2 * kVdc, 0}, kVdc, kPeriod);
  EXPECT_TRUE(vertex.overmodulated);
  ASSERT_EQ(vertex.pattern.count, 1);
  EXPECT_EQ(vertex.pattern.segments[0].state, 0);
  // Beyond an edge midpoint at 30 deg: the inscribed radius sqrt(3)/2 Vdc, same angle.
  const double a = std::numbers::pi / 6;
  const auto edge =
      space_vector_pwm(AlphaBeta<double>{kVdc * std::cos(a), kVdc * std::sin(a)}, kVdc, kPeriod);
  EXPECT_TRUE(edge.overmodulated);
  const AlphaBeta<double> avg = eq9_average(edge.pattern, kVdc);
  EXPECT_NEAR(std::hypot(avg.alpha, avg.beta), std::sqrt(3.0) / 2 * kVdc, 1e-9);
  EXPECT_NEAR(std::atan2(avg.beta, avg.alpha), a, 1e-12);
  // Just inside the hexagon near a vertex is not over-modulated.
  EXPECT_FALSE(space_vector_pwm(AlphaBeta<double>{0.99 * kVdc, 0}, kVdc, kPeriod).overmodulated);
}

TEST(SpaceVectorPwm, NonFiniteCommandHoldsZero) {
  const auto result = space_vector_pwm(AlphaBeta<double>{NAN, 0}, kVdc, kPeriod);
  EXPECT_TRUE(result.fault);
  ASSERT_EQ(result.pattern.count, 1);
  EXPECT_EQ(result.pattern.segments[0].state, kZeroLow);
  EXPECT_DOUBLE_EQ(result.pattern.period(), kPeriod);
}

TEST(SpaceVectorPwm, FloatCompiles) {
  const auto result = space_vector_pwm(AlphaBeta<float>{100.0f, 50.0f}, 400.0f, 2e-4f);
  const AlphaBeta<float> avg = result.pattern.average_voltage(400.0f);
  EXPECT_NEAR(avg.alpha, 100.0f, 1e-2f);
  EXPECT_NEAR(avg.beta, 50.0f, 1e-2f);
}

}  // namespace
}  // namespace enmpc
