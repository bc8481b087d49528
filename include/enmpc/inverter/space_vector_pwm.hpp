#pragma once
/// @file
/// Carrier-based space-vector PWM: min-max zero-sequence injection and a symmetric
/// (centre-aligned) triangular carrier (Holmes & Lipo, "Pulse Width Modulation for Power
/// Converters", Wiley 2003, Sec. 6.6; Blasko, IEEE Trans. Ind. Appl. 33(3), 1997).
///
/// With the scaling of eq (9), V = (3/2) Vdc [2/3 -1/3 -1/3; 0 -1/sqrt3 1/sqrt3] u, a leg duty
/// d_x (the average of u_x over the carrier period) produces the average voltage V(d); the rows
/// of eq (9) sum to zero, so adding one zero-sequence value to all three duties leaves V
/// unchanged. The phase references are v = to_three_phase(V*) (phase b at -120 deg, c at
/// +120 deg), d - mean(d) = v / (1.5 Vdc), and min-max injection centres them:
///   d_x = 1/2 + (v_x - (max v + min v)/2) / (1.5 Vdc).
/// Each leg is on for d_x Tc, centred in the period, so the pattern is
///   000, (max leg), (max, mid legs), 111, (max, mid legs), (max leg), 000
/// and each leg with 0 < d_x < 1 switches on once and off once per period.
/// Linear range: max v - min v <= 1.5 Vdc, which is exactly the hexagon of the six active
/// vectors (inscribed circle radius sqrt(3)/2 Vdc). Over-modulation: a command outside the
/// hexagon is scaled radially onto its boundary (angle kept, magnitude reduced).

#include <algorithm>
#include <array>
#include <cmath>

#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/inverter/switching_pattern.hpp"

namespace enmpc {

/// Index into U (eq 10) of a leg combination.
constexpr SwitchIndex switch_index_of(SwitchVector s) {
  for (int i = 0; i < kSwitchStateCount; ++i)
    if (kSwitchStates[i] == s) return static_cast<SwitchIndex>(i);
  return kZeroLow;
}

template <typename Scalar>
struct SpaceVectorPwmResult {
  SwitchingPattern<Scalar> pattern{};  ///< switch states over one carrier period
  std::array<Scalar, 3> duty{};        ///< leg duties d_a, d_b, d_c in [0, 1]
  AlphaBeta<Scalar> applied{};         ///< the average voltage the pattern gives [V]
  bool overmodulated = false;          ///< the command was outside the hexagon and was scaled
  bool fault = false;                  ///< non-finite or impossible input: 000 held instead
};

/// The pattern over one carrier period `carrier_period` [s] whose average voltage (eq 9) is
/// `command` [V] for DC-link voltage `vdc` [V], or its radial projection onto the hexagon.
template <typename Scalar>
SpaceVectorPwmResult<Scalar> space_vector_pwm(AlphaBeta<Scalar> command, Scalar vdc,
                                              Scalar carrier_period) {
  SpaceVectorPwmResult<Scalar> result;
  if (!std::isfinite(command.alpha) || !std::isfinite(command.beta) || !std::isfinite(vdc) ||
      !std::isfinite(carrier_period) || !(vdc > 0) || !(carrier_period > 0)) {
    result.pattern = SwitchingPattern<Scalar>::hold(
        kZeroLow, std::isfinite(carrier_period) && carrier_period > 0 ? carrier_period : Scalar(0));
    result.fault = true;
    return result;
  }
  const ThreePhase<Scalar> phase = to_three_phase(command);  // inverse of eq 9's projection
  std::array<Scalar, 3> v{phase.a, phase.b, phase.c};
  const Scalar v_max = std::max({v[0], v[1], v[2]});
  const Scalar v_min = std::min({v[0], v[1], v[2]});
  const Scalar span = Scalar(1.5) * vdc;  // max - min reachable: the hexagon
  Scalar scale = Scalar(1);
  if (v_max - v_min > span) {
    scale = span / (v_max - v_min);  // radial projection onto the hexagon boundary
    result.overmodulated = true;
  }
  const Scalar zero_sequence = -(v_max + v_min) / Scalar(2) * scale;  // min-max injection
  for (int x = 0; x < 3; ++x) {
    const Scalar d = Scalar(0.5) + (v[x] * scale + zero_sequence) / span;
    result.duty[x] = std::clamp(d, Scalar(0), Scalar(1));
  }

  // Legs by decreasing duty; centre-aligned on-times give the edges at (1 - d) Tc/2.
  std::array<int, 3> order{0, 1, 2};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2 - i; ++j)
      if (result.duty[order[j]] < result.duty[order[j + 1]]) std::swap(order[j], order[j + 1]);
  const Scalar d_hi = result.duty[order[0]], d_mid = result.duty[order[1]],
               d_lo = result.duty[order[2]];
  SwitchVector legs{0, 0, 0};
  const auto with_leg_on = [](SwitchVector s, int leg) {
    if (leg == 0) s.u1 = 1;
    if (leg == 1) s.u2 = 1;
    if (leg == 2) s.u3 = 1;
    return s;
  };
  const SwitchVector s0 = legs;
  const SwitchVector s1 = with_leg_on(s0, order[0]);
  const SwitchVector s2 = with_leg_on(s1, order[1]);
  const SwitchVector s3 = with_leg_on(s2, order[2]);
  const Scalar half = carrier_period / Scalar(2);
  const std::array<SwitchVector, 7> states{s0, s1, s2, s3, s2, s1, s0};
  const std::array<Scalar, 7> durations{(Scalar(1) - d_hi) * half, (d_hi - d_mid) * half,
                                        (d_mid - d_lo) * half,     d_lo * carrier_period,
                                        (d_mid - d_lo) * half,     (d_hi - d_mid) * half,
                                        (Scalar(1) - d_hi) * half};
  auto& p = result.pattern;
  p.count = 0;
  for (int i = 0; i < 7; ++i) {
    if (!(durations[i] > 0)) continue;  // an edge that coincides with another
    const SwitchIndex state = switch_index_of(states[i]);
    if (p.count > 0 && p.segments[p.count - 1].state == state) {
      p.segments[p.count - 1].duration += durations[i];  // merge equal neighbours
    } else {
      p.segments[p.count++] = {state, durations[i]};
    }
  }
  if (p.count == 0) p = SwitchingPattern<Scalar>::hold(kZeroLow, carrier_period);
  result.applied = p.average_voltage(vdc);
  return result;
}

}  // namespace enmpc
