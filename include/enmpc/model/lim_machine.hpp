#pragma once
/// @file
/// The LIM of the paper (eqs 1-7, Table 2) as a Machine: the reference model of the concept.
/// It forwards to lim_dynamics.hpp, so plant and prediction keep evaluating the same expressions.

#include "enmpc/model/lim_dynamics.hpp"
#include "enmpc/model/lim_structured_model.hpp"
#include "enmpc/model/machine.hpp"

namespace enmpc {

template <typename ScalarT>
class LimMachine : public LimStructuredModel<ScalarT> {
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
    this->set_structure(LimCoefficients<Scalar>::from(p), LimCircuit<Scalar>::from(p));
  }
  constexpr const Parameters& parameters() const { return parameters_; }

 private:
  Parameters parameters_{};
};

static_assert(Machine<LimMachine<double>>);
static_assert(Machine<LimMachine<float>>);
static_assert(HasPowerFlows<LimMachine<double>>);

}  // namespace enmpc
