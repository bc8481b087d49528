#pragma once
// The linearised continuous-set MPC ("MPC of [10]", docs/lmpc.md) as the simulator drives it:
// flux estimator, QP built around the measured state and last voltage, a QP solver, the
// fallback when it fails, and the optimal voltage through SVPWM.

#include <memory>
#include <vector>

#include "enmpc/control/lmpc_qp.hpp"
#include "flux_estimator.hpp"
#include "lmpc_solver.hpp"
#include "loop_controller.hpp"
#include "profiles.hpp"
#include "scenario.hpp"

namespace enmpc::sim {

// What one decision did (for tests and the bench).
struct LmpcStepInfo {
  AlphaBeta<double> voltage{};  // V* given to the modulator [V]
  bool solver_failed = false;   // the fallback voltage was used
  bool fault = false;           // unusable input: 000 over the period
  int iterations = 0;
  double objective = 0;
};

// What the LMPC's run resolves (controllers/lmpc.cpp): its parameters, with the run's vdc and
// limits, and where its flux comes from.
struct LmpcSettings {
  LmpcParams<double> params;
  FluxSource flux_source = FluxSource::kEstimated;
  EstimatorSettings estimator;
};

// The resolved settings of a run's LMPC (a run whose controller is LMPC).
LmpcSettings lmpc_settings(const Scenario& scenario);

class LmpcLoop final : public LoopController {
 public:
  // `reference` outlives the loop.
  LmpcLoop(const LmpcSettings& settings, const PiecewiseLinearProfile& reference);
  double period() const override { return params_.period(); }
  SwitchingPattern<double> step(double t, const LimState<double>& plant, double load) override;
  void observe(const SwitchingPattern<double>& applied, const LimState<double>& plant) override {
    estimator_.update(applied, plant);
  }
  AlphaBeta<double> secondary_flux_estimate() const override { return estimator_.secondary_flux(); }
  LoopCounters counters() const override;

  const LmpcParams<double>& params() const { return params_; }
  const LmpcStepInfo& last_step() const { return last_; }
  // The QP of the last decision (valid after a step that was not a fault).
  const LmpcQp<double>& last_qp() const { return *qp_; }

 private:
  LmpcParams<double> params_;
  LimCoefficients<double> model_;
  const PiecewiseLinearProfile* reference_;
  FluxSource flux_source_;
  FluxEstimator estimator_;
  std::unique_ptr<LmpcQpSolver> solver_;
  std::unique_ptr<LmpcQp<double>> qp_;
  std::unique_ptr<LmpcPrediction<double>> prediction_;
  std::unique_ptr<LmpcQpSolution> solution_;
  std::array<double, kLmpcMaxVariables> warm_{};
  bool has_warm_ = false;
  AlphaBeta<double> previous_{};  // voltage applied over the last period [V]
  double integral_error_ = 0;     // E(k), eq (14)
  std::array<double, kLmpcMaxPredictionSteps + 1> w_{};
  LmpcStepInfo last_{};
  long solver_failures_ = 0;
  long fault_steps_ = 0;
};

}  // namespace enmpc::sim
