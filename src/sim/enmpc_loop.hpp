#pragma once
// ENMPC (objective 13, Algorithm 1) with its flux estimator, as the simulator drives it.

#include "enmpc/control/enmpc.hpp"
#include "flux_estimator.hpp"
#include "loop_controller.hpp"

namespace enmpc::sim {

class EnmpcLoop final : public LoopController {
 public:
  explicit EnmpcLoop(const Scenario& scenario);
  double period() const override { return controller_.params().Ts; }
  SwitchingPattern<double> step(double t, const LimState<double>& plant, double load) override;
  void observe(const SwitchingPattern<double>& applied, const LimState<double>& plant) override;
  AlphaBeta<double> secondary_flux_estimate() const override { return estimator_.secondary_flux(); }
  LoopCounters counters() const override;

 private:
  Enmpc<double> controller_;
  PiecewiseLinearProfile reference_;
  FluxSource flux_source_;
  FluxEstimator estimator_;
  std::uint64_t nodes_ = 0;
};

}  // namespace enmpc::sim
