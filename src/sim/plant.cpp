#include "plant.hpp"

#include <algorithm>

namespace enmpc::sim {

Plant::Plant(const LimParameters<double>& parameters, int substeps)
    : coefficients_(LimCoefficients<double>::from(parameters)), substeps_(substeps) {}

bool Plant::advance(AlphaBeta<double> voltage, double load_force, double duration, int substeps) {
  const double dt = duration / substeps;
  peak_flux_ = state_.flux_magnitude();
  peak_current_ = state_.current_magnitude();
  for (int s = 0; s < substeps; ++s) {
    state_ = rk4_step(coefficients_, state_, voltage, load_force, dt);
    peak_flux_ = std::max(peak_flux_, state_.flux_magnitude());
    peak_current_ = std::max(peak_current_, state_.current_magnitude());
  }
  return state_.is_finite();
}

}  // namespace enmpc::sim
