// The three-level NPC inverter (npc3_converter.hpp) against references written here: the 27
// voltages against a hand-tabulated hexagon, the transitions and the forbidden ones against a
// brute-force level comparison, the neutral-point current against hand-computed cases, the
// neutral-point voltage against the analytic solution for a constant current.

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

#include "enmpc/inverter/npc3_converter.hpp"
#include "enmpc/inverter/two_level_converter.hpp"

namespace enmpc {
namespace {

constexpr double kS = 0.43301270189221932;  // sqrt(3)/4

// (V_alpha, V_beta) / Vdc of the 27 states with v_np = 0, index 9(a+1) + 3(b+1) + (c+1),
// worked out by hand from V_alpha = v_a - (v_b + v_c)/2, V_beta = (sqrt3/2)(v_c - v_b) with
// pole voltages level x Vdc/2.
constexpr double kHexagon[27][2] = {
    {0, 0},           // (-1,-1,-1) zero
    {-0.25, kS},      // (-1,-1, 0) small
    {-0.5, 2 * kS},   // (-1,-1, 1) large
    {-0.25, -kS},     // (-1, 0,-1) small
    {-0.5, 0},        // (-1, 0, 0) small
    {-0.75, kS},      // (-1, 0, 1) medium
    {-0.5, -2 * kS},  // (-1, 1,-1) large
    {-0.75, -kS},     // (-1, 1, 0) medium
    {-1, 0},          // (-1, 1, 1) large
    {0.5, 0},         // ( 0,-1,-1) small
    {0.25, kS},       // ( 0,-1, 0) small
    {0, 2 * kS},      // ( 0,-1, 1) medium
    {0.25, -kS},      // ( 0, 0,-1) small
    {0, 0},           // ( 0, 0, 0) zero
    {-0.25, kS},      // ( 0, 0, 1) small
    {0, -2 * kS},     // ( 0, 1,-1) medium
    {-0.25, -kS},     // ( 0, 1, 0) small
    {-0.5, 0},        // ( 0, 1, 1) small
    {1, 0},           // ( 1,-1,-1) large
    {0.75, kS},       // ( 1,-1, 0) medium
    {0.5, 2 * kS},    // ( 1,-1, 1) large
    {0.75, -kS},      // ( 1, 0,-1) medium
    {0.5, 0},         // ( 1, 0, 0) small
    {0.25, kS},       // ( 1, 0, 1) small
    {0.5, -2 * kS},   // ( 1, 1,-1) large
    {0.25, -kS},      // ( 1, 1, 0) small
    {0, 0},           // ( 1, 1, 1) zero
};

TEST(Npc3, IndexOrderIsTheLexicographicOrderOfLevels) {
  int u = 0;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c, ++u) {
        const Npc3Converter<double> npc;
        EXPECT_EQ(npc.leg_level(static_cast<SwitchIndex>(u), 0), a);
        EXPECT_EQ(npc.leg_level(static_cast<SwitchIndex>(u), 1), b);
        EXPECT_EQ(npc.leg_level(static_cast<SwitchIndex>(u), 2), c);
        const LegLevels l{static_cast<std::int8_t>(a), static_cast<std::int8_t>(b),
                          static_cast<std::int8_t>(c)};
        EXPECT_EQ(npc3_index(l), u);
      }
  EXPECT_EQ(Npc3Converter<double>::kInitialState, npc3_index({0, 0, 0}));
}

TEST(Npc3, TwentySevenVoltagesAreTheHandTabulatedHexagon) {
  const double vdc = 540;
  Npc3Converter<double> npc({vdc, 1e-3});
  std::set<std::pair<long, long>> distinct;
  int zero = 0, small = 0, medium = 0, large = 0;
  for (int u = 0; u < 27; ++u) {
    const AlphaBeta<double> v = npc.voltage(static_cast<SwitchIndex>(u), {0.0});
    EXPECT_NEAR(v.alpha, kHexagon[u][0] * vdc, 1e-12 * vdc) << "state " << u;
    EXPECT_NEAR(v.beta, kHexagon[u][1] * vdc, 1e-12 * vdc) << "state " << u;
    distinct.insert({std::lround(v.alpha * 1e6), std::lround(v.beta * 1e6)});
    const double m = std::hypot(v.alpha, v.beta) / vdc;
    if (m < 1e-12) ++zero;
    if (std::abs(m - 0.5) < 1e-12) ++small;
    if (std::abs(m - std::sqrt(3.0) / 2) < 1e-12) ++medium;
    if (std::abs(m - 1) < 1e-12) ++large;
  }
  EXPECT_EQ(distinct.size(), 19u);  // the three-level hexagon
  EXPECT_EQ(zero, 3);
  EXPECT_EQ(small, 12);
  EXPECT_EQ(medium, 6);
  EXPECT_EQ(large, 6);
}

TEST(Npc3, LargeVectorsAreTheTwoLevelActiveVectors) {
  // A leg at +1 or -1 is a two-level leg at 1 or 0 (eq 8), so with the same Vdc the six large
  // vectors and two outer zero vectors are eq (9)'s.
  const TwoLevelConverter<double> two_level({400});
  const Npc3Converter<double> npc({400, 1e-3});
  for (int u = 0; u < kSwitchStateCount; ++u) {
    const SwitchVector s = kSwitchStates[u];
    const LegLevels l{static_cast<std::int8_t>(2 * s.u1 - 1),
                      static_cast<std::int8_t>(2 * s.u2 - 1),
                      static_cast<std::int8_t>(2 * s.u3 - 1)};
    const auto expected = two_level.voltage(static_cast<SwitchIndex>(u), {});
    const auto v = npc.voltage(npc3_index(l), {3.0});  // the outer levels ignore v_np
    EXPECT_NEAR(v.alpha, expected.alpha, 1e-10) << u;
    EXPECT_NEAR(v.beta, expected.beta, 1e-10) << u;
  }
}

TEST(Npc3, NeutralPointDeviationMovesTheVoltagesAsDerived) {
  // v_C1 = Vdc/2 - v_np, v_C2 = Vdc/2 + v_np; hand-computed cases.
  const double vdc = 400, np = 7;
  const Npc3Converter<double> npc({vdc, 1e-3});
  const Npc3Converter<double>::State s{np};
  EXPECT_DOUBLE_EQ(npc.upper_capacitor_voltage(s), 193);
  EXPECT_DOUBLE_EQ(npc.lower_capacitor_voltage(s), 207);
  // P-type small (1,0,0): poles (Vdc/2, v_np, v_np) -> V_alpha = v_C1.
  auto v = npc.voltage(npc3_index({1, 0, 0}), s);
  EXPECT_NEAR(v.alpha, 193, 1e-12);
  EXPECT_NEAR(v.beta, 0, 1e-12);
  // N-type small (0,-1,-1): poles (v_np, -Vdc/2, -Vdc/2) -> V_alpha = v_C2.
  v = npc.voltage(npc3_index({0, -1, -1}), s);
  EXPECT_NEAR(v.alpha, 207, 1e-12);
  EXPECT_NEAR(v.beta, 0, 1e-12);
  // Medium (1,0,-1): V_alpha = 3Vdc/4 - v_np/2, V_beta = (sqrt3/2)(-Vdc/2 - v_np).
  v = npc.voltage(npc3_index({1, 0, -1}), s);
  EXPECT_NEAR(v.alpha, 300 - 3.5, 1e-12);
  EXPECT_NEAR(v.beta, std::sqrt(3.0) / 2 * (-200 - 7), 1e-12);
  // Zero vectors stay zero.
  for (std::int8_t level = -1; level <= 1; ++level) {
    v = npc.voltage(npc3_index({level, level, level}), s);
    EXPECT_NEAR(v.alpha, 0, 1e-12);
    EXPECT_NEAR(v.beta, 0, 1e-12);
  }
}

TEST(Npc3, TransitionsAreLevelChangesAndOuterJumpsAreForbidden) {
  const Npc3Converter<double> npc;
  int allowed_from_zero = 0, allowed_from_top = 0;
  for (int from = 0; from < 27; ++from)
    for (int to = 0; to < 27; ++to) {
      // Brute force: the base-3 digits of the indices, compared leg by leg.
      int expected = 0;
      bool jump = false;
      for (int leg = 0, f = from, t = to; leg < 3; ++leg, f /= 3, t /= 3) {
        const int d = std::abs(f % 3 - t % 3);
        expected += d;
        jump = jump || d == 2;
      }
      const auto f = static_cast<SwitchIndex>(from), t = static_cast<SwitchIndex>(to);
      EXPECT_EQ(npc.transitions(f, t), expected) << from << "->" << to;
      EXPECT_EQ(npc.allowed(f, t), !jump) << from << "->" << to;
      if (from == 13 && npc.allowed(f, t)) ++allowed_from_zero;
      if (from == 26 && npc.allowed(f, t)) ++allowed_from_top;
    }
  EXPECT_EQ(allowed_from_zero, 27);  // from (0,0,0) every leg may go anywhere
  EXPECT_EQ(allowed_from_top, 8);    // from (1,1,1) each leg only to 1 or 0
  EXPECT_EQ(npc.transitions(npc3_index({0, 0, 0}), npc3_index({1, -1, 0})), 2);
  EXPECT_EQ(npc.transitions(npc3_index({1, 1, 1}), npc3_index({-1, 1, 1})), 2);
  EXPECT_FALSE(npc.allowed(npc3_index({1, 1, 1}), npc3_index({-1, 1, 1})));
}

TEST(Npc3, NeutralPointCurrentIsTheSumOfTheClampedLegs) {
  const Npc3Converter<double> npc;
  const ThreePhase<double> i{10, -3, -7};
  EXPECT_DOUBLE_EQ(npc.neutral_point_current(npc3_index({1, 0, -1}), i), -3);
  EXPECT_DOUBLE_EQ(npc.neutral_point_current(npc3_index({1, 0, 0}), i), -10);   // b + c = -a
  EXPECT_DOUBLE_EQ(npc.neutral_point_current(npc3_index({0, -1, -1}), i), 10);  // its twin
  EXPECT_DOUBLE_EQ(npc.neutral_point_current(npc3_index({0, 0, 0}), i), 0);
  EXPECT_DOUBLE_EQ(npc.neutral_point_current(npc3_index({1, -1, -1}), i), 0);
  EXPECT_DOUBLE_EQ(npc.neutral_point_current(npc3_index({0, 1, 0}), i), 3);
}

TEST(Npc3, NeutralPointVoltageFollowsTheAnalyticSolutionForAConstantCurrent) {
  // Seen from O, the stiff source holds P and N, so C1 and C2 are in parallel: 2C. A constant
  // current i_np drawn out of O for t gives v_np(t) = v_np(0) - i_np t / (2C) in physical
  // volts; v_np is on eq (9)'s scale, 2/3 of that (docs/model.md): - i_np t / (3C).
  const double C = 470e-6, dt = 100e-6;
  const Npc3Converter<double> npc({400, C});
  const ThreePhase<double> i{12, -5, -7};
  const SwitchIndex u = npc3_index({1, 0, -1});  // i_np = i_b = -5 A
  Npc3Converter<double>::State s{-2.0};
  for (int k = 1; k <= 1000; ++k) {
    s = npc.advance(s, u, i, dt);
    const double t = k * dt;
    ASSERT_NEAR(s.v_np, -2.0 - (-5.0) * t / (3 * C), 1e-9) << k;
  }
  // One long step is the same line.
  EXPECT_NEAR(npc.advance({-2.0}, u, i, 0.1).v_np, -2.0 + 5 * 0.1 / (3 * C), 1e-9);
  // C1's charge changes by i_C1 t = i_np t / 2 (negative here: C1 feeds O), in physical volts.
  const double q1 =
      1.5 * C * (npc.upper_capacitor_voltage(s) - npc.upper_capacitor_voltage({-2.0}));
  EXPECT_NEAR(q1, -5.0 * 0.1 / 2, 1e-12);  // i_C1 = i_np / 2
  // No current through O: nothing moves.
  EXPECT_EQ(npc.advance({1.5}, npc3_index({1, 1, -1}), i, dt).v_np, 1.5);
}

TEST(Npc3, ValidateNamesTheBadParameter) {
  EXPECT_EQ(Npc3Parameters<double>{}.validate(), Error::kNone);
  EXPECT_EQ((Npc3Parameters<double>{0, 1e-3}.validate()), Error::kNpc3NonPositiveVdc);
  EXPECT_EQ((Npc3Parameters<double>{NAN, 1e-3}.validate()), Error::kNpc3NonPositiveVdc);
  EXPECT_EQ((Npc3Parameters<double>{400, -1}.validate()), Error::kNpc3NonPositiveCapacitance);
  EXPECT_EQ((Npc3Parameters<double>{400, INFINITY}.validate()), Error::kNpc3NonPositiveCapacitance);
  EXPECT_STREQ(describe(Error::kNpc3NonPositiveCapacitance),
               "converter capacitance must be a finite number > 0 F");
}

}  // namespace
}  // namespace enmpc
