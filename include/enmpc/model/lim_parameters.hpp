#pragma once
/// @file
/// Parameters of the linear induction motor (LIM) and the constants derived from them (eq 7).

#include <cmath>
#include <numbers>

#include "enmpc/error.hpp"

namespace enmpc {

/// Electrical and mechanical data of the LIM, per phase, in SI units.
/// Defaults are Table 2 of the paper with np = 4 (an 8-pole machine, Section V).
template <typename Scalar>
struct LimParameters {
  Scalar Rs = Scalar(5.3685);   ///< primary winding resistance [ohm] (Table 2)
  Scalar Rr = Scalar(3.5315);   ///< secondary resistance [ohm] (Table 2)
  Scalar Ls = Scalar(0.02846);  ///< primary inductance [H] (Table 2)
  Scalar Lr = Scalar(0.02846);  ///< secondary inductance [H] (Table 2)
  Scalar Lm = Scalar(0.02419);  ///< magnetizing inductance [H] (Table 2)
  Scalar h = Scalar(0.027);     ///< pole pitch [m] (Table 2)
  Scalar M = Scalar(2.78);      ///< total mass of the mover [kg] (Table 2)
  Scalar D = Scalar(36.0455);   ///< viscous friction and iron-loss coefficient [kg/s] (Table 2)
  Scalar np = Scalar(4);        ///< pole pairs [-] (8 poles, Section V)

  /// Leakage coefficient sigma = 1 - Lm^2/(Ls*Lr) [-] (below eq 5).
  constexpr Scalar sigma() const { return Scalar(1) - Lm * Lm / (Ls * Lr); }
  /// Secondary time constant Tr = Lr/Rr [s] (below eq 5).
  constexpr Scalar Tr() const { return Lr / Rr; }
  /// Force constant kf = 3*np*Lm*pi / (2*Lr*h) [N/(Wb*A)] (eq 7). Table 2 prints 592;
  /// the parameters give 593.4, so 592 is a rounding.
  constexpr Scalar kf() const {
    return Scalar(3) * np * Lm * std::numbers::pi_v<Scalar> / (Scalar(2) * Lr * h);
  }
  /// Electrical angular speed per unit mover speed, np*pi/h [rad/m] (eqs 1-4).
  constexpr Scalar electrical_rad_per_m() const { return np * std::numbers::pi_v<Scalar> / h; }

  /// The first condition this set violates, or Error::kNone.
  Error validate() const {
    const Scalar all[] = {Rs, Rr, Ls, Lr, Lm, h, M, D, np};
    for (Scalar value : all) {
      if (!std::isfinite(value)) return Error::kLimNotFinite;
    }
    if (!(Rs > 0) || !(Rr > 0)) return Error::kLimNonPositiveResistance;
    if (!(Ls > 0) || !(Lr > 0) || !(Lm > 0)) return Error::kLimNonPositiveInductance;
    if (!(Lm * Lm < Ls * Lr)) return Error::kLimMagnetizingNotBelowCoupling;
    if (!(h > 0)) return Error::kLimNonPositivePolePitch;
    if (!(M > 0)) return Error::kLimNonPositiveMass;
    if (!(D >= 0)) return Error::kLimNegativeFriction;
    if (!(np > 0)) return Error::kLimNonPositivePolePairs;
    return Error::kNone;
  }

  /// The same parameter set in another scalar type.
  template <typename Other>
  constexpr LimParameters<Other> as() const {
    return {Other(Rs), Other(Rr), Other(Ls), Other(Lr), Other(Lm),
            Other(h),  Other(M),  Other(D),  Other(np)};
  }
};

}  // namespace enmpc
