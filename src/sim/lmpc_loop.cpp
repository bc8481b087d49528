// The linearised MPC in the loop of Fig. 2 (docs/lmpc.md).

#include "lmpc_loop.hpp"

#include <cmath>

#include "enmpc/inverter/space_vector_pwm.hpp"

namespace enmpc::sim {
namespace {

std::unique_ptr<LmpcQpSolver> solver_for(const LmpcParams<double>& p) {
  if (p.solver == LmpcSolver::kActiveSet) return make_active_set_qp_solver(p.max_iterations);
  return make_ipopt_qp_solver(p.max_iterations, p.tolerance);
}

}  // namespace

LmpcLoop::LmpcLoop(const LmpcSettings& settings, const PiecewiseLinearProfile& reference)
    : params_(settings.params),
      model_(LimCoefficients<double>::from(params_.model)),
      reference_(&reference),
      flux_source_(settings.flux_source),
      estimator_(settings.estimator, params_.model, params_.period(), params_.vdc),
      solver_(solver_for(params_)),
      qp_(std::make_unique<LmpcQp<double>>()),
      prediction_(std::make_unique<LmpcPrediction<double>>()),
      solution_(std::make_unique<LmpcQpSolution>()) {}

SwitchingPattern<double> LmpcLoop::step(double t, const LimState<double>& plant, double load) {
  const double Tc = params_.period();
  last_ = {};
  LimState<double> x0 = plant;  // currents and speed measured
  if (flux_source_ == FluxSource::kEstimated) {
    const AlphaBeta<double> flux = estimator_.secondary_flux();
    x0.lambda_alpha = flux.alpha;
    x0.lambda_beta = flux.beta;
  }
  const double w_now = (*reference_)(t);
  if (!x0.is_finite() || !std::isfinite(load) || !std::isfinite(w_now)) {
    ++fault_steps_;
    last_.fault = true;
    has_warm_ = false;
    previous_ = {};
    return SwitchingPattern<double>::hold(kZeroLow, Tc);
  }
  for (int j = 0; j <= params_.prediction_steps; ++j) w_[j] = (*reference_)(t + j * Tc);

  LmpcInstant<double> instant;
  instant.x0 = x0;
  instant.previous = previous_;
  instant.integral_error = integral_error_;
  instant.load = params_.load_knowledge == LmpcLoadKnowledge::kMeasured ? load : 0.0;
  instant.w = w_.data();
  build_lmpc_qp(params_, model_, instant, *qp_, *prediction_);

  // Warm start: the previous moves shifted by one period, the last repeated, slacks zero.
  const int nu = params_.control_horizon;
  std::array<double, kLmpcMaxVariables> start{};
  if (has_warm_) {
    for (int j = 0; j < nu; ++j) {
      const int from = j + 1 < nu ? j + 1 : nu - 1;
      start[2 * j] = warm_[2 * from];
      start[2 * j + 1] = warm_[2 * from + 1];
    }
  }
  const bool warm = params_.warm_start && has_warm_;
  solver_->solve(*qp_, warm ? start.data() : nullptr, nullptr, *solution_);
  last_.iterations = solution_->iterations;
  last_.objective = solution_->objective;

  // A converged answer must also be feasible for the hard rows (the hexagon) within 1e-6.
  bool ok = solution_->converged;
  for (int i = 0; ok && i < qp_->n; ++i) ok = std::isfinite(solution_->z[i]);
  if (ok) ok = qp_->max_violation(solution_->z.data()) <= 1e-6;

  AlphaBeta<double> voltage;
  if (ok) {
    voltage = {solution_->z[0] * params_.vdc, solution_->z[1] * params_.vdc};
    for (int i = 0; i < qp_->n; ++i) warm_[i] = solution_->z[i];
    has_warm_ = true;
  } else {
    // Fallback: the previous voltage, projected into the hexagon (docs/lmpc.md).
    ++solver_failures_;
    last_.solver_failed = true;
    voltage = previous_;
    has_warm_ = false;
  }
  voltage = project_into_hexagon(voltage, params_.vdc);
  last_.voltage = voltage;
  const SpaceVectorPwmResult<double> pwm = space_vector_pwm(voltage, params_.vdc, Tc);
  previous_ = pwm.applied;

  // Eq (14) with ENMPC's saturation at +-integral_limit.
  const double next = integral_error_ + params_.K * (w_now - x0.v);
  if (next == next)
    integral_error_ = std::fmax(-params_.integral_limit, std::fmin(params_.integral_limit, next));
  return pwm.pattern;
}

LoopCounters LmpcLoop::counters() const {
  LoopCounters c;
  c.fault_steps = fault_steps_;
  c.solver_failures = solver_failures_;
  return c;
}

}  // namespace enmpc::sim
