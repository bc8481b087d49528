#pragma once
/// @file
/// Continuous dynamics of the LIM (eqs 1-6) and their forward-Euler discretisation.
/// The same code serves the plant (double, RK4 in the simulator) and the controller's
/// prediction (any scalar, forward Euler).

#include "enmpc/model/lim_parameters.hpp"
#include "enmpc/model/lim_state.hpp"

namespace enmpc {

/// The coefficients of eqs 1-5, computed once from a parameter set so that the
/// prediction loop only multiplies and adds.
template <typename Scalar>
struct LimCoefficients {
  Scalar current_decay{};      ///< Rs/(sigma Ls) + (1-sigma)/(sigma Tr) [1/s]     (eqs 1-2)
  Scalar flux_to_current{};    ///< Lm/(sigma Ls Lr Tr) [A/(Wb s)]                 (eqs 1-2)
  Scalar speed_to_current{};   ///< np Lm pi/(sigma Ls Lr h) [A/(Wb m)]            (eqs 1-2)
  Scalar voltage_gain{};       ///< 1/(sigma Ls) [A/(V s)]                         (eqs 1-2)
  Scalar current_to_flux{};    ///< Lm/Tr [ohm]                                    (eqs 3-4)
  Scalar flux_decay{};         ///< 1/Tr [1/s]                                     (eqs 3-4)
  Scalar flux_rotation{};      ///< np pi/h [rad/m]                                (eqs 3-4)
  Scalar kf{};                 ///< force constant [N/(Wb A)]                      (eq 7)
  Scalar inverse_mass{};       ///< 1/M [1/kg]                                     (eq 5)
  Scalar friction_per_mass{};  ///< D/M [1/s]                                     (eq 5)

  static constexpr LimCoefficients from(const LimParameters<Scalar>& p) {
    const Scalar sigma = p.sigma();
    const Scalar tr = p.Tr();
    const Scalar pi = std::numbers::pi_v<Scalar>;
    LimCoefficients c;
    c.current_decay = p.Rs / (sigma * p.Ls) + (Scalar(1) - sigma) / (sigma * tr);
    c.flux_to_current = p.Lm / (sigma * p.Ls * p.Lr * tr);
    c.speed_to_current = p.np * p.Lm * pi / (sigma * p.Ls * p.Lr * p.h);
    c.voltage_gain = Scalar(1) / (sigma * p.Ls);
    c.current_to_flux = p.Lm / tr;
    c.flux_decay = Scalar(1) / tr;
    c.flux_rotation = p.np * pi / p.h;
    c.kf = p.kf();
    c.inverse_mass = Scalar(1) / p.M;
    c.friction_per_mass = p.D / p.M;
    return c;
  }
};

/// Electromagnetic force F_e = kf (lambda_alpha i_beta - lambda_beta i_alpha) [N] (eq 6).
template <typename Scalar>
constexpr Scalar electromagnetic_force(const LimCoefficients<Scalar>& c,
                                       const LimState<Scalar>& x) {
  return c.kf * (x.lambda_alpha * x.i_beta - x.lambda_beta * x.i_alpha);  // eq 6
}

/// dx/dt for primary voltage V [V] and load force F_L [N] (eqs 1-5).
template <typename Scalar>
constexpr LimState<Scalar> derivative(const LimCoefficients<Scalar>& c, const LimState<Scalar>& x,
                                      AlphaBeta<Scalar> voltage, Scalar load_force) {
  const Scalar speed_coupling = c.speed_to_current * x.v;
  const Scalar rotation = c.flux_rotation * x.v;
  LimState<Scalar> dx;
  dx.i_alpha = -c.current_decay * x.i_alpha + c.flux_to_current * x.lambda_alpha +
               speed_coupling * x.lambda_beta + c.voltage_gain * voltage.alpha;  // eq 1
  dx.i_beta = -c.current_decay * x.i_beta - speed_coupling * x.lambda_alpha +
              c.flux_to_current * x.lambda_beta + c.voltage_gain * voltage.beta;  // eq 2
  dx.lambda_alpha = c.current_to_flux * x.i_alpha - c.flux_decay * x.lambda_alpha -
                    rotation * x.lambda_beta;  // eq 3
  dx.lambda_beta = c.current_to_flux * x.i_beta + rotation * x.lambda_alpha -
                   c.flux_decay * x.lambda_beta;  // eq 4
  dx.v = c.inverse_mass * electromagnetic_force(c, x) - c.friction_per_mass * x.v -
         c.inverse_mass * load_force;  // eq 5
  return dx;
}

/// x + dt * dx (componentwise).
template <typename Scalar>
constexpr LimState<Scalar> advance(const LimState<Scalar>& x, const LimState<Scalar>& dx,
                                   Scalar dt) {
  return {x.i_alpha + dt * dx.i_alpha, x.i_beta + dt * dx.i_beta,
          x.lambda_alpha + dt * dx.lambda_alpha, x.lambda_beta + dt * dx.lambda_beta,
          x.v + dt * dx.v};
}

/// One forward-Euler step of length dt [s]: the paper's discrete model for MPC (Section II-A).
template <typename Scalar>
constexpr LimState<Scalar> euler_step(const LimCoefficients<Scalar>& c, const LimState<Scalar>& x,
                                      AlphaBeta<Scalar> voltage, Scalar load_force, Scalar dt) {
  return advance(x, derivative(c, x, voltage, load_force), dt);
}

/// One classical fourth-order Runge-Kutta step of length dt [s] (plant integration).
template <typename Scalar>
constexpr LimState<Scalar> rk4_step(const LimCoefficients<Scalar>& c, const LimState<Scalar>& x,
                                    AlphaBeta<Scalar> voltage, Scalar load_force, Scalar dt) {
  const Scalar half = dt / Scalar(2);
  const LimState<Scalar> k1 = derivative(c, x, voltage, load_force);
  const LimState<Scalar> k2 = derivative(c, advance(x, k1, half), voltage, load_force);
  const LimState<Scalar> k3 = derivative(c, advance(x, k2, half), voltage, load_force);
  const LimState<Scalar> k4 = derivative(c, advance(x, k3, dt), voltage, load_force);
  const Scalar sixth = dt / Scalar(6);
  return {x.i_alpha + sixth * (k1.i_alpha + 2 * k2.i_alpha + 2 * k3.i_alpha + k4.i_alpha),
          x.i_beta + sixth * (k1.i_beta + 2 * k2.i_beta + 2 * k3.i_beta + k4.i_beta),
          x.lambda_alpha + sixth * (k1.lambda_alpha + 2 * k2.lambda_alpha + 2 * k3.lambda_alpha +
                                    k4.lambda_alpha),
          x.lambda_beta +
              sixth * (k1.lambda_beta + 2 * k2.lambda_beta + 2 * k3.lambda_beta + k4.lambda_beta),
          x.v + sixth * (k1.v + 2 * k2.v + 2 * k3.v + k4.v)};
}

}  // namespace enmpc
