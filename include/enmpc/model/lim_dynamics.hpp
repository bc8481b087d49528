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

// The right-hand sides of eqs 1-6, written once for any value type T: a scalar, or a SIMD pack
// holding several candidate states (the ENMPC search's lanes). derivative() below and the search
// both call them, so plant, prediction and search evaluate the same expressions in the same
// order, bit for bit.

/// Eq (1) without its voltage term (1/(sigma Ls)) V_alpha [A/s].
template <typename Scalar, typename T>
constexpr T current_rate_alpha_free(const LimCoefficients<Scalar>& c, T i_alpha, T lambda_alpha,
                                    T lambda_beta, T v) {
  return -c.current_decay * i_alpha + c.flux_to_current * lambda_alpha +
         (c.speed_to_current * v) * lambda_beta;  // eq 1
}

/// Eq (2) without its voltage term [A/s].
template <typename Scalar, typename T>
constexpr T current_rate_beta_free(const LimCoefficients<Scalar>& c, T i_beta, T lambda_alpha,
                                   T lambda_beta, T v) {
  return -c.current_decay * i_beta - (c.speed_to_current * v) * lambda_alpha +
         c.flux_to_current * lambda_beta;  // eq 2
}

/// Eq (3) [Wb/s].
template <typename Scalar, typename T>
constexpr T flux_rate_alpha(const LimCoefficients<Scalar>& c, T i_alpha, T lambda_alpha,
                            T lambda_beta, T v) {
  return c.current_to_flux * i_alpha - c.flux_decay * lambda_alpha -
         (c.flux_rotation * v) * lambda_beta;  // eq 3
}

/// Eq (4) [Wb/s].
template <typename Scalar, typename T>
constexpr T flux_rate_beta(const LimCoefficients<Scalar>& c, T i_beta, T lambda_alpha,
                           T lambda_beta, T v) {
  return c.current_to_flux * i_beta + (c.flux_rotation * v) * lambda_alpha -
         c.flux_decay * lambda_beta;  // eq 4
}

/// Eq (6): F_e = kf (lambda_alpha i_beta - lambda_beta i_alpha) [N].
template <typename Scalar, typename T>
constexpr T electromagnetic_force(const LimCoefficients<Scalar>& c, T i_alpha, T i_beta,
                                  T lambda_alpha, T lambda_beta) {
  return c.kf * (lambda_alpha * i_beta - lambda_beta * i_alpha);  // eq 6
}

/// Eq (5) [m/s^2] for force F_e [N] and load F_L [N].
template <typename Scalar, typename T>
constexpr T speed_rate(const LimCoefficients<Scalar>& c, T electromagnetic, T v, Scalar load) {
  return c.inverse_mass * electromagnetic - c.friction_per_mass * v -
         c.inverse_mass * load;  // eq 5
}

/// Electromagnetic force F_e [N] of a state (eq 6).
template <typename Scalar>
constexpr Scalar electromagnetic_force(const LimCoefficients<Scalar>& c,
                                       const LimState<Scalar>& x) {
  return electromagnetic_force(c, x.i_alpha, x.i_beta, x.lambda_alpha, x.lambda_beta);
}

/// dx/dt for primary voltage V [V] and load force F_L [N] (eqs 1-5).
template <typename Scalar>
constexpr LimState<Scalar> derivative(const LimCoefficients<Scalar>& c, const LimState<Scalar>& x,
                                      AlphaBeta<Scalar> voltage, Scalar load_force) {
  LimState<Scalar> dx;
  dx.i_alpha = current_rate_alpha_free(c, x.i_alpha, x.lambda_alpha, x.lambda_beta, x.v) +
               c.voltage_gain * voltage.alpha;  // eq 1
  dx.i_beta = current_rate_beta_free(c, x.i_beta, x.lambda_alpha, x.lambda_beta, x.v) +
              c.voltage_gain * voltage.beta;                                            // eq 2
  dx.lambda_alpha = flux_rate_alpha(c, x.i_alpha, x.lambda_alpha, x.lambda_beta, x.v);  // eq 3
  dx.lambda_beta = flux_rate_beta(c, x.i_beta, x.lambda_alpha, x.lambda_beta, x.v);     // eq 4
  dx.v = speed_rate(c, electromagnetic_force(c, x), x.v, load_force);                   // eq 5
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
