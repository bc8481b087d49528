#pragma once
// What a loop adapter knows of the machine's flux. On a machine whose state is the LIM's: the
// run's secondary-flux estimator (flux_estimator.hpp: eq 15 or a drift-safe variant), fed with
// the converter's mean voltage over each applied period and the measured currents, in the
// controller's arithmetic; its estimate replaces the flux of the controller's measurement
// unless the run gives the controller the plant's true flux. On any other machine (the PMSM,
// whose controllers measure the rotor angle): the machine's own flux of the true state, for the
// trace only; no estimator runs.

#include <optional>
#include <type_traits>

#include "enmpc/inverter/converter.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "enmpc/model/machine.hpp"
#include "flux_estimator.hpp"

namespace enmpc::sim {

template <Machine M, Converter C, typename Scalar = double>
class FluxObserver {
  static constexpr bool kEstimates = std::is_same_v<typename M::State, LimState<double>>;

 public:
  // A machine with the LIM's state: the estimator of `settings` on the controller's `model`,
  // updated every `period` [s], with dc link `vdc` [V].
  FluxObserver(const C& converter, const EstimatorSettings& settings,
               const LimParameters<double>& model, double period, double vdc, FluxSource source)
  requires(kEstimates)
      : converter_(converter), source_(source), estimator_(std::in_place, settings, model, period, vdc) {}
  // Any other machine: `plant` gives the flux of the true state.
  FluxObserver(const C& converter, const M& plant)
  requires(!kEstimates)
      : converter_(converter), plant_(plant) {}

  // The controller's measurement with the estimate in place of the flux, where it asks for it.
  template <class Measured>
  void substitute(Measured& measured) const {
    if constexpr (kEstimates) {
      if (source_ == FluxSource::kEstimated) {
        const AlphaBeta<Scalar> flux = estimator_->secondary_flux();
        measured.lambda_alpha = static_cast<decltype(measured.lambda_alpha)>(flux.alpha);
        measured.lambda_beta = static_cast<decltype(measured.lambda_beta)>(flux.beta);
      }
    }
  }

  // The plant was driven by `applied`, with the converter in `state` at the period's start, and
  // is now in `plant`.
  void observe(const SwitchingPattern<double>& applied, const typename C::State& state,
               const typename M::State& plant) {
    if constexpr (kEstimates) {
      if constexpr (std::is_same_v<C, TwoLevelConverter<double>>) {
        estimator_->update(applied, plant);  // the pattern's mean voltage (eq 9 is linear in u)
      } else {
        // The mean voltage the converter applied, at the neutral point sensed at the period's
        // start.
        AlphaBeta<double> mean{};
        const double total = applied.period();
        for (int i = 0; i < applied.count; ++i) {
          const AlphaBeta<double> v = converter_.voltage(applied.segments[i].state, state);
          mean.alpha += v.alpha * applied.segments[i].duration / total;
          mean.beta += v.beta * applied.segments[i].duration / total;
        }
        estimator_->update(mean, plant);
      }
    } else {
      flux_ = plant_->flux(plant);
    }
  }

  // The estimate (or the true flux) at the present instant [Wb], for the trace.
  AlphaBeta<double> flux() const {
    if constexpr (kEstimates) {
      const AlphaBeta<Scalar> flux = estimator_->secondary_flux();
      return {double(flux.alpha), double(flux.beta)};
    } else {
      return flux_;
    }
  }

 private:
  C converter_;
  FluxSource source_ = FluxSource::kTrue;
  std::optional<BasicFluxEstimator<Scalar>> estimator_;
  std::optional<M> plant_;
  AlphaBeta<double> flux_{};
};

}  // namespace enmpc::sim
