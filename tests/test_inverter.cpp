// The inverter against the paper: Table 1 as printed, eq (9) by hand.

#include <gtest/gtest.h>

#include <cmath>

#include "enmpc/inverter/switch_state.hpp"

namespace enmpc {
namespace {

// Table 1 of the paper, typed in as printed: row = u(k+j-1), column = u(k+j).
constexpr int kPrintedTable1[8][8] = {{0, 2, 2, 1, 3, 1, 1, 2}, {2, 0, 2, 1, 1, 3, 1, 2},
                                      {2, 2, 0, 3, 1, 1, 1, 2}, {1, 1, 3, 0, 2, 2, 2, 1},
                                      {3, 1, 1, 2, 0, 2, 2, 1}, {1, 3, 1, 2, 2, 0, 2, 1},
                                      {1, 1, 1, 2, 2, 2, 0, 3}, {2, 2, 2, 1, 1, 1, 3, 0}};

TEST(Inverter, TransitionsEqualPrintedTable1EntryForEntry) {
  for (int from = 0; from < 8; ++from)
    for (int to = 0; to < 8; ++to)
      EXPECT_EQ(kTransitionTable[from][to], kPrintedTable1[from][to])
          << "row " << from + 1 << " column " << to + 1;
}

TEST(Inverter, SwitchStatesAreInTheOrderOfEq10) {
  EXPECT_EQ(kSwitchStates[0], (SwitchVector{1, 0, 0}));
  EXPECT_EQ(kSwitchStates[3], (SwitchVector{1, 1, 0}));
  EXPECT_EQ(kSwitchStates[kZeroLow], (SwitchVector{0, 0, 0}));
  EXPECT_EQ(kSwitchStates[kZeroHigh], (SwitchVector{1, 1, 1}));
}

TEST(Inverter, Eq9AsPrintedGivesVdcOnAlphaForState100) {
  const double vdc = 400;
  const auto v = primary_voltage(SwitchVector{1, 0, 0}, vdc);
  EXPECT_DOUBLE_EQ(v.alpha, vdc);
  EXPECT_NEAR(v.beta, 0.0, 1e-12);
}

TEST(Inverter, Eq9ByHandForEveryState) {
  const double vdc = 300;
  for (const SwitchVector s : kSwitchStates) {
    // 1.5 Vdc [2/3 -1/3 -1/3; 0 -1/sqrt3 1/sqrt3] u, multiplied out by hand.
    const double alpha = vdc * (1.0 * s.u1 - 0.5 * s.u2 - 0.5 * s.u3);
    const double beta = vdc * (std::sqrt(3.0) / 2) * (s.u3 - s.u2);
    const auto v = primary_voltage(s, vdc);
    EXPECT_NEAR(v.alpha, alpha, 1e-9);
    EXPECT_NEAR(v.beta, beta, 1e-9);
  }
}

TEST(Inverter, ActiveVectorsHaveMagnitudeVdcSixtyDegreesApartAndZeroVectorsAreZero) {
  const double vdc = 250;
  const auto table = voltage_table(vdc);
  double angles[6];
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(std::hypot(table[i].alpha, table[i].beta), vdc, 1e-9);
    angles[i] = std::atan2(table[i].beta, table[i].alpha) * 180 / M_PI;
  }
  EXPECT_NEAR(angles[0], 0, 1e-9);     // (1,0,0)
  EXPECT_NEAR(angles[5], 60, 1e-9);    // (1,0,1)
  EXPECT_NEAR(angles[2], 120, 1e-9);   // (0,0,1)
  EXPECT_NEAR(angles[4], 180, 1e-9);   // (0,1,1)
  EXPECT_NEAR(angles[1], -120, 1e-9);  // (0,1,0)
  EXPECT_NEAR(angles[3], -60, 1e-9);   // (1,1,0)
  for (SwitchIndex zero : {kZeroLow, kZeroHigh}) {
    EXPECT_NEAR(table[zero].alpha, 0, 1e-12);
    EXPECT_NEAR(table[zero].beta, 0, 1e-12);
  }
}

TEST(Inverter, ThreePhaseInverseRecoversBalancedPhases) {
  // Balanced phases a, b = a at -120 deg, c at +120 deg (eq 9's orientation).
  for (double angle = 0; angle < 6.3; angle += 0.37) {
    const double a = std::cos(angle), b = std::cos(angle + 2 * M_PI / 3),
                 c = std::cos(angle - 2 * M_PI / 3);
    const AlphaBeta<double> x{(2 * a - b - c) / 3, (c - b) / std::sqrt(3.0)};
    const auto p = to_three_phase(x);
    EXPECT_NEAR(p.a, a, 1e-12);
    EXPECT_NEAR(p.b, b, 1e-12);
    EXPECT_NEAR(p.c, c, 1e-12);
  }
}

}  // namespace
}  // namespace enmpc
