#pragma once
// The simulated LIM: eqs 1-5 integrated by RK4 with sub-steps, voltage held over each call.

#include "enmpc/model/lim_dynamics.hpp"

namespace enmpc::sim {

class Plant {
 public:
  Plant(const LimParameters<double>& parameters, int substeps);

  // Integrates over `duration` [s] with `voltage` [V] and `load_force` [N] held; returns false
  // if the state became non-finite.
  bool advance(AlphaBeta<double> voltage, double load_force, double duration) {
    return advance(voltage, load_force, duration, substeps_);
  }
  // The same with an explicit number of RK4 sub-steps.
  bool advance(AlphaBeta<double> voltage, double load_force, double duration, int substeps);
  int substeps() const { return substeps_; }

  const LimState<double>& state() const { return state_; }
  void set_state(const LimState<double>& x) { state_ = x; }
  const LimCoefficients<double>& coefficients() const { return coefficients_; }
  // Largest |lambda_r| [Wb] and |i_s| [A] seen at any sub-step of the last advance().
  double peak_flux() const { return peak_flux_; }
  double peak_current() const { return peak_current_; }

 private:
  LimCoefficients<double> coefficients_;
  int substeps_;
  LimState<double> state_{};
  double peak_flux_ = 0.0;
  double peak_current_ = 0.0;
};

}  // namespace enmpc::sim
