#pragma once
/// @file
/// The rotary squirrel-cage induction machine (machine "induction") in the stationary
/// alpha-beta frame, amplitude-invariant (the scaling of eq 9), rotor quantities referred to
/// the stator (Krause, Wasynczuk & Sudhoff, "Analysis of Electric Machinery and Drive
/// Systems", Wiley-IEEE, the symmetrical induction machine; docs/machines.md):
///   d i_s/dt   = -(Rs/(sigma Ls) + (1-sigma)/(sigma Tr)) i_s + Lm/(sigma Ls Lr Tr) psi_r
///                - j p omega_m Lm/(sigma Ls Lr) psi_r + V_s/(sigma Ls)
///   d psi_r/dt = (Lm/Tr) i_s - psi_r/Tr + j p omega_m psi_r
///   d omega_m/dt = (T_e - B omega_m - T_L)/J,   T_e = (3/2) p (Lm/Lr)(psi_ra i_sb - psi_rb i_sa)
/// These are eqs (1-7) of the LIM with the electrical speed p omega_m for (np pi/h) v, torque
/// for force and J, B for M, D: the state is a LimState read as (i_s alpha, i_s beta [A],
/// psi_r alpha, psi_r beta [Wb], omega_m [rad/s, mechanical]) and the load is a torque [N m].
/// So the LIM's expressions evaluate it, and every controller written for the LIM's structure
/// (the fast ENMPC search of enmpc_search.hpp above all) controls it through
/// InductionParameters::as_lim_parameters(), unchanged.

#include <cmath>
#include <numbers>

#include "enmpc/error.hpp"

#include "enmpc/model/lim_dynamics.hpp"
#include "enmpc/model/lim_structured_model.hpp"
#include "enmpc/model/machine.hpp"

namespace enmpc {

namespace detail {
/// Inductance [H] of a reactance [ohm] given at 60 Hz.
template <typename Scalar>
constexpr Scalar henry_at_60hz(double reactance) {
  return Scalar(reactance / (2 * std::numbers::pi * 60));
}
}  // namespace detail

/// Per-phase data of the machine, referred to the stator, SI units. Defaults: the 3-hp,
/// 4-pole, 220-V, 60-Hz machine of Krause, Wasynczuk & Sudhoff (the induction-machine
/// parameter table of the free-acceleration section): rs = 0.435 ohm, Xls = X'lr = 0.754 ohm,
/// XM = 26.13 ohm, r'r = 0.816 ohm, J = 0.089 kg m^2. Recalled, not read: no copy of the book
/// was available offline to check the values or the table number (docs/machines.md). The book
/// gives no friction; B = 0.
template <typename Scalar>
struct InductionParameters {
  Scalar Rs = Scalar(0.435);  ///< stator resistance [ohm]
  Scalar Rr = Scalar(0.816);  ///< rotor resistance referred to the stator [ohm]
  Scalar Ls = detail::henry_at_60hz<Scalar>(0.754 + 26.13);  ///< Lls + Lm [H]
  Scalar Lr = detail::henry_at_60hz<Scalar>(0.754 + 26.13);  ///< Llr + Lm [H]
  Scalar Lm = detail::henry_at_60hz<Scalar>(26.13);          ///< magnetising inductance [H]
  Scalar pole_pairs = Scalar(2);                             ///< p [-] (4 poles)
  Scalar J = Scalar(0.089);                                  ///< rotor inertia [kg m^2]
  Scalar B = Scalar(0);  ///< viscous friction [N m s] (not given: 0)

  constexpr Scalar sigma() const { return Scalar(1) - Lm * Lm / (Ls * Lr); }
  constexpr Scalar Tr() const { return Lr / Rr; }
  /// Torque constant (3/2) p Lm/Lr [N m/(Wb A)] (eq 7 with p for np pi/h).
  constexpr Scalar torque_constant() const { return Scalar(1.5) * pole_pairs * Lm / Lr; }

  /// The same machine as LimParameters: np = p and pole pitch h = pi, so that np pi/h = p
  /// [rad electrical per rad mechanical], M = J, D = B. LimCoefficients::from() of it gives
  /// flux_rotation = p, kf = 3 p Lm/(2 Lr), inverse_mass = 1/J, friction_per_mass = B/J: what
  /// Enmpc, Dtc and Foc take as EnmpcParams::model etc. (speeds then read as rad/s, forces as
  /// N m).
  constexpr LimParameters<Scalar> as_lim_parameters() const {
    return {Rs, Rr, Ls, Lr, Lm, std::numbers::pi_v<Scalar>, J, B, pole_pairs};
  }

  Error validate() const {
    const Scalar all[] = {Rs, Rr, Ls, Lr, Lm, pole_pairs, J, B};
    for (Scalar value : all)
      if (!std::isfinite(value)) return Error::kInductionNotFinite;
    if (!(Rs > 0) || !(Rr > 0)) return Error::kInductionNonPositiveResistance;
    if (!(Ls > 0) || !(Lr > 0) || !(Lm > 0)) return Error::kInductionNonPositiveInductance;
    if (!(Lm * Lm < Ls * Lr)) return Error::kInductionMagnetizingNotBelowCoupling;
    if (!(pole_pairs > 0)) return Error::kInductionNonPositivePolePairs;
    if (!(J > 0)) return Error::kInductionNonPositiveInertia;
    if (!(B >= 0)) return Error::kInductionNegativeFriction;
    return Error::kNone;
  }
};

/// The coefficients of the LIM's eqs (1-5) for the rotary machine, written in its own terms.
template <typename Scalar>
constexpr LimCoefficients<Scalar> induction_coefficients(const InductionParameters<Scalar>& p) {
  const Scalar sigma_ls = p.sigma() * p.Ls;
  const Scalar tr = p.Tr();
  LimCoefficients<Scalar> c;
  c.current_decay = p.Rs / sigma_ls + (Scalar(1) - p.sigma()) / (p.sigma() * tr);
  c.flux_to_current = p.Lm / (sigma_ls * p.Lr * tr);
  c.speed_to_current = p.pole_pairs * p.Lm / (sigma_ls * p.Lr);  // p omega_m for np pi v/h
  c.voltage_gain = Scalar(1) / sigma_ls;
  c.current_to_flux = p.Lm / tr;
  c.flux_decay = Scalar(1) / tr;
  c.flux_rotation = p.pole_pairs;  // electrical rad/s per mechanical rad/s
  c.kf = p.torque_constant();      // (3/2) p Lm/Lr
  c.inverse_mass = Scalar(1) / p.J;
  c.friction_per_mass = p.B / p.J;
  return c;
}

template <typename ScalarT>
class InductionMachine : public LimStructuredModel<ScalarT> {
 public:
  using Scalar = ScalarT;
  using Parameters = InductionParameters<Scalar>;
  /// (i_s alpha [A], i_s beta [A], psi_r alpha [Wb], psi_r beta [Wb], omega_m [rad/s]).
  using State = LimState<Scalar>;
  static constexpr const char* kName = "induction";
  static constexpr bool kFluxLimited = true;

  constexpr InductionMachine() : InductionMachine(Parameters{}) {}
  constexpr explicit InductionMachine(const Parameters& p) { configure(p); }
  constexpr void configure(const Parameters& p) {
    parameters_ = p;
    this->set_structure(induction_coefficients(p), LimCircuit<Scalar>{p.Rs, p.Rr, Scalar(0), p.Lm,
                                                                      p.Lr, p.sigma() * p.Ls, p.B});
  }
  constexpr const Parameters& parameters() const { return parameters_; }

 private:
  Parameters parameters_{};
};

static_assert(Machine<InductionMachine<double>>);
static_assert(Machine<InductionMachine<float>>);
static_assert(HasPowerFlows<InductionMachine<double>>);

}  // namespace enmpc
