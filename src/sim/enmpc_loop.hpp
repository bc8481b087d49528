#pragma once
// ENMPC (objective 13, Algorithm 1) with its flux estimator, as the simulator drives it, in
// the controller's arithmetic Scalar (double, or float as on a microcontroller) on the
// double plant.

#include "enmpc/control/enmpc.hpp"
#include "flux_estimator.hpp"
#include "loop_controller.hpp"

namespace enmpc::sim {

// Sees what the controller is given at each step, just before it decides (recorded_steps.hpp
// keeps it for replays): its input, its E(k) of eq (14) and u(k-1).
template <typename Scalar>
class EnmpcInputProbe {
 public:
  virtual ~EnmpcInputProbe() = default;
  virtual void before_step(const EnmpcInput<Scalar>& input, Scalar integral_error,
                           SwitchIndex previous) = 0;
};

template <typename Scalar>
class BasicEnmpcLoop final : public LoopController {
 public:
  explicit BasicEnmpcLoop(const Scenario& scenario);
  double period() const override { return period_; }
  SwitchingPattern<double> step(double t, const LimState<double>& plant, double load) override;
  void observe(const SwitchingPattern<double>& applied, const LimState<double>& plant) override;
  AlphaBeta<double> secondary_flux_estimate() const override;
  LoopCounters counters() const override;
  // `probe` (not owned; nullptr for none) sees every step's input.
  void set_probe(EnmpcInputProbe<Scalar>* probe) { probe_ = probe; }

 private:
  LimEnmpc<Scalar> controller_;
  double period_;  // Ts [s] as the scenario gives it (the plant's clock stays double)
  PiecewiseLinearProfile reference_;
  FluxSource flux_source_;
  BasicFluxEstimator<Scalar> estimator_;
  EnmpcInputProbe<Scalar>* probe_ = nullptr;
};

using EnmpcLoop = BasicEnmpcLoop<double>;

extern template class BasicEnmpcLoop<double>;
extern template class BasicEnmpcLoop<float>;

}  // namespace enmpc::sim
