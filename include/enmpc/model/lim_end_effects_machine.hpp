#pragma once
/// @file
/// The LIM with end effects (machine "lim-end-effects"): Duncan's equivalent circuit (J. Duncan,
/// "Linear induction motor - equivalent-circuit model", IEE Proc. B 130(1), 1983) in the
/// stationary alpha-beta frame. A short primary moving at speed v leaves a secondary region
/// whose eddy currents oppose the magnetising flux; Duncan lumps this into the magnetising
/// branch with
///   Q    = l Rr / ((Lm + Llr) |v|)           (l: primary length)
///   f(Q) = (1 - e^-Q) / Q                    (f -> 0 as Q -> inf, i.e. v -> 0 or l -> inf;
///                                              f -> 1 as Q -> 0)
///   magnetising inductance Lm' = Lm (1 - f),  branch resistance Rb = Rr f in series with Lm'.
///
/// Per phase, and so identically on alpha and beta, the branch carries the magnetising current
/// i_m = i_s + i_r and both meshes see its voltage Rb i_m + d(Lm' i_m)/dt (docs/machines.md):
///   V_s = Rs i_s + Rb i_m + d psi_s/dt,   psi_s = Lls i_s + Lm' i_m
///   0   = Rr i_r + Rb i_m + d psi_r/dt - j omega_r psi_r,   psi_r = Llr i_r + Lm' i_m
/// with omega_r = (np pi / h) v as in eqs (1-4). With the state (i_s, psi_r, v) of the LIM these
/// are eqs (1-5) with speed-dependent coefficients (lim_end_effects_coefficients below), so the
/// LIM's own expressions (lim_dynamics.hpp) evaluate them. f is taken as constant within one
/// derivative (quasi-static: the d Lm'/dt terms, ~ (dv/dt)/(Q v) relative, are neglected, as in
/// the published dynamic forms of the circuit; docs/machines.md). With f = 0 the model is the
/// LIM of eqs (1-7).
///
/// Rb is a resistor carrying i_m in both loops; in steady state at slip s the secondary mesh sees
/// it as Rb/s, where Duncan's printed (supply-frequency) circuit has Rb: less thrust than the
/// printed circuit, up to 4.8 % at 2 m/s and 8.6 % at 4 m/s, most near synchronous speed. The
/// printed form would need the flux Lm' i_m + Rb * integral(i_m dt): two more states, unbounded
/// under a DC component of i_m, and no flux of the machine (docs/machines.md, "The secondary
/// mesh").
///
/// This is a plant model: a controller may keep predicting with the plain LIM
/// (LimEndEffectsParameters::without_end_effects()).

#include <cmath>
#include <limits>
#include <optional>

#include "enmpc/error.hpp"

#include "enmpc/model/lim_dynamics.hpp"
#include "enmpc/model/lim_power.hpp"
#include "enmpc/model/machine.hpp"

namespace enmpc {

/// The LIM of Table 2 plus what Duncan's circuit adds.
template <typename Scalar>
struct LimEndEffectsParameters {
  LimParameters<Scalar> lim{};  ///< the LIM (Table 2): Rs, Rr, Ls, Lr, Lm, h, M, D, np
  /// Primary length l [m]. The paper gives none; 2 np h = 8 pole pitches = 0.216 m is the
  /// shortest primary carrying the 8 poles of Section V (docs/machines.md).
  Scalar primary_length = Scalar(0.216);
  /// Share of the total leakage Ls + Lr - 2 Lm given to the secondary (Llr); empty: the split
  /// of the LIM parameters, Lls = Ls - Lm and Llr = Lr - Lm. Ls and Lr are the measured terminal
  /// quantities; the split between primary and secondary leakage is a convention (IEEE Std 112
  /// splits by design class) that the plain LIM does not see but Duncan's circuit does, since
  /// f(Q) acts on Lm alone.
  std::optional<Scalar> secondary_leakage_share{};

  /// Total leakage Ls + Lr - 2 Lm [H].
  constexpr Scalar total_leakage() const { return lim.Ls + lim.Lr - Scalar(2) * lim.Lm; }
  /// Llr [H].
  constexpr Scalar secondary_leakage() const {
    return secondary_leakage_share ? *secondary_leakage_share * total_leakage() : lim.Lr - lim.Lm;
  }
  /// Lls [H].
  constexpr Scalar primary_leakage() const {
    return secondary_leakage_share ? (Scalar(1) - *secondary_leakage_share) * total_leakage()
                                   : lim.Ls - lim.Lm;
  }
  /// The LIM without end effects with this leakage split (Ls = Lm + Lls, Lr = Lm + Llr): the
  /// model a controller that ignores the end effects predicts with. Equal to `lim` when the
  /// share is empty.
  constexpr LimParameters<Scalar> without_end_effects() const {
    LimParameters<Scalar> p = lim;
    if (secondary_leakage_share) {
      p.Ls = lim.Lm + primary_leakage();
      p.Lr = lim.Lm + secondary_leakage();
    }
    return p;
  }

  Error validate() const {
    if (lim.validate() != Error::kNone) return Error::kEndEffectsLim;
    if (!std::isfinite(primary_length) ||
        (secondary_leakage_share && !std::isfinite(*secondary_leakage_share)))
      return Error::kEndEffectsNotFinite;
    if (!(primary_length > 0)) return Error::kEndEffectsNonPositivePrimaryLength;
    if (secondary_leakage_share &&
        !(*secondary_leakage_share > 0 && *secondary_leakage_share < Scalar(1)))
      return Error::kEndEffectsLeakageShareRange;
    if (!(primary_leakage() > 0) || !(secondary_leakage() > 0))
      return Error::kEndEffectsNonPositiveLeakage;
    return Error::kNone;
  }
};

/// Duncan's f(Q) = (1 - e^-Q)/Q [-] given 1/Q = (Lm + Llr)|v| / (l Rr): 0 at v = 0 (Q infinite,
/// no end effect), 1 when |v| is so large that Q underflows to 0; NaN for a NaN speed.
template <typename Scalar>
Scalar end_effect_factor_of_inverse_q(Scalar inverse_q) {
  if (!(inverse_q > 0)) return inverse_q == 0 ? Scalar(0) : inverse_q;  // v = 0, or NaN
  const Scalar q = Scalar(1) / inverse_q;
  if (q == 0) return Scalar(1);  // the limit Q -> 0
  return -std::expm1(-q) / q;    // (1 - e^-Q)/Q, accurate for small Q too
}

/// f(Q) itself, for Q >= 0 (infinite allowed).
template <typename Scalar>
Scalar end_effect_factor(Scalar q) {
  if (q == 0) return Scalar(1);
  return -std::expm1(-q) / q;  // Q = inf gives 0
}

/// Q = l Rr / ((Lm + Llr) |v|) [-] (infinite at v = 0).
template <typename Scalar>
Scalar end_effect_q(const LimEndEffectsParameters<Scalar>& p, Scalar v) {
  const Scalar speed = std::fabs(v);
  if (speed == 0) return std::numeric_limits<Scalar>::infinity();
  return p.primary_length * p.lim.Rr / ((p.lim.Lm + p.secondary_leakage()) * speed);
}

/// The coefficients of eqs (1-5) of Duncan's circuit at end-effect factor f (docs/machines.md
/// derives them). With f = 0 they are LimCoefficients::from(without_end_effects()).
template <typename Scalar>
LimCoefficients<Scalar> lim_end_effects_coefficients(const LimEndEffectsParameters<Scalar>& p,
                                                     Scalar f) {
  const LimParameters<Scalar>& lim = p.lim;
  const Scalar lls = p.primary_leakage(), llr = p.secondary_leakage();
  const Scalar lm = lim.Lm * (Scalar(1) - f);  // Lm' = Lm (1 - f(Q))
  const Scalar rb = lim.Rr * f;                // Rb = Rr f(Q), in series with Lm'
  const Scalar lr = llr + lm;                  // Lr' = Llr + Lm'
  const Scalar k = lm / lr;                    // psi_s = sigma'Ls' i_s + (Lm'/Lr') psi_r
  const Scalar leakage = lls + lm * llr / lr;  // sigma' Ls' = Ls' - Lm'^2/Lr'
  LimCoefficients<Scalar> c;
  c.flux_rotation = lim.electrical_rad_per_m();       // np pi/h (eqs 3-4)
  c.flux_decay = (lim.Rr + rb) / lr;                  // (Rr + Rb)/Lr'
  c.current_to_flux = (lim.Rr * lm - rb * llr) / lr;  // (Rr Lm' - Rb Llr)/Lr'
  c.voltage_gain = Scalar(1) / leakage;               // 1/(sigma' Ls')
  c.current_decay = (lim.Rs + rb * llr / lr + k * c.current_to_flux) * c.voltage_gain;
  c.flux_to_current = (k * c.flux_decay - rb / lr) * c.voltage_gain;
  c.speed_to_current = c.flux_rotation * k * c.voltage_gain;  // np pi Lm'/(sigma'Ls' Lr' h)
  c.kf = Scalar(1.5) * c.flux_rotation * k;                   // eq (7) with Lm', Lr'
  c.inverse_mass = Scalar(1) / lim.M;
  c.friction_per_mass = lim.D / lim.M;
  return c;
}

template <typename ScalarT>
class LimEndEffectsMachine {
 public:
  using Scalar = ScalarT;
  using Parameters = LimEndEffectsParameters<Scalar>;
  using State = LimState<Scalar>;
  static constexpr const char* kName = "lim-end-effects";
  static constexpr bool kFluxLimited = true;

  LimEndEffectsMachine() : LimEndEffectsMachine(Parameters{}) {}
  explicit LimEndEffectsMachine(const Parameters& p) { configure(p); }
  void configure(const Parameters& p) {
    parameters_ = p;
    inverse_q_per_speed_ = (p.lim.Lm + p.secondary_leakage()) / (p.primary_length * p.lim.Rr);
  }
  const Parameters& parameters() const { return parameters_; }

  /// f(Q) at mover speed v [m/s] (|v| used: the end effect does not depend on the direction).
  Scalar end_effect_factor_at(Scalar v) const {
    return end_effect_factor_of_inverse_q(inverse_q_per_speed_ * std::fabs(v));
  }
  /// The coefficients of eqs (1-5) at mover speed v [m/s].
  LimCoefficients<Scalar> coefficients_at(Scalar v) const {
    return lim_end_effects_coefficients(parameters_, end_effect_factor_at(v));
  }

  State derivative(const State& x, AlphaBeta<Scalar> voltage, Scalar load) const {
    return enmpc::derivative(coefficients_at(x.v), x, voltage, load);  // eqs 1-5, Duncan
  }
  Scalar speed(const State& x) const { return x.v; }
  /// F_e = (3/2)(np pi/h)(Lm'/Lr')(lambda_alpha i_beta - lambda_beta i_alpha) [N] (eq 6).
  Scalar thrust(const State& x) const { return electromagnetic_force(coefficients_at(x.v), x); }
  AlphaBeta<Scalar> primary_current(const State& x) const { return {x.i_alpha, x.i_beta}; }
  /// The secondary flux psi_r = Llr i_r + Lm' i_m [Wb].
  AlphaBeta<Scalar> flux(const State& x) const { return {x.lambda_alpha, x.lambda_beta}; }
  Scalar current_magnitude(const State& x) const { return x.current_magnitude(); }
  Scalar flux_magnitude(const State& x) const { return x.flux_magnitude(); }

  /// The circuit at mover speed v [m/s]: Lm' = Lm (1 - f), Lr' = Llr + Lm', Rb = Rr f.
  LimCircuit<Scalar> circuit_at(Scalar v) const {
    const Parameters& p = parameters_;
    const Scalar f = end_effect_factor_at(v);
    const Scalar llr = p.secondary_leakage(), lm = p.lim.Lm * (Scalar(1) - f);
    const Scalar lr = llr + lm;
    return {p.lim.Rs, p.lim.Rr, p.lim.Rr * f, lm, lr, p.primary_leakage() + lm * llr / lr, p.lim.D};
  }
  /// df/dv [s/m] at mover speed v: (1 - e^-Q (1 + Q)) / (Q v), with 1/(Q v) = c sign(v) for
  /// c = 1/(Q |v|); 0 at v = 0 (|v| has no derivative there; one point of measure zero).
  Scalar end_effect_factor_slope(Scalar v) const {
    if (!(v != 0)) return Scalar(0);
    const Scalar q = Scalar(1) / (inverse_q_per_speed_ * std::fabs(v));
    const Scalar g = std::isinf(q) ? Scalar(1) : -std::expm1(-q) - q * std::exp(-q);
    return g * (v > 0 ? inverse_q_per_speed_ : -inverse_q_per_speed_);
  }

  /// Power flows in physical three-phase watts (lim_power.hpp) of the circuit at the state's
  /// speed; Rb |i_m|^2 is other_loss (the end effect's eddy currents). The quasi-static f leaves
  /// -(dW/dv)(dv/dt) out of the equations (docs/model.md): quasi_static_gap.
  PowerFlows<Scalar> power_flows(const State& x, AlphaBeta<Scalar> voltage, Scalar,
                                 const State& dx) const {
    const LimCircuit<Scalar> k = circuit_at(x.v);
    PowerFlows<Scalar> p = lim_power_flows(k, coefficients_at(x.v), x, voltage, dx);
    // dW/dLm' = (3/2)(Llr^2 |i_s|^2 - |psi_r|^2) / (2 Lr'^2); dLm'/dv = -Lm df/dv.
    const Scalar llr = k.secondary_leakage();
    const Scalar i2 = x.i_alpha * x.i_alpha + x.i_beta * x.i_beta;
    const Scalar psi2 = x.lambda_alpha * x.lambda_alpha + x.lambda_beta * x.lambda_beta;
    const Scalar dw_dlm = kThreePhasePower<Scalar> * (llr * llr * i2 - psi2) / (2 * k.Lr * k.Lr);
    const Scalar dw_dv = dw_dlm * (-parameters_.lim.Lm * end_effect_factor_slope(x.v));
    p.magnetic_power += dw_dv * dx.v;  // the full dW/dt along the trajectory
    p.quasi_static_gap = -dw_dv * dx.v;
    return p;
  }
  PowerFlows<Scalar> power_flows(const State& x, AlphaBeta<Scalar> voltage, Scalar load) const {
    return power_flows(x, voltage, load, derivative(x, voltage, load));
  }
  /// (3/2)(sigma'Ls' |i_s|^2/2 + |psi_r|^2/(2 Lr')) [J] at the state's speed.
  Scalar magnetic_energy(const State& x) const { return lim_magnetic_energy(circuit_at(x.v), x); }
  /// i_r = (psi_r - Lm' i_s)/Lr' [A].
  AlphaBeta<Scalar> secondary_current(const State& x) const {
    return lim_secondary_current(circuit_at(x.v), x);
  }

 private:
  Parameters parameters_{};
  Scalar inverse_q_per_speed_{};  ///< (Lm + Llr)/(l Rr) [s/m]: 1/Q per unit |v|
};

static_assert(Machine<LimEndEffectsMachine<double>>);
static_assert(Machine<LimEndEffectsMachine<float>>);
static_assert(HasPowerFlows<LimEndEffectsMachine<double>>);

}  // namespace enmpc
