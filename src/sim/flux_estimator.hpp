#pragma once
// The secondary-flux estimator a scenario chooses, driven by what the inverter applied. It runs
// in the controller's arithmetic (Scalar); the plant it observes is simulated in double.

#include "enmpc/estimation/drift_compensated_flux_estimator.hpp"
#include "enmpc/estimation/voltage_model_flux_estimator.hpp"
#include "enmpc/inverter/switching_pattern.hpp"
#include "scenario.hpp"

namespace enmpc::sim {

template <typename Scalar>
class BasicFluxEstimator {
 public:
  // `model`: the controller's nominal parameters; `period` [s]: update period; `vdc` [V].
  // `crossover` [rad/s] applies to the drift-safe kinds.
  BasicFluxEstimator(FluxEstimatorKind kind, const LimParameters<double>& model, double period,
                     double vdc, double crossover);

  // The plant was driven by `applied` over one period and is now in state `plant`, of which the
  // currents (and for the current-model blend the speed) are measured.
  void update(const SwitchingPattern<double>& applied, const LimState<double>& plant);
  // The same with the mean primary voltage over the period given [V] (a converter other than
  // the two-level inverter computes it).
  void update(AlphaBeta<double> mean_voltage, const LimState<double>& plant);
  AlphaBeta<Scalar> secondary_flux() const;

 private:
  FluxEstimatorKind kind_;
  double vdc_;
  VoltageModelFluxEstimator<Scalar> voltage_model_;          // eq 15
  DriftCompensatedFluxEstimator<Scalar> drift_compensated_;  // eq 15, corrected
};

using FluxEstimator = BasicFluxEstimator<double>;

extern template class BasicFluxEstimator<double>;
extern template class BasicFluxEstimator<float>;

}  // namespace enmpc::sim
