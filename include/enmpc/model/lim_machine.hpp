#pragma once
/// @file
/// The LIM of the paper (eqs 1-7, Table 2) as a Machine: the reference model of the concept.
/// It forwards to lim_dynamics.hpp, so plant and prediction keep evaluating the same expressions.

#include "enmpc/model/lim_dynamics.hpp"
#include "enmpc/model/lim_power.hpp"
#include "enmpc/model/machine.hpp"

namespace enmpc {

template <typename ScalarT>
class LimMachine {
 public:
  using Scalar = ScalarT;
  using Parameters = LimParameters<Scalar>;
  using State = LimState<Scalar>;
  static constexpr const char* kName = "lim";
  static constexpr bool kFluxLimited = true;

  constexpr LimMachine() : LimMachine(Parameters{}) {}
  constexpr explicit LimMachine(const Parameters& p) { configure(p); }
  /// Retunes the model (the state lives with the caller).
  constexpr void configure(const Parameters& p) {
    parameters_ = p;
    coefficients_ = LimCoefficients<Scalar>::from(p);
    circuit_ = LimCircuit<Scalar>::from(p);
  }
  constexpr const Parameters& parameters() const { return parameters_; }
  constexpr const LimCoefficients<Scalar>& coefficients() const { return coefficients_; }

  constexpr State derivative(const State& x, AlphaBeta<Scalar> voltage, Scalar load) const {
    return enmpc::derivative(coefficients_, x, voltage, load);  // eqs 1-5
  }
  constexpr Scalar speed(const State& x) const { return x.v; }
  constexpr Scalar thrust(const State& x) const {
    return electromagnetic_force(coefficients_, x);  // eq 6
  }
  constexpr AlphaBeta<Scalar> primary_current(const State& x) const {
    return {x.i_alpha, x.i_beta};
  }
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
  /// (3/2)(sigma Ls |i_s|^2/2 + |lambda_r|^2/(2 Lr)) [J].
  constexpr Scalar magnetic_energy(const State& x) const {
    return lim_magnetic_energy(circuit_, x);
  }
  /// i_r = (lambda_r - Lm i_s)/Lr [A].
  constexpr AlphaBeta<Scalar> secondary_current(const State& x) const {
    return lim_secondary_current(circuit_, x);
  }

 private:
  Parameters parameters_{};
  LimCoefficients<Scalar> coefficients_{};
  LimCircuit<Scalar> circuit_{};
};

static_assert(Machine<LimMachine<double>>);
static_assert(Machine<LimMachine<float>>);
static_assert(HasPowerFlows<LimMachine<double>>);

}  // namespace enmpc
