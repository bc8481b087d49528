#pragma once
/// @file
/// Settings of the enumerative nonlinear MPC (objective 13, Algorithm 1, Section IV-A).

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <variant>

#include "enmpc/control/loss_minimising_flux.hpp"
#include "enmpc/error.hpp"

namespace enmpc {

/// Largest control horizon Nu accepted. The search visits up to 8^Nu input sequences;
/// 8^6 = 262,144 sequences is already ~10 ms of worst-case exhaustive work per step,
/// a hundred sampling periods, so larger horizons have no real-time use.
inline constexpr int kMaxControlHorizon = 6;
/// Largest number of prediction steps N in a schedule.
inline constexpr int kMaxPredictionSteps = 16;
/// Largest length of one prediction step, in sampling periods.
inline constexpr int kMaxStepMultiple = 100;

/// What the predictor knows of the load force F_L (Fig. 2 feeds the controller no load).
enum class LoadKnowledge : std::uint8_t {
  kNone,      ///< predicts with F_L = 0; the integral term (eq 14) absorbs the load (default)
  kMeasured,  ///< predicts with the F_L passed in the controller input
};

/// Which objective the controller minimises (docs/controller.md, studies/tradeoff/README.md): the
/// names of the alternatives of EnmpcObjective.
enum class CostFormulation : std::uint8_t {
  kPaper,     ///< PaperObjective
  kTradeoff,  ///< TradeoffObjective
};

/// Q_lambda of the terminal flux term with the loss-minimising flux reference [1/Wb^2]: at the
/// trade-off formulation's 1e6 the term does not hold lambda_r* at 2 m/s, 350 N (objective 13:
/// 0.168 -> 0.171 Wb; trade-off: 0.049 -> 0.040 Wb at 1.5 x the copper loss); at 1e8 it holds
/// 0.127 and 0.114 Wb at 76 % and 26 % of their fixed-flux copper loss (docs/controller.md).
inline constexpr double kLossMinimisingFluxWeight = 1e8;

/// Objective (13) as printed: Q e^2 + Pi E-hat^2 per predicted instant plus P_j T_j, with the
/// load absorbed by the integrated error of eq (14); the input is held after the control
/// horizon. E-hat is carried over a prediction step of m_j Ts as E += m_j K (w - v), integrating
/// at the Ts rate of eq (14) (the paper is silent for its 4Ts steps). What `enmpc reproduce`
/// runs and the default.
template <typename Scalar>
struct PaperObjective {
  Scalar Pi = Scalar(500);  ///< integrated-error weight [-] (objective 13)
  Scalar K = Scalar(150);   ///< integral gain [1/(m/s)] per period (eq 14)
  /// |E| beyond which eq (14) stops integrating (Section III); the paper gives no value.
  Scalar integral_limit = Scalar(1000);
  /// Q_lambda of the terminal flux term Q_lambda (|lambda(k+N)| - lambda_r*)^2 [1/Wb^2], added
  /// to objective (13) only with FluxReferenceRule::kLossMinimising (objective 13 as printed
  /// has no flux reference: the flux is free within its limit).
  Scalar flux_weight = Scalar(kLossMinimisingFluxWeight);
};

/// The switching/tracking trade-off of studies/tradeoff/README.md: Q e^2 per predicted instant plus
/// P_j T_j; after the control horizon the inverter is predicted to rest in a zero vector (the
/// cheapest continuation, not the held input); a terminal flux term
/// Q_lambda (|lambda(k+N)| - lambda*)^2; the load force estimated from the measured speed (a
/// disturbance observer) and a slow integral of the measured speed error shifting the
/// reference (offset-free), instead of E-hat in the cost.
template <typename Scalar>
struct TradeoffObjective {
  /// Q_lambda: weight of the terminal secondary-flux magnitude error [1/Wb^2].
  Scalar flux_weight = Scalar(1e6);
  Scalar flux_reference = Scalar(0.3);  ///< lambda*: secondary-flux magnitude to hold [Wb]
  /// T_o of the load-force observer F_L-hat += M (v-hat(k) - v(k)) / T_o [s].
  Scalar load_observer_time = Scalar(2e-3);
  /// T_i of the reference shift s += Ts (w(k) - v(k)) / T_i that removes a steady offset [s];
  /// 0 switches it off.
  Scalar offset_time = Scalar(50e-3);
};

/// The objective and the settings whose meaning depends on it, one alternative per objective.
template <typename Scalar>
using EnmpcObjective = std::variant<PaperObjective<Scalar>, TradeoffObjective<Scalar>>;

/// The ENMPC controller's settings: those of both objectives, then `objective` with the settings
/// of one. Defaults are the paper's (Section IV-A). The prediction model and the dc link are not
/// settings: the machine and the converter carry their own parameters (Enmpc::configure).
template <typename Scalar>
struct EnmpcParams {
  Scalar Ts = Scalar(100e-6);  ///< sampling period [s] (Section IV-A)
  int control_horizon = 1;     ///< Nu [-]; inputs are held after step Nu-1 (Section IV-A)
  /// Lengths of the prediction steps in sampling periods; the paper's multi-rate choice is
  /// Ts, Ts, 4Ts, 4Ts = 10 Ts covered by N = 4 steps (Section IV-A).
  std::array<std::uint8_t, kMaxPredictionSteps> step_multiples{1, 1, 4, 4};
  int prediction_steps = 4;  ///< N, the number of entries of step_multiples in use [-]
  Scalar Q = Scalar(1e6);    ///< speed-error weight [1/(m/s)^2] (objective 13)
  /// Switching weights P_0..P_{Nu-1} (objective 13); the paper uses Pj = 1.
  std::array<Scalar, kMaxControlHorizon> P{1, 1, 1, 1, 1, 1};
  Scalar flux_max = Scalar(0.45);   ///< secondary-flux limit [Wb] (Section II-C)
  Scalar current_max = Scalar(50);  ///< primary-current limit [A] (Section II-C)
  LoadKnowledge load_knowledge = LoadKnowledge::kNone;
  bool reference_preview = true;  ///< use w(k+j) at each predicted instant, else hold w(k)
  /// 0: the decision is applied at once (the paper's simulation); 1: it is applied one
  /// period later and the controller first predicts over the period still running.
  int computation_delay = 0;
  /// Anytime mode: at most this many prediction steps per decision; when it runs out the best
  /// sequence found so far is applied and EnmpcDecision::budget_exhausted is set. Empty (the
  /// default) = no budget, the exact optimum every step.
  std::optional<std::uint32_t> node_budget{};
  /// Q_i: weight of the squared primary-current magnitude |i_s(k+j)|^2 at every predicted
  /// instant j = 1..N [1/A^2], a copper-loss term (Rs |i_s|^2 is the primary copper loss);
  /// both objectives; 0 (the default) leaves objective (13) and the trade-off cost as printed.
  Scalar current_weight = Scalar(0);
  /// Q_np: weight of the squared neutral-point voltage v_np(k+j)^2 at every predicted instant
  /// [1/V^2] on a converter with a neutral point (npc3); ignored without one.
  Scalar neutral_point_weight = Scalar(0);
  /// The objective with its own settings; the paper's by default, here and in the simulator
  /// (docs/controller.md says why).
  EnmpcObjective<Scalar> objective{};
  /// kFixed (default): the trade-off formulation holds TradeoffObjective::flux_reference and
  /// objective (13) has no flux term, as printed. kLossMinimising: the terminal flux term of
  /// either objective aims at lambda_r*(F) of loss_minimising_flux.hpp, F the thrust of eq (6)
  /// at the measured current and the flux the controller is given; the LIM family on the
  /// two-level inverter (the fast search) only.
  FluxReferenceRule flux_reference_rule = FluxReferenceRule::kFixed;
  LossMinimisingFluxParams<Scalar> loss_minimising_flux{};  ///< read with kLossMinimising

  constexpr bool loss_minimising() const {
    return flux_reference_rule == FluxReferenceRule::kLossMinimising;
  }
  /// Q_lambda of the terminal flux term, 0 where the objective has none.
  constexpr Scalar terminal_flux_weight() const {
    if (const auto* o = std::get_if<TradeoffObjective<Scalar>>(&objective)) return o->flux_weight;
    const auto* paper = std::get_if<PaperObjective<Scalar>>(&objective);
    return paper && loss_minimising() ? paper->flux_weight : Scalar(0);
  }

  constexpr bool tradeoff() const {
    return std::holds_alternative<TradeoffObjective<Scalar>>(objective);
  }
  constexpr CostFormulation formulation() const {
    return tradeoff() ? CostFormulation::kTradeoff : CostFormulation::kPaper;
  }
  /// The settings of objective (13), or nullptr with the trade-off formulation.
  constexpr const PaperObjective<Scalar>* paper_objective() const {
    return std::get_if<PaperObjective<Scalar>>(&objective);
  }
  constexpr PaperObjective<Scalar>* paper_objective() {
    return std::get_if<PaperObjective<Scalar>>(&objective);
  }
  /// The settings of the trade-off formulation, or nullptr with objective (13).
  constexpr const TradeoffObjective<Scalar>* tradeoff_objective() const {
    return std::get_if<TradeoffObjective<Scalar>>(&objective);
  }
  constexpr TradeoffObjective<Scalar>* tradeoff_objective() {
    return std::get_if<TradeoffObjective<Scalar>>(&objective);
  }
  /// Pi, K and the |E| limit of eq (14): objective (13)'s, 0 with the trade-off formulation,
  /// whose cost has no E-hat (E stays 0).
  constexpr Scalar integral_weight() const {
    return paper_objective() ? paper_objective()->Pi : Scalar(0);
  }
  constexpr Scalar integral_gain() const {
    return paper_objective() ? paper_objective()->K : Scalar(0);
  }
  constexpr Scalar integral_limit() const {
    return paper_objective() ? paper_objective()->integral_limit : Scalar(0);
  }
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
    if (!finite_pos(Ts)) return Error::kEnmpcNonPositiveTs;
    if (control_horizon < 1 || control_horizon > kMaxControlHorizon)
      return Error::kEnmpcControlHorizonRange;
    if (prediction_steps < control_horizon || prediction_steps > kMaxPredictionSteps)
      return Error::kEnmpcPredictionStepsRange;
    for (int j = 0; j < prediction_steps; ++j)
      if (step_multiples[j] < 1 || step_multiples[j] > kMaxStepMultiple)
        return Error::kEnmpcStepMultipleRange;
    const PaperObjective<Scalar>* paper = paper_objective();
    if (!finite_nonneg(Q) || (paper && (!finite_nonneg(paper->Pi) || !finite_nonneg(paper->K))))
      return Error::kEnmpcNegativeWeight;
    for (int j = 0; j < control_horizon; ++j)
      if (!finite_nonneg(P[j])) return Error::kEnmpcNegativeWeight;
    if (!finite_pos(flux_max) || !finite_pos(current_max)) return Error::kEnmpcNonPositiveLimit;
    if (paper && !finite_pos(paper->integral_limit)) return Error::kEnmpcNonPositiveIntegralLimit;
    if (computation_delay < 0 || computation_delay > 1) return Error::kEnmpcDelayRange;
    if (const TradeoffObjective<Scalar>* o = tradeoff_objective())
      if (!finite_nonneg(o->flux_weight) || !finite_nonneg(o->flux_reference) ||
          !finite_nonneg(o->offset_time) || !finite_pos(o->load_observer_time))
        return Error::kEnmpcTradeoffSetting;
    if (paper && !finite_nonneg(paper->flux_weight)) return Error::kEnmpcNegativeWeight;
    if (loss_minimising())
      if (const Error e = loss_minimising_flux.validate(); e != Error::kNone) return e;
    if (!finite_nonneg(current_weight)) return Error::kEnmpcCurrentWeight;
    if (!finite_nonneg(neutral_point_weight)) return Error::kEnmpcNeutralPointWeight;
    return Error::kNone;
  }
};

/// Sampling period at which the trade-off formulation's default schedule was measured [s]
/// (studies/tradeoff/README.md): its coarse steps keep the time they cover there.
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
/// studies/tradeoff/README.md) and keeps its coarse steps' time at any Ts: round(4 x 100 us / Ts)
/// and round(8 x 100 us / Ts) periods, clamped to 1..kMaxStepMultiple; the fine steps stay 1 Ts. At
/// Ts = 100 us both formulations get exactly the schedules above.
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
  p.objective = TradeoffObjective<Scalar>{};
  set_default_schedule(p);
  return p;
}

}  // namespace enmpc
