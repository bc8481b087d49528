#include "flux_estimator.hpp"

namespace enmpc::sim {

FluxEstimator::FluxEstimator(FluxEstimatorKind kind, const LimParameters<double>& model,
                             double period, double vdc)
    : kind_(kind), vdc_(vdc), voltage_model_(model, period) {
  voltage_model_.reset({0, 0});  // the machine starts de-energised
}

void FluxEstimator::update(const SwitchingPattern<double>& applied, const LimState<double>& plant) {
  // The voltage is piecewise constant, so its mean over the period integrates exactly.
  const AlphaBeta<double> voltage = applied.average_voltage(vdc_);
  const AlphaBeta<double> current{plant.i_alpha, plant.i_beta};
  switch (kind_) {
    case FluxEstimatorKind::kVoltageModel:
      voltage_model_.update(voltage, current);
      break;
  }
}

AlphaBeta<double> FluxEstimator::secondary_flux() const {
  switch (kind_) {
    case FluxEstimatorKind::kVoltageModel:
      return voltage_model_.secondary_flux();
  }
  return {};
}

}  // namespace enmpc::sim
