#pragma once
/// @file
/// What a controller asks of the inverter over one of its periods: a sequence of switch states,
/// each held for a duration. ENMPC and DTC hold one state for the whole period; a PWM
/// modulator gives up to 7 segments (e.g. 000, 100, 110, 111, 110, 100, 000).

#include <array>

#include "enmpc/inverter/switch_state.hpp"

namespace enmpc {

inline constexpr int kMaxSwitchSegments = 8;

template <typename Scalar>
struct SwitchSegment {
  SwitchIndex state = kZeroLow;  ///< index into U (eq 10)
  Scalar duration{};             ///< [s]
};

template <typename Scalar>
struct SwitchingPattern {
  std::array<SwitchSegment<Scalar>, kMaxSwitchSegments> segments{};
  int count = 0;

  /// One state held for `period` [s].
  static constexpr SwitchingPattern hold(SwitchIndex state, Scalar period) {
    SwitchingPattern p;
    p.segments[0] = {state, period};
    p.count = 1;
    return p;
  }
  constexpr Scalar period() const {
    Scalar total{};
    for (int i = 0; i < count; ++i) total += segments[i].duration;
    return total;
  }
  /// Average primary voltage over the pattern [V] (eq 9 is linear in u).
  constexpr AlphaBeta<Scalar> average_voltage(Scalar vdc) const {
    AlphaBeta<Scalar> sum{};
    const Scalar total = period();
    for (int i = 0; i < count; ++i) {
      const AlphaBeta<Scalar> v = primary_voltage(kSwitchStates[segments[i].state], vdc);
      sum.alpha += v.alpha * segments[i].duration;
      sum.beta += v.beta * segments[i].duration;
    }
    if (total > Scalar(0)) {
      sum.alpha /= total;
      sum.beta /= total;
    }
    return sum;
  }
};

}  // namespace enmpc
