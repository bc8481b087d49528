#pragma once
/// @file
/// Device losses of a converter leg (docs/converters.md): switching energy per transition and
/// conduction loss of the IGBT or diode carrying the phase current. An accounting model: the
/// plant keeps the ideal converter's voltages; the dc link supplies these losses on top.
///
/// Switching: a leg transition from level l0 to l1 with phase current i (positive out of the
/// leg into the machine) at that instant commutates |i| against the voltage V of the step. If
/// (l1 - l0) i > 0 the current moves onto an IGBT that turns on, against the recovering diode
/// that carried it: E_on + E_rr; otherwise an IGBT turns off and the current moves onto a diode:
/// E_off. Both scaled linearly from the datasheet's test point:
///   E = E_ref (|i| / I_ref) (V / V_ref).
/// A turn-on and a turn-off, i.e. one switching cycle, cost E_on + E_off + E_rr.
///
/// Conduction: a device carrying |i| drops V0 + r |i|, so it dissipates (V0 + r |i|) |i|.

#include <cmath>

#include "enmpc/error.hpp"

namespace enmpc {

/// One IGBT with its anti-parallel diode. Defaults: SEMIKRON SKM 50 GB 063 D (SEMITRANS 2,
/// 600 V, 50 A superfast NPT-IGBT half-bridge module), typical values at Tj = 125 C,
/// V_CC = 300 V, I_C = 50 A, R_G = 22 ohm, V_GE = +-15 V (docs/converters.md gives the source).
template <typename Scalar>
struct DeviceParameters {
  Scalar e_on = Scalar(2.5e-3);   ///< IGBT turn-on energy at the reference point [J]
  Scalar e_off = Scalar(1.8e-3);  ///< IGBT turn-off energy at the reference point [J]
  /// Diode reverse-recovery energy [J]: not in the datasheet; 1/4 Q_rr V_CC with Q_rr = 3.2 uC
  /// at 50 A, 300 V (the usual triangular-recovery estimate).
  Scalar e_rr = Scalar(0.24e-3);
  Scalar reference_current = Scalar(50);   ///< I_ref of the switching energies [A]
  Scalar reference_voltage = Scalar(300);  ///< V_ref of the switching energies [V]
  /// IGBT threshold V_CE0 [V] and slope r_CE [ohm]: the line through V_CE(sat) = 2.0 V at 30 A
  /// and 2.4 V at 50 A (Tj = 125 C).
  Scalar igbt_threshold = Scalar(1.4);
  Scalar igbt_resistance = Scalar(0.020);
  /// Diode threshold V_F0 [V] and slope r_F [ohm] (Tj = 125 C: V_TO <= 0.9 V, r_T = 10 mOhm;
  /// V_F = 1.35 V at 50 A).
  Scalar diode_threshold = Scalar(0.9);
  Scalar diode_resistance = Scalar(0.010);

  Error validate() const {
    const auto non_negative = [](Scalar x) { return std::isfinite(x) && x >= 0; };
    if (!non_negative(e_on) || !non_negative(e_off) || !non_negative(e_rr))
      return Error::kDeviceNegativeEnergy;
    if (!(std::isfinite(reference_current) && reference_current > 0) ||
        !(std::isfinite(reference_voltage) && reference_voltage > 0))
      return Error::kDeviceNonPositiveReference;
    if (!non_negative(igbt_threshold) || !non_negative(igbt_resistance) ||
        !non_negative(diode_threshold) || !non_negative(diode_resistance))
      return Error::kDeviceNegativeConduction;
    return Error::kNone;
  }
};

/// Energy [J] of one leg transition by `step` levels (l1 - l0, nonzero) with phase current i [A]
/// commutating `voltage` [V] per level.
template <typename Scalar>
constexpr Scalar transition_energy(const DeviceParameters<Scalar>& d, int step, Scalar i,
                                   Scalar voltage) {
  const Scalar levels = Scalar(step < 0 ? -step : step);
  const bool turn_on = Scalar(step) * i > 0;  // current moves onto an IGBT turning on
  const Scalar reference = turn_on ? d.e_on + d.e_rr : d.e_off;
  const Scalar magnitude = i < 0 ? -i : i;
  return levels * reference * (magnitude / d.reference_current) * (voltage / d.reference_voltage);
}

/// Conduction loss [W] of one IGBT carrying |i| = magnitude [A].
template <typename Scalar>
constexpr Scalar igbt_conduction(const DeviceParameters<Scalar>& d, Scalar magnitude) {
  return (d.igbt_threshold + d.igbt_resistance * magnitude) * magnitude;
}

/// Conduction loss [W] of one diode carrying |i| = magnitude [A].
template <typename Scalar>
constexpr Scalar diode_conduction(const DeviceParameters<Scalar>& d, Scalar magnitude) {
  return (d.diode_threshold + d.diode_resistance * magnitude) * magnitude;
}

}  // namespace enmpc
