#pragma once
/// @file
/// The LIM of the paper (eqs 1-7, Table 2) as a Machine: the reference model of the concept.
/// It forwards to lim_dynamics.hpp, so plant and prediction keep evaluating the same expressions.

#include "enmpc/model/lim_dynamics.hpp"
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

 private:
  Parameters parameters_{};
  LimCoefficients<Scalar> coefficients_{};
};

static_assert(Machine<LimMachine<double>>);
static_assert(Machine<LimMachine<float>>);

}  // namespace enmpc
