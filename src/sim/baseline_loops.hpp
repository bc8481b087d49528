#pragma once
// The baselines as the simulator drives them: classical DTC and FOC with SVPWM. Each also runs
// the scenario's secondary-flux estimator, for the trace only (they control without it).

#include "enmpc/control/dtc.hpp"
#include "enmpc/control/foc.hpp"
#include "flux_estimator.hpp"
#include "loop_controller.hpp"

namespace enmpc::sim {

// `Controller` is Dtc<double> or Foc<double>: both take (current, speed, w) and decide one
// period; they differ only in their period and in what their decision holds (see the .cpp).
template <typename Controller>
class BaselineLoop final : public LoopController {
 public:
  explicit BaselineLoop(const Scenario& scenario);
  double period() const override { return period_; }
  SwitchingPattern<double> step(double t, const LimState<double>& plant, double load) override;
  void observe(const SwitchingPattern<double>& applied, const LimState<double>& plant) override {
    estimator_.update(applied, plant);
  }
  AlphaBeta<double> secondary_flux_estimate() const override { return estimator_.secondary_flux(); }
  LoopCounters counters() const override { return {0, controller_.fault_steps(), 0, 0}; }

 private:
  Controller controller_;
  double period_;
  PiecewiseLinearProfile reference_;
  FluxEstimator estimator_;
};

using DtcLoop = BaselineLoop<Dtc<double>>;
using FocLoop = BaselineLoop<Foc<double>>;

}  // namespace enmpc::sim
