#pragma once
/// @file
/// What every machine with the LIM's structure shares (the LIM of eqs 1-7 and the rotary
/// induction machine): the state (i_s, psi_r, speed), the dynamics of lim_dynamics.hpp from
/// its coefficients, and the power flows of lim_power.hpp from its circuit. A machine derives
/// from it and sets both from its own parameters, so plant and prediction evaluate the same
/// expressions whichever machine it is.

#include "enmpc/model/lim_dynamics.hpp"
#include "enmpc/model/lim_power.hpp"

namespace enmpc {

template <typename Scalar>
class LimStructuredModel {
 public:
  using State = LimState<Scalar>;

  constexpr const LimCoefficients<Scalar>& coefficients() const { return coefficients_; }

  /// dx/dt for primary voltage V [V] and load [N or N m] (eqs 1-5).
  constexpr State derivative(const State& x, AlphaBeta<Scalar> voltage, Scalar load) const {
    return enmpc::derivative(coefficients_, x, voltage, load);
  }
  /// v [m/s] or omega_m [rad/s].
  constexpr Scalar speed(const State& x) const { return x.v; }
  /// F_e [N] or T_e [N m] (eq 6).
  constexpr Scalar thrust(const State& x) const { return electromagnetic_force(coefficients_, x); }
  constexpr AlphaBeta<Scalar> primary_current(const State& x) const {
    return {x.i_alpha, x.i_beta};
  }
  /// Secondary (rotor) flux [Wb].
  constexpr AlphaBeta<Scalar> flux(const State& x) const { return {x.lambda_alpha, x.lambda_beta}; }
  constexpr Scalar current_magnitude(const State& x) const { return x.current_magnitude(); }
  constexpr Scalar flux_magnitude(const State& x) const { return x.flux_magnitude(); }

  /// Power flows in physical three-phase watts (lim_power.hpp), dx the derivative at x.
  constexpr PowerFlows<Scalar> power_flows(const State& x, AlphaBeta<Scalar> voltage, Scalar,
                                           const State& dx) const {
    return lim_power_flows(circuit_, coefficients_, x, voltage, dx);
  }
  constexpr PowerFlows<Scalar> power_flows(const State& x, AlphaBeta<Scalar> voltage,
                                           Scalar load) const {
    return power_flows(x, voltage, load, derivative(x, voltage, load));
  }
  /// (3/2)(sigma Ls |i_s|^2/2 + |psi_r|^2/(2 Lr)) [J].
  constexpr Scalar magnetic_energy(const State& x) const {
    return lim_magnetic_energy(circuit_, x);
  }
  /// i_r = (psi_r - Lm i_s)/Lr [A], referred to the primary.
  constexpr AlphaBeta<Scalar> secondary_current(const State& x) const {
    return lim_secondary_current(circuit_, x);
  }

 protected:
  constexpr void set_structure(const LimCoefficients<Scalar>& c, const LimCircuit<Scalar>& k) {
    coefficients_ = c;
    circuit_ = k;
  }

 private:
  LimCoefficients<Scalar> coefficients_{};
  LimCircuit<Scalar> circuit_{};
};

}  // namespace enmpc
