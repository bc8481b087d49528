#pragma once
// The secondary-flux estimator a scenario chooses, driven by what the inverter applied. It runs
// in the controller's arithmetic (Scalar); the plant it observes is simulated in double.

#include "enmpc/estimation/drift_compensated_flux_estimator.hpp"
#include "enmpc/estimation/voltage_model_flux_estimator.hpp"
#include "enmpc/inverter/switching_pattern.hpp"
#include "enmpc/model/lim_parameters.hpp"

namespace enmpc::sim {

// Which secondary-flux estimator runs beside a LIM-family controller.
enum class FluxEstimatorKind {
  kVoltageModel,       // eq (15): pure integrator, nominal parameters
  kLowPass,            // eq (15) with a low-pass-corrected integrator (drift-safe)
  kCurrentModelBlend,  // eq (15) corrected towards the current model, eqs 3-4 (drift-safe)
};
const char* flux_estimator_name(FluxEstimatorKind kind);

// The estimator a run chooses (the controller.flux_estimator and flux_crossover keys).
struct EstimatorSettings {
  FluxEstimatorKind kind = FluxEstimatorKind::kVoltageModel;
  double crossover = 300.0;  // [rad/s] of the drift-safe estimators
};

// Where a controller's secondary flux comes from (Fig. 2 uses the estimator of eq 15).
enum class FluxSource { kEstimated, kTrue };

template <typename Scalar>
class BasicFluxEstimator {
 public:
  // `model`: the controller's nominal parameters; `period` [s]: update period; `vdc` [V].
  BasicFluxEstimator(const EstimatorSettings& settings, const LimParameters<double>& model,
                     double period, double vdc);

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
