#include "flux_estimator.hpp"

namespace enmpc::sim {

namespace {

DriftCompensationParams<double> correction(FluxEstimatorKind kind, double crossover) {
  DriftCompensationParams<double> p;
  p.correction = kind == FluxEstimatorKind::kLowPass ? FluxCorrection::kLowPass
                                                     : FluxCorrection::kCurrentModel;
  p.crossover = crossover;
  return p;
}

}  // namespace

FluxEstimator::FluxEstimator(FluxEstimatorKind kind, const LimParameters<double>& model,
                             double period, double vdc, double crossover)
    : kind_(kind),
      vdc_(vdc),
      voltage_model_(model, period),
      drift_compensated_(model, period, correction(kind, crossover)) {
  voltage_model_.reset({0, 0});  // the machine starts de-energised and at rest
  drift_compensated_.reset({0, 0}, {0, 0}, 0.0);
}

void FluxEstimator::update(const SwitchingPattern<double>& applied, const LimState<double>& plant) {
  // The voltage is piecewise constant, so its mean over the period integrates exactly.
  const AlphaBeta<double> voltage = applied.average_voltage(vdc_);
  const AlphaBeta<double> current{plant.i_alpha, plant.i_beta};
  switch (kind_) {
    case FluxEstimatorKind::kVoltageModel:
      voltage_model_.update(voltage, current);
      break;
    case FluxEstimatorKind::kLowPass:
    case FluxEstimatorKind::kCurrentModelBlend:
      drift_compensated_.update(voltage, current, plant.v);  // the speed is measured
      break;
  }
}

AlphaBeta<double> FluxEstimator::secondary_flux() const {
  switch (kind_) {
    case FluxEstimatorKind::kVoltageModel:
      return voltage_model_.secondary_flux();
    case FluxEstimatorKind::kLowPass:
    case FluxEstimatorKind::kCurrentModelBlend:
      return drift_compensated_.secondary_flux();
  }
  return {};
}

}  // namespace enmpc::sim
