#pragma once
/// @file
/// Power flows and stored magnetic energy of the induction-machine structure of eqs (1-6)
/// (the LIM, the rotary induction machine and, with its branch resistance, Duncan's
/// end-effect circuit), in physical three-phase watts and joules (power_flows.hpp).
///
/// The T circuit per phase: V_s = Rs i_s + Rb i_m + d psi_s/dt, 0 = Rr i_r + Rb i_m +
/// d psi_r/dt - j omega_r psi_r, psi_s = Ls i_s + Lm i_r, psi_r = Lr i_r + Lm i_s, i_m = i_s + i_r
/// (Rb = 0 without end effects). Multiplying by i_s and i_r:
///   v.i_s = Rs|i_s|^2 + Rr|i_r|^2 + Rb|i_m|^2 + dW/dt + omega_r (Lm/Lr)(psi_r x i_s)
/// with W = sigma Ls |i_s|^2 / 2 + |psi_r|^2 / (2 Lr). The last term times 3/2 is
/// kf (psi_r x i_s) v = F_e v with kf of eq (7): eqs (1-7) are power-consistent under
/// p = (3/2) v.i (docs/model.md).

#include "enmpc/model/lim_dynamics.hpp"
#include "enmpc/model/power_flows.hpp"

namespace enmpc {

/// The circuit constants the power flows need [ohm, H, kg/s or N m s].
template <typename Scalar>
struct LimCircuit {
  Scalar Rs{};       ///< primary resistance [ohm]
  Scalar Rr{};       ///< secondary resistance [ohm]
  Scalar Rb{};       ///< magnetising-branch resistance (end effects) [ohm]; 0 without
  Scalar Lm{};       ///< magnetising inductance [H]
  Scalar Lr{};       ///< secondary inductance Llr + Lm [H]
  Scalar leakage{};  ///< sigma Ls = Ls - Lm^2/Lr [H]
  Scalar D{};        ///< viscous friction [kg/s] or [N m s] (eq 5)

  static constexpr LimCircuit from(const LimParameters<Scalar>& p) {
    return {p.Rs, p.Rr, Scalar(0), p.Lm, p.Lr, p.sigma() * p.Ls, p.D};
  }
  constexpr Scalar secondary_leakage() const { return Lr - Lm; }
};

/// Secondary current i_r = (psi_r - Lm i_s)/Lr [A].
template <typename Scalar>
constexpr AlphaBeta<Scalar> lim_secondary_current(const LimCircuit<Scalar>& k,
                                                  const LimState<Scalar>& x) {
  return {(x.lambda_alpha - k.Lm * x.i_alpha) / k.Lr, (x.lambda_beta - k.Lm * x.i_beta) / k.Lr};
}

/// W = (3/2) (sigma Ls |i_s|^2 / 2 + |psi_r|^2 / (2 Lr)) [J].
template <typename Scalar>
constexpr Scalar lim_magnetic_energy(const LimCircuit<Scalar>& k, const LimState<Scalar>& x) {
  const Scalar i2 = x.i_alpha * x.i_alpha + x.i_beta * x.i_beta;
  const Scalar psi2 = x.lambda_alpha * x.lambda_alpha + x.lambda_beta * x.lambda_beta;
  return kThreePhasePower<Scalar> * (k.leakage * i2 + psi2 / k.Lr) / Scalar(2);
}

/// The power flows at state x under voltage V [V], dx = the derivative at x (eqs 1-5). The
/// mechanical term is F_e v with F_e of eq (6) from the coefficients, so the identity of
/// power_flows.hpp holds only if kf is the power-consistent eq (7) (tests/test_energy_balance.cpp).
template <typename Scalar>
constexpr PowerFlows<Scalar> lim_power_flows(const LimCircuit<Scalar>& k,
                                             const LimCoefficients<Scalar>& c,
                                             const LimState<Scalar>& x, AlphaBeta<Scalar> voltage,
                                             const LimState<Scalar>& dx) {
  constexpr Scalar three_halves = kThreePhasePower<Scalar>;
  const AlphaBeta<Scalar> ir = lim_secondary_current(k, x);
  const Scalar llr = k.secondary_leakage();
  const Scalar im_alpha = (x.lambda_alpha + llr * x.i_alpha) / k.Lr;  // i_s + i_r
  const Scalar im_beta = (x.lambda_beta + llr * x.i_beta) / k.Lr;
  PowerFlows<Scalar> p;
  p.electrical_input = three_halves * (voltage.alpha * x.i_alpha + voltage.beta * x.i_beta);
  p.stator_copper = three_halves * k.Rs * (x.i_alpha * x.i_alpha + x.i_beta * x.i_beta);
  p.secondary_copper = three_halves * k.Rr * (ir.alpha * ir.alpha + ir.beta * ir.beta);
  p.other_loss = three_halves * k.Rb * (im_alpha * im_alpha + im_beta * im_beta);
  p.magnetic_power =
      three_halves * (k.leakage * (x.i_alpha * dx.i_alpha + x.i_beta * dx.i_beta) +
                      (x.lambda_alpha * dx.lambda_alpha + x.lambda_beta * dx.lambda_beta) / k.Lr);
  p.mechanical_output = electromagnetic_force(c, x) * x.v;  // F_e v, eq (6)
  p.friction = k.D * x.v * x.v;                             // D v^2, eq (5)
  return p;
}

}  // namespace enmpc
