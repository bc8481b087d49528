#pragma once
// The baselines as the simulator drives them: classical DTC and FOC with SVPWM. Each also runs
// the scenario's secondary-flux estimator, for the trace only (they control without it).

#include "enmpc/control/dtc.hpp"
#include "enmpc/control/foc.hpp"
#include "flux_estimator.hpp"
#include "loop_controller.hpp"

namespace enmpc::sim {

class DtcLoop final : public LoopController {
 public:
  explicit DtcLoop(const Scenario& scenario);
  double period() const override { return controller_.params().Ts; }
  SwitchingPattern<double> step(double t, const LimState<double>& plant, double load) override;
  void observe(const SwitchingPattern<double>& applied, const LimState<double>& plant) override {
    estimator_.update(applied, plant);
  }
  AlphaBeta<double> secondary_flux_estimate() const override { return estimator_.secondary_flux(); }
  LoopCounters counters() const override { return {0, controller_.fault_steps(), 0}; }

 private:
  Dtc<double> controller_;
  PiecewiseLinearProfile reference_;
  FluxEstimator estimator_;
};

class FocLoop final : public LoopController {
 public:
  explicit FocLoop(const Scenario& scenario);
  double period() const override { return controller_.params().carrier_period(); }
  SwitchingPattern<double> step(double t, const LimState<double>& plant, double load) override;
  void observe(const SwitchingPattern<double>& applied, const LimState<double>& plant) override {
    estimator_.update(applied, plant);
  }
  AlphaBeta<double> secondary_flux_estimate() const override { return estimator_.secondary_flux(); }
  LoopCounters counters() const override { return {0, controller_.fault_steps(), 0}; }

 private:
  Foc<double> controller_;
  PiecewiseLinearProfile reference_;
  FluxEstimator estimator_;
};

}  // namespace enmpc::sim
