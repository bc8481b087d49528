#pragma once
// The baselines as the simulator drives them: classical DTC and FOC with SVPWM, on any machine
// whose state is the LIM's. Each also runs the run's secondary-flux estimator, for the trace
// only (they control without it).

#include <type_traits>

#include "enmpc/control/dtc.hpp"
#include "enmpc/control/foc.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "flux_estimator.hpp"
#include "loop_controller.hpp"
#include "profiles.hpp"

namespace enmpc::sim {

// `Controller` is Dtc<double> or Foc<double>: both take (current, speed, w) and decide one
// period; they differ only in their period and in what their decision holds.
template <typename Controller, Machine M>
requires std::is_same_v<typename M::State, LimState<double>>
class BaselineLoop final : public BasicLoopController<M, TwoLevelConverter<double>> {
 public:
  // `params` hold the run's vdc; `reference` outlives the loop.
  template <typename Params>
  BaselineLoop(const Params& params, const PiecewiseLinearProfile& reference,
               const EstimatorSettings& estimator)
      : controller_(params),
        period_(period_of(params)),
        reference_(&reference),
        estimator_(estimator, params.model, period_, params.vdc) {}
  double period() const override { return period_; }
  SwitchingPattern<double> step(double t, const LimState<double>& plant, double) override {
    // Both measure currents and speed only; DTC integrates its own primary flux (eq 15).
    return pattern_of(controller_.step({{plant.i_alpha, plant.i_beta}, plant.v, (*reference_)(t)}));
  }
  void observe(const SwitchingPattern<double>& applied, const LimState<double>& plant) override {
    estimator_.update(applied, plant);
  }
  AlphaBeta<double> secondary_flux_estimate() const override { return estimator_.secondary_flux(); }
  LoopCounters counters() const override { return {0, controller_.fault_steps(), 0, 0}; }

 private:
  static double period_of(const DtcParams<double>& p) { return p.Ts; }
  static double period_of(const FocParams<double>& p) { return p.carrier_period(); }
  // DTC decides one switch state held over its period; FOC a PWM pattern.
  SwitchingPattern<double> pattern_of(const DtcDecision<double>& d) const {
    return SwitchingPattern<double>::hold(d.switch_state, period_);
  }
  static SwitchingPattern<double> pattern_of(const FocDecision<double>& d) { return d.pattern; }

  Controller controller_;
  double period_;
  const PiecewiseLinearProfile* reference_;
  FluxEstimator estimator_;
};

}  // namespace enmpc::sim
