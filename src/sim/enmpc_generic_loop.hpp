#pragma once
// ENMPC by the generic exact search (control/generic_enmpc.hpp) as the simulator drives it, on
// any machine x converter: it senses the converter's own state (a neutral point) and, on a
// machine whose state is the LIM's, runs the run's flux estimator fed with the converter's mean
// voltage; on another machine (the PMSM) the trace's flux-estimate columns are the machine's
// flux of the true state (no estimator runs: nothing uses one).

#include <optional>
#include <type_traits>

#include "enmpc/control/generic_enmpc.hpp"
#include "enmpc_loop.hpp"
#include "plugins/generic_search_period.hpp"

namespace enmpc::sim {

// `Model` is the machine the controller predicts with: M itself, or the plain LIM on a machine
// whose state is the LIM's (the end effects, the induction machine).
template <Machine M, Converter C, Machine Model = M>
requires std::is_same_v<typename M::State, typename Model::State>
class GenericEnmpcLoop final : public BasicLoopController<M, C> {
  static constexpr bool kEstimates = std::is_same_v<typename M::State, LimState<double>>;

 public:
  // `model`: the nominal machine the controller predicts with; `plant`: what the drive's
  // sensors see of the plant's state; `reference` outlives the loop.
  GenericEnmpcLoop(const EnmpcSettings& s, const Model& model, const M& plant, const C& converter,
                   const PiecewiseLinearProfile& reference)
      : plant_(plant),
        converter_(converter),
        period_(s.params.Ts),
        reference_(&reference),
        flux_source_(s.flux_source) {
    if constexpr (kEstimates)
      estimator_.emplace(s.estimator, s.params.model, s.params.Ts, s.params.vdc);
    search_.search().configure(s.params, model, converter,
                               HasNeutralPoint<C> ? s.neutral_point_weight : 0.0,
                               s.params.current_weight);
  }
  double period() const override { return period_; }
  void sense_converter(const typename C::State& state) override { state_ = state; }
  SwitchingPattern<double> step(double t, const typename M::State& x, double load) override {
    GenericEnmpcInput<Model, C> input;
    input.measured = x;
    if constexpr (kEstimates) {
      if (flux_source_ == FluxSource::kEstimated) {
        const AlphaBeta<double> flux = estimator_->secondary_flux();
        input.measured.lambda_alpha = flux.alpha;
        input.measured.lambda_beta = flux.beta;
      }
    } else {
      flux_ = plant_.flux(x);
    }
    input.converter = state_;
    input.load = load;
    return search_.decide(input, *reference_, t, period_);
  }
  void observe(const SwitchingPattern<double>& applied, const typename M::State& x) override {
    if constexpr (kEstimates) {
      // The mean voltage the converter applied, at the neutral point sensed at the period's
      // start.
      AlphaBeta<double> mean{};
      const double total = applied.period();
      for (int i = 0; i < applied.count; ++i) {
        const AlphaBeta<double> v = converter_.voltage(applied.segments[i].state, state_);
        mean.alpha += v.alpha * applied.segments[i].duration / total;
        mean.beta += v.beta * applied.segments[i].duration / total;
      }
      estimator_->update(mean, x);
    } else {
      flux_ = plant_.flux(x);
    }
  }
  AlphaBeta<double> secondary_flux_estimate() const override {
    if constexpr (kEstimates) {
      return estimator_->secondary_flux();
    } else {
      return flux_;
    }
  }
  LoopCounters counters() const override { return search_.counters(); }

 private:
  M plant_;
  C converter_;
  GenericSearchPeriod<Model, C> search_;
  double period_;
  const PiecewiseLinearProfile* reference_;
  FluxSource flux_source_;
  std::optional<FluxEstimator> estimator_;
  typename C::State state_{};
  AlphaBeta<double> flux_{};
};

}  // namespace enmpc::sim
