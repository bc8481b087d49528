#pragma once
/// @file
/// Settings of the enumerative nonlinear MPC (objective 13, Algorithm 1, Section IV-A).

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

#include "enmpc/error.hpp"

#include "enmpc/model/lim_parameters.hpp"

namespace enmpc {

/// Largest control horizon Nu accepted. The search visits up to 8^Nu input sequences;
/// 8^6 = 262,144 sequences is already ~10 ms of worst-case exhaustive work per step,
/// a hundred sampling periods, so larger horizons have no real-time use.
inline constexpr int kMaxControlHorizon = 6;
/// Largest number of prediction steps N in a schedule.
inline constexpr int kMaxPredictionSteps = 16;
/// Largest length of one prediction step, in sampling periods.
inline constexpr int kMaxStepMultiple = 100;

/// How the integrated error E-hat is carried over a prediction step of n*Ts (the paper is
/// silent for its 4Ts steps).
enum class IntegralPrediction : std::uint8_t {
  kScaledByStepLength,  ///< E += n*K*(w - v): E-hat keeps integrating at the Ts rate (default)
  kPerStep,             ///< E += K*(w - v) once per prediction step, whatever its length
  kFrozen,              ///< E-hat(k+j) = E(k+1) over the whole horizon
};

/// What the predictor knows of the load force F_L (Fig. 2 feeds the controller no load).
enum class LoadKnowledge : std::uint8_t {
  kNone,      ///< predicts with F_L = 0; the integral term (eq 14) absorbs the load (default)
  kMeasured,  ///< predicts with the F_L passed in the controller input
};

/// Which objective the controller minimises (docs/controller.md, docs/TRADEOFF.md).
enum class CostFormulation : std::uint8_t {
  /// Objective (13) as printed: Q e^2 + Pi E-hat^2 per predicted instant plus P_j T_j, with
  /// the load absorbed by the integrated error of eq (14) (what `enmpc reproduce` uses).
  kPaper,
  /// Q e^2 per predicted instant plus P_j T_j; after the control horizon the inverter is
  /// predicted to rest in a zero vector (the cheapest continuation, not the held input);
  /// a cost-to-go at k+N: Q_T (e + T_c (dv/dt - dw/dt))^2 for the speed and Q_lambda
  /// (|lambda + T_lambda dlambda/dt| - lambda*)^2 for the secondary flux; the load force is
  /// estimated from the measured speed (a disturbance observer) and a slow integral of the
  /// measured speed error shifts the reference (offset-free), instead of E-hat in the cost
  /// (Pi and K are not used). The switching/tracking trade-off of docs/TRADEOFF.md.
  kTradeoff,
};

/// Everything the ENMPC controller needs. Defaults are the paper's (Section IV-A).
template <typename Scalar>
struct EnmpcParams {
  LimParameters<Scalar> model{};  ///< the controller's (nominal) motor model, Table 2
  Scalar vdc = Scalar(400);       ///< DC-link voltage [V]; the paper gives none (docs/model.md)
  Scalar Ts = Scalar(100e-6);     ///< sampling period [s] (Section IV-A)
  int control_horizon = 1;        ///< Nu [-]; inputs are held after step Nu-1 (Section IV-A)
  /// Lengths of the prediction steps in sampling periods; the paper's multi-rate choice is
  /// Ts, Ts, 4Ts, 4Ts = 10 Ts covered by N = 4 steps (Section IV-A).
  std::array<std::uint8_t, kMaxPredictionSteps> step_multiples{1, 1, 4, 4};
  int prediction_steps = 4;  ///< N, the number of entries of step_multiples in use [-]
  Scalar Q = Scalar(1e6);    ///< speed-error weight [1/(m/s)^2] (objective 13)
  Scalar Pi = Scalar(500);   ///< integrated-error weight [-] (objective 13)
  Scalar K = Scalar(150);    ///< integral gain [1/(m/s)] per period (eq 14)
  /// Switching weights P_0..P_{Nu-1} (objective 13); the paper uses Pj = 1.
  std::array<Scalar, kMaxControlHorizon> P{1, 1, 1, 1, 1, 1};
  /// |E| beyond which eq (14) stops integrating (Section III); the paper gives no value.
  Scalar integral_limit = Scalar(1000);
  Scalar flux_max = Scalar(0.45);   ///< secondary-flux limit [Wb] (Section II-C)
  Scalar current_max = Scalar(50);  ///< primary-current limit [A] (Section II-C)
  IntegralPrediction integral_prediction = IntegralPrediction::kScaledByStepLength;
  LoadKnowledge load_knowledge = LoadKnowledge::kNone;
  bool reference_preview = true;  ///< use w(k+j) at each predicted instant, else hold w(k)
  /// 0: the decision is applied at once (the paper's simulation); 1: it is applied one
  /// period later and the controller first predicts over the period still running.
  int computation_delay = 0;
  /// Anytime mode: at most this many prediction steps per decision; when it runs out the best
  /// sequence found so far is applied and EnmpcDecision::budget_exhausted is set. Empty (the
  /// default) = no budget, the exact optimum every step.
  std::optional<std::uint32_t> node_budget{};
  /// The objective; the paper's by default, here and in the simulator (docs/controller.md says
  /// why). The settings below are used by kTradeoff only, current_weight by both.
  CostFormulation formulation = CostFormulation::kPaper;
  /// Q_lambda: weight of the terminal secondary-flux magnitude error [1/Wb^2].
  Scalar flux_weight = Scalar(1e6);
  Scalar flux_reference = Scalar(0.3);  ///< lambda*: secondary-flux magnitude to hold [Wb]
  /// T_lambda: time over which the terminal flux is extrapolated along eqs (3-4) [s]; 0 (the
  /// default) weighs |lambda(k+N)| itself.
  Scalar flux_time = Scalar(0);
  /// Q_T / Q: weight of the terminal (cost-to-go) speed error relative to Q [-]; off by
  /// default (docs/TRADEOFF.md: measured, it did not help).
  Scalar terminal_weight = Scalar(0);
  /// T_c: time over which the end-of-horizon speed error is extrapolated with the predicted
  /// acceleration, e(k+N) + T_c (dv/dt - dw/dt) [s].
  Scalar cost_to_go_time = Scalar(0);
  /// Time constant of the load-force observer F_L-hat += M (v-hat(k) - v(k)) / T_o [s].
  Scalar load_observer_time = Scalar(2e-3);
  /// T_i of the reference shift s += Ts (w(k) - v(k)) / T_i that removes a steady offset [s];
  /// 0 switches it off.
  Scalar offset_time = Scalar(50e-3);
  /// Q_i: weight of the squared primary-current magnitude |i_s(k+j)|^2 at every predicted
  /// instant j = 1..N [1/A^2], a copper-loss term (Rs |i_s|^2 is the primary copper loss);
  /// both objectives; 0 (the default) leaves objective (13) and the trade-off cost as printed.
  Scalar current_weight = Scalar(0);

  constexpr bool tradeoff() const { return formulation == CostFormulation::kTradeoff; }
  /// Prediction steps the objective covers: N of the schedule, or Nu (trade-off).
  constexpr int predicted_steps() const { return prediction_steps; }

  /// Total prediction interval in sampling periods (10 for the paper's schedule).
  constexpr int horizon_periods() const {
    int total = 0;
    for (int j = 0; j < prediction_steps; ++j) total += step_multiples[j];
    return total;
  }

  Error validate() const {
    const auto finite_nonneg = [](Scalar x) { return std::isfinite(x) && x >= 0; };
    const auto finite_pos = [](Scalar x) { return std::isfinite(x) && x > 0; };
    if (model.validate() != Error::kNone) return Error::kEnmpcModel;
    if (!finite_pos(vdc)) return Error::kEnmpcNonPositiveVdc;
    if (!finite_pos(Ts)) return Error::kEnmpcNonPositiveTs;
    if (control_horizon < 1 || control_horizon > kMaxControlHorizon)
      return Error::kEnmpcControlHorizonRange;
    if (prediction_steps < control_horizon || prediction_steps > kMaxPredictionSteps)
      return Error::kEnmpcPredictionStepsRange;
    for (int j = 0; j < prediction_steps; ++j)
      if (step_multiples[j] < 1 || step_multiples[j] > kMaxStepMultiple)
        return Error::kEnmpcStepMultipleRange;
    if (!finite_nonneg(Q) || !finite_nonneg(Pi) || !finite_nonneg(K))
      return Error::kEnmpcNegativeWeight;
    for (int j = 0; j < control_horizon; ++j)
      if (!finite_nonneg(P[j])) return Error::kEnmpcNegativeWeight;
    if (!finite_pos(flux_max) || !finite_pos(current_max)) return Error::kEnmpcNonPositiveLimit;
    if (!finite_pos(integral_limit)) return Error::kEnmpcNonPositiveIntegralLimit;
    if (computation_delay < 0 || computation_delay > 1) return Error::kEnmpcDelayRange;
    if (!finite_nonneg(terminal_weight) || !finite_nonneg(cost_to_go_time) ||
        !finite_nonneg(flux_weight) || !finite_nonneg(flux_reference) ||
        !finite_nonneg(flux_time) || !finite_nonneg(offset_time) || !finite_pos(load_observer_time))
      return Error::kEnmpcTradeoffSetting;
    if (!finite_nonneg(current_weight)) return Error::kEnmpcCurrentWeight;
    return Error::kNone;
  }
};

/// Sampling period at which the trade-off formulation's default schedule was measured [s]
/// (docs/TRADEOFF.md): its coarse steps keep the time they cover there.
inline constexpr double kScheduleReferencePeriod = 100e-6;

/// round(periods x kScheduleReferencePeriod / Ts) clamped to 1..kMaxStepMultiple: a coarse
/// step of the trade-off schedule at another Ts; `periods` itself for an unusable Ts.
template <typename Scalar>
constexpr std::uint8_t coarse_step_multiple(int periods, Scalar Ts) {
  const double ts = static_cast<double>(Ts);
  if (!(ts > 0) || !(ts < 1)) return static_cast<std::uint8_t>(periods);  // NaN, <= 0, huge
  const double scaled = periods * kScheduleReferencePeriod / ts;
  if (!(scaled < kMaxStepMultiple)) return static_cast<std::uint8_t>(kMaxStepMultiple);
  const int rounded = static_cast<int>(scaled + 0.5);  // scaled > 0: round half up
  return static_cast<std::uint8_t>(rounded < 1 ? 1 : rounded);
}

/// The default prediction schedule for a control horizon: the paper's (Ts, Ts, 4Ts, 4Ts) for
/// Nu <= 2, and Nu steps of Ts followed by two steps of 4Ts for Nu > 2, counted in periods
/// whatever Ts (objective 13 as printed, what `enmpc reproduce` runs). The trade-off
/// formulation adds a step of 8Ts (1.8 ms for Nu <= 2 at Ts = 100 us, about the primary
/// current time constant, so the zero-vector tail shows how a pulse's force decays;
/// docs/TRADEOFF.md) and keeps its coarse steps' time at any Ts: round(4 x 100 us / Ts) and
/// round(8 x 100 us / Ts) periods, clamped to 1..kMaxStepMultiple; the fine steps stay 1 Ts.
/// At Ts = 100 us both formulations get exactly the schedules above.
template <typename Scalar>
constexpr void set_default_schedule(EnmpcParams<Scalar>& p) {
  p.step_multiples = {};
  const int fine_steps = p.control_horizon <= 2 ? 2 : p.control_horizon;
  const std::uint8_t coarse = p.tradeoff() ? coarse_step_multiple(4, p.Ts) : 4;
  int j = 0;
  for (; j < fine_steps && j < kMaxPredictionSteps; ++j) p.step_multiples[j] = 1;
  for (int step = 0; step < 2 && j < kMaxPredictionSteps; ++step, ++j) p.step_multiples[j] = coarse;
  if (p.tradeoff() && j < kMaxPredictionSteps)
    p.step_multiples[j++] = coarse_step_multiple(8, p.Ts);
  p.prediction_steps = j;
}

/// Whether p's schedule is the default one for its horizon, formulation and Ts (and not one
/// given by the user): a changed Ts then moves the schedule with it (src/sim/settings.cpp).
template <typename Scalar>
constexpr bool has_default_schedule(const EnmpcParams<Scalar>& p) {
  EnmpcParams<Scalar> d = p;
  set_default_schedule(d);
  if (d.prediction_steps != p.prediction_steps) return false;
  for (int j = 0; j < p.prediction_steps; ++j)
    if (d.step_multiples[j] != p.step_multiples[j]) return false;
  return true;
}

/// The trade-off formulation with its default schedule (`--formulation tradeoff`).
template <typename Scalar>
constexpr EnmpcParams<Scalar> tradeoff_params() {
  EnmpcParams<Scalar> p;
  p.formulation = CostFormulation::kTradeoff;
  set_default_schedule(p);
  return p;
}

}  // namespace enmpc
