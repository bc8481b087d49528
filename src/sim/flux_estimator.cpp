#include "flux_estimator.hpp"

#include "precision.hpp"

namespace enmpc::sim {

namespace {

template <typename Scalar>
DriftCompensationParams<Scalar> correction(FluxEstimatorKind kind, double crossover) {
  DriftCompensationParams<Scalar> p;
  p.correction = kind == FluxEstimatorKind::kLowPass ? FluxCorrection::kLowPass
                                                     : FluxCorrection::kCurrentModel;
  p.crossover = Scalar(crossover);
  return p;
}

}  // namespace

const char* flux_estimator_name(FluxEstimatorKind kind) {
  switch (kind) {
    case FluxEstimatorKind::kVoltageModel:
      return "voltage-model";
    case FluxEstimatorKind::kLowPass:
      return "low-pass";
    case FluxEstimatorKind::kCurrentModelBlend:
      return "current-model-blend";
  }
  return "unknown";
}

template <typename Scalar>
BasicFluxEstimator<Scalar>::BasicFluxEstimator(const EstimatorSettings& settings,
                                               const LimParameters<double>& model, double period,
                                               double vdc)
    : kind_(settings.kind),
      vdc_(vdc),
      voltage_model_(with_scalar<Scalar>(model), Scalar(period)),
      drift_compensated_(with_scalar<Scalar>(model), Scalar(period),
                         correction<Scalar>(settings.kind, settings.crossover)) {
  voltage_model_.reset({0, 0});  // the machine starts de-energised and at rest
  drift_compensated_.reset({0, 0}, {0, 0}, Scalar(0));
}

template <typename Scalar>
void BasicFluxEstimator<Scalar>::update(const SwitchingPattern<double>& applied,
                                        const LimState<double>& plant) {
  // The voltage is piecewise constant, so its mean over the period integrates exactly.
  update(applied.average_voltage(vdc_), plant);
}

template <typename Scalar>
void BasicFluxEstimator<Scalar>::update(AlphaBeta<double> mean, const LimState<double>& plant) {
  const AlphaBeta<Scalar> voltage{Scalar(mean.alpha), Scalar(mean.beta)};
  const AlphaBeta<Scalar> current{Scalar(plant.i_alpha), Scalar(plant.i_beta)};
  switch (kind_) {
    case FluxEstimatorKind::kVoltageModel:
      voltage_model_.update(voltage, current);
      break;
    case FluxEstimatorKind::kLowPass:
    case FluxEstimatorKind::kCurrentModelBlend:
      drift_compensated_.update(voltage, current, Scalar(plant.v));  // the speed is measured
      break;
  }
}

template <typename Scalar>
AlphaBeta<Scalar> BasicFluxEstimator<Scalar>::secondary_flux() const {
  switch (kind_) {
    case FluxEstimatorKind::kVoltageModel:
      return voltage_model_.secondary_flux();
    case FluxEstimatorKind::kLowPass:
    case FluxEstimatorKind::kCurrentModelBlend:
      return drift_compensated_.secondary_flux();
  }
  return {};
}

template class BasicFluxEstimator<double>;
template class BasicFluxEstimator<float>;

}  // namespace enmpc::sim
