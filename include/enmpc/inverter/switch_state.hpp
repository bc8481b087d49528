#pragma once
/// @file
/// The two-level three-phase inverter: its 8 switch states (eq 10), their primary voltages
/// (eq 9) and the number of leg transitions between two states (Table 1).

#include <array>
#include <cstdint>
#include <numbers>

#include "enmpc/model/lim_state.hpp"

namespace enmpc {

/// Leg positions (u1, u2, u3), each 1 = upper switch on (v_i = +Vdc/2), 0 = lower (eq 8).
struct SwitchVector {
  std::uint8_t u1, u2, u3;
  friend constexpr bool operator==(SwitchVector, SwitchVector) = default;
};

/// Index of a switch state in the set U of eq (10), 0-based (the paper's element i is index i-1).
using SwitchIndex = std::uint8_t;

inline constexpr int kSwitchStateCount = 8;

/// The set U in the order of eq (10).
inline constexpr std::array<SwitchVector, kSwitchStateCount> kSwitchStates{
    {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, 1}, {1, 0, 1}, {0, 0, 0}, {1, 1, 1}}};

/// The zero-voltage states (0,0,0) and (1,1,1) of U.
inline constexpr SwitchIndex kZeroLow = 6;
inline constexpr SwitchIndex kZeroHigh = 7;

/// Leg transitions from state `from` to state `to`: the Hamming distance of the switch
/// vectors, which is how Table 1 counts them.
constexpr int transitions(SwitchVector from, SwitchVector to) {
  return (from.u1 != to.u1) + (from.u2 != to.u2) + (from.u3 != to.u3);
}

/// T(i, j) of Table 1 for 0-based indices into U.
constexpr int transitions(SwitchIndex from, SwitchIndex to) {
  return transitions(kSwitchStates[from], kSwitchStates[to]);
}

/// The whole of Table 1, computed: kTransitionTable[from][to].
inline constexpr std::array<std::array<std::uint8_t, kSwitchStateCount>, kSwitchStateCount>
    kTransitionTable = [] {
      std::array<std::array<std::uint8_t, kSwitchStateCount>, kSwitchStateCount> table{};
      for (int from = 0; from < kSwitchStateCount; ++from)
        for (int to = 0; to < kSwitchStateCount; ++to)
          table[from][to] = static_cast<std::uint8_t>(
              transitions(static_cast<SwitchIndex>(from), static_cast<SwitchIndex>(to)));
      return table;
    }();

/// Primary voltage of a switch vector, eq (9) as printed (with its 3/2 factor):
/// [Va; Vb] = Vdc * 3/2 * [2/3 -1/3 -1/3; 0 -1/sqrt3 1/sqrt3] [u1; u2; u3].
/// Every active state has magnitude Vdc; (1,0,0) gives V_alpha = Vdc.
template <typename Scalar>
constexpr AlphaBeta<Scalar> primary_voltage(SwitchVector s, Scalar vdc) {
  const Scalar u1 = s.u1, u2 = s.u2, u3 = s.u3;
  const Scalar inv_sqrt3 = std::numbers::inv_sqrt3_v<Scalar>;
  const Scalar gain = vdc * Scalar(1.5);
  return {gain * (Scalar(2) / 3 * u1 - Scalar(1) / 3 * u2 - Scalar(1) / 3 * u3),  // eq 9
          gain * (-inv_sqrt3 * u2 + inv_sqrt3 * u3)};                             // eq 9
}

/// The 8 voltage vectors of U for a given DC-link voltage [V].
template <typename Scalar>
constexpr std::array<AlphaBeta<Scalar>, kSwitchStateCount> voltage_table(Scalar vdc) {
  std::array<AlphaBeta<Scalar>, kSwitchStateCount> table{};
  for (int i = 0; i < kSwitchStateCount; ++i) table[i] = primary_voltage(kSwitchStates[i], vdc);
  return table;
}

/// Phase quantities (a, b, c) from alpha-beta ones, the inverse of the projection in eq (9):
/// with eq (9)'s rows, phase b lies at -120 deg and phase c at +120 deg.
template <typename Scalar>
struct ThreePhase {
  Scalar a{}, b{}, c{};
};

template <typename Scalar>
constexpr ThreePhase<Scalar> to_three_phase(AlphaBeta<Scalar> x) {
  const Scalar half_sqrt3 = std::numbers::sqrt3_v<Scalar> / 2;
  return {x.alpha, -x.alpha / 2 - half_sqrt3 * x.beta, -x.alpha / 2 + half_sqrt3 * x.beta};
}

}  // namespace enmpc
