#pragma once
/// @file
/// Enumerative nonlinear MPC of the LIM speed (Section III): every switch sequence over the
/// control horizon is predicted with the forward-Euler model, scored by objective (13) and
/// pruned by Algorithm 1; sequences breaking the flux or current limit are rejected.
/// The search itself (exact branch and bound, optional node budget) is enmpc_search.hpp.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "enmpc/control/enmpc_params.hpp"
#include "enmpc/control/enmpc_search.hpp"
#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/model/lim_dynamics.hpp"

namespace enmpc {

/// What the controller is given at instant k (Fig. 2).
template <typename Scalar>
struct EnmpcInput {
  /// Measured primary currents and speed, estimated (or true) secondary flux.
  LimState<Scalar> measured{};
  /// Load force [N]; used only with LoadKnowledge::kMeasured.
  Scalar load_force{};
  /// Speed reference [m/s]: w[0] = w(k) and w[i] = w(k + Enmpc::reference_time(i)): the
  /// instants that start and end each prediction step (from k+1 with a computation delay).
  std::array<Scalar, kMaxPredictionSteps + 2> w{};
};

/// What the controller decided at instant k.
template <typename Scalar>
struct EnmpcDecision {
  SwitchIndex switch_state = kZeroLow;                     ///< index into U (eq 10) to apply
  std::array<SwitchIndex, kMaxControlHorizon> sequence{};  ///< optimal u(k..k+Nu-1)
  Scalar cost = std::numeric_limits<Scalar>::infinity();   ///< J* of objective (13)
  bool feasible = false;    ///< some sequence kept flux and current within limits
  bool fault = false;       ///< the input or the settings were unusable; a safe state was returned
  std::uint32_t nodes = 0;  ///< prediction steps (model evaluations) spent on this decision
  /// The node budget (EnmpcParams::node_budget) ran out: `sequence` is the best found so far,
  /// not necessarily the optimum.
  bool budget_exhausted = false;
};

template <typename Scalar>
class Enmpc {
 public:
  Enmpc() = default;
  explicit Enmpc(const EnmpcParams<Scalar>& params) { configure(params); }

  /// Sets up the controller; with invalid settings it stays in a fault state in which every
  /// step returns a zero vector with the fault flag raised.
  Error configure(const EnmpcParams<Scalar>& params) {
    params_ = params;
    error_ = params.validate();
    if (error_ != Error::kNone) return error_;
    model_ = LimCoefficients<Scalar>::from(params.model);
    voltages_ = voltage_table(params.vdc);
    for (int j = 0; j < params.prediction_steps; ++j) {
      step_length_[j] = params.Ts * Scalar(params.step_multiples[j]);
      switch (params.integral_prediction) {
        case IntegralPrediction::kScaledByStepLength:
          integral_gain_[j] = params.K * Scalar(params.step_multiples[j]);
          break;
        case IntegralPrediction::kPerStep:
          integral_gain_[j] = params.K;
          break;
        case IntegralPrediction::kFrozen:
          // E-hat(k+1) = E(k) + K (w(k) - v(k)) (eq 14), then held (enmpc_params.hpp).
          integral_gain_[j] = j == 0 ? params.K : Scalar(0);
          break;
      }
    }
    search_.configure(params);
    node_budget_ = params.node_budget ? *params.node_budget : kUnlimitedNodes;
    reset();
    return error_;
  }

  /// Back to a start: previous switch state `applied`, integrated error E(k) = `integral_error`.
  void reset(SwitchIndex applied = kZeroLow, Scalar integral_error = Scalar(0)) {
    integral_error_ = integrate(integral_error, Scalar(0));
    applied_ = applied < kSwitchStateCount ? applied : kZeroLow;
    pending_ = applied_;
    infeasible_steps_ = 0;
    fault_steps_ = 0;
    budget_exhausted_steps_ = 0;
    has_previous_optimum_ = false;
    load_estimate_ = Scalar(0);
    has_observation_ = false;
    reference_offset_ = Scalar(0);
  }

  /// Time of EnmpcInput::w[i] after t_k, in sampling periods.
  constexpr int reference_time(int i) const {
    const int delay = params_.computation_delay;
    if (i <= delay) return i;
    int periods = delay;
    for (int j = 0; j < i - delay && j < params_.prediction_steps; ++j)
      periods += params_.step_multiples[j];
    return periods;
  }
  /// Number of entries of EnmpcInput::w the controller reads.
  constexpr int reference_count() const {
    return params_.prediction_steps + 1 + params_.computation_delay;
  }

  /// One sampling instant: decides the switch state and advances E by eq (14).
  EnmpcDecision<Scalar> step(const EnmpcInput<Scalar>& input) {
    EnmpcDecision<Scalar> decision;
    if (error_ != Error::kNone || !input_is_finite(input)) {
      return fault(decision);
    }
    LimState<Scalar> x = input.measured;
    Scalar integral = integral_error_;
    if (params_.tradeoff()) observe_load(input.measured);
    load_ = params_.load_knowledge == LoadKnowledge::kMeasured ? input.load_force
            : params_.tradeoff()                               ? load_estimate_
                                                               : Scalar(0);
    const Scalar w_now = input.w[0];
    const Scalar shift = params_.tradeoff() ? reference_offset_ : Scalar(0);
    for (int j = 0; j <= params_.prediction_steps; ++j)
      reference_[j] =
          (params_.reference_preview ? input.w[j + params_.computation_delay] : w_now) + shift;

    // With a one-period delay the state decided now acts from k+1: predict over the period
    // still running under the state already committed (pending_).
    SwitchIndex previous = applied_;
    if (params_.computation_delay == 1) {
      const LimState<Scalar> x_next =
          euler_step(model_, x, voltages_[pending_], load_, params_.Ts);  // eqs 1-5
      integral = integrate(integral, params_.K * (w_now - x.v));          // eq 14
      x = x_next;
      previous = pending_;
    }

    // The previous optimum shifted by one period seeds J_opt; it changes only the work done.
    std::array<SwitchIndex, kMaxControlHorizon> seed{};
    const int nu = params_.control_horizon;
    for (int j = 0; j < nu; ++j) seed[j] = previous_optimum_[j + 1 < nu ? j + 1 : nu - 1];
    const SearchOutcome<Scalar> outcome =
        search_.solve(x, integral, previous, reference_.data(), load_,
                      has_previous_optimum_ ? seed.data() : nullptr, node_budget_);
    decision.nodes = outcome.nodes;
    decision.budget_exhausted = outcome.budget_exhausted;
    // The least-violating scan visits all 8^Nu sequences: under a budget it runs only if
    // it fits in what is left.
    const bool scan_fits =
        node_budget_ == kUnlimitedNodes ||
        std::uint64_t(outcome.nodes) + search_.exhaustive_nodes() <= node_budget_;
    if (outcome.found) {
      decision.feasible = true;
      decision.cost = outcome.cost;
      decision.sequence = outcome.sequence;
    } else if (outcome.budget_exhausted || !scan_fits) {
      // Nothing feasible seen within the budget: hold the seed (or the present state),
      // which costs no switching.
      if (!outcome.budget_exhausted) ++infeasible_steps_;
      decision.budget_exhausted = true;
      if (has_previous_optimum_) {
        decision.sequence = seed;
      } else {
        decision.sequence.fill(previous);
      }
    } else {
      ++infeasible_steps_;
      if (!least_violating(x, integral, previous, decision)) return fault(decision);
    }
    if (decision.budget_exhausted) ++budget_exhausted_steps_;
    decision.switch_state = decision.sequence[0];
    previous_optimum_ = decision.sequence;
    has_previous_optimum_ = true;

    integral_error_ = integrate(integral_error_, params_.K * (w_now - input.measured.v));  // eq 14
    if (params_.tradeoff() && params_.offset_time > Scalar(0)) {
      // Offset-free: integrate the measured speed error into a reference shift, kept within
      // +-1 m/s so a blocked mover cannot wind it up without bound.
      const Scalar next =
          reference_offset_ + params_.Ts * (w_now - input.measured.v) / params_.offset_time;
      reference_offset_ = next > Scalar(1) ? Scalar(1) : (next < Scalar(-1) ? Scalar(-1) : next);
    }
    if (params_.computation_delay == 1) {
      applied_ = pending_;
      pending_ = decision.switch_state;
    } else {
      applied_ = decision.switch_state;
    }
    return decision;
  }

  const EnmpcParams<Scalar>& params() const { return params_; }
  Error error() const { return error_; }
  Scalar integral_error() const { return integral_error_; }
  /// Switch state the inverter holds over the coming period (the decision, or with a delay
  /// the previous one).
  SwitchIndex applied() const { return applied_; }
  std::uint32_t infeasible_steps() const { return infeasible_steps_; }
  std::uint32_t fault_steps() const { return fault_steps_; }
  /// Steps on which the node budget ran out before the optimum was proved.
  std::uint32_t budget_exhausted_steps() const { return budget_exhausted_steps_; }
  /// F_L-hat [N] the trade-off formulation predicts with (0 with the paper's objective).
  Scalar load_estimate() const { return load_estimate_; }
  /// Reference shift s [m/s] of the trade-off formulation added to every w(k+j).
  Scalar reference_offset() const { return reference_offset_; }

 private:
  /// Eq (14) with the paper's guard against wind-up: E saturates at +-integral_limit (the one
  /// implementation, enmpc_search.hpp's integrate_clamped, with its NaN rule).
  Scalar integrate(Scalar e, Scalar increment) const {
    return integrate_clamped(e, increment, params_.integral_limit);
  }

  /// Load-force observer of the trade-off formulation: the speed measured now against the one
  /// eq (5) predicted one period ago from the state measured then (forward Euler: v(k+1) does
  /// not depend on u(k)), corrected with time constant T_o. Uses measurements only, like the
  /// baselines' speed loops.
  void observe_load(const LimState<Scalar>& measured) {
    if (has_observation_) {
      const Scalar predicted =
          observed_.v + params_.Ts * speed_rate(model_, electromagnetic_force(model_, observed_),
                                                observed_.v, load_estimate_);  // eq 5
      const Scalar next =
          load_estimate_ + params_.model.M * (predicted - measured.v) / params_.load_observer_time;
      // A wild measurement must not carry the estimate to infinity.
      constexpr Scalar kLimit = Scalar(1e6);  // [N]
      load_estimate_ = next > kLimit ? kLimit : (next < -kLimit ? -kLimit : next);
    }
    observed_ = measured;
    has_observation_ = true;
  }

  static bool input_is_finite(const EnmpcInput<Scalar>& input) {
    if (!input.measured.is_finite() || !std::isfinite(input.load_force)) return false;
    for (Scalar w : input.w)
      if (!std::isfinite(w)) return false;
    return true;
  }

  /// A safe answer: the zero vector reached with the fewest transitions; E is left as is.
  EnmpcDecision<Scalar>& fault(EnmpcDecision<Scalar>& decision) {
    ++fault_steps_;
    const SwitchIndex from = applied_ < kSwitchStateCount ? applied_ : kZeroLow;
    const SwitchIndex safe =
        transitions(from, kZeroLow) <= transitions(from, kZeroHigh) ? kZeroLow : kZeroHigh;
    decision.switch_state = safe;
    decision.sequence.fill(safe);
    decision.fault = true;
    decision.feasible = false;
    has_previous_optimum_ = false;
    applied_ = safe;
    pending_ = safe;
    return decision;
  }

  /// No sequence is feasible: pick the one whose worst predicted state exceeds the limits
  /// least (relative to each limit), then the cheapest. Returns false if none is finite.
  bool least_violating(const LimState<Scalar>& x0, Scalar integral0, SwitchIndex previous,
                       EnmpcDecision<Scalar>& decision) {
    const int nu = params_.control_horizon;
    int count = 1;
    for (int j = 0; j < nu; ++j) count *= kSwitchStateCount;
    Scalar best_violation = std::numeric_limits<Scalar>::infinity();
    Scalar best_cost = std::numeric_limits<Scalar>::infinity();
    bool found = false;
    for (int index = 0; index < count; ++index) {
      std::array<SwitchIndex, kMaxControlHorizon> sequence{};
      for (int j = nu - 1, rest = index; j >= 0; --j, rest /= kSwitchStateCount)
        sequence[j] = static_cast<SwitchIndex>(rest % kSwitchStateCount);
      LimState<Scalar> x = x0;
      Scalar integral = integral0;
      Scalar cost = 0, violation = 0;
      SwitchIndex prev = previous;
      const int steps = params_.predicted_steps();
      for (int j = 0; j < steps; ++j) {
        const SwitchIndex u = j < nu ? sequence[j] : (params_.tradeoff() ? kZeroLow : prev);
        if (j < nu) cost += params_.P[j] * Scalar(kTransitionTable[prev][u]);
        integral = integrate(integral, integral_gain_[j] * (reference_[j] - x.v));
        x = euler_step(model_, x, voltages_[u], load_, step_length_[j]);
        ++decision.nodes;
        const Scalar e = x.v - reference_[j + 1];
        const Scalar pi = params_.tradeoff() ? Scalar(0) : params_.Pi;
        Scalar stage = params_.Q * e * e + pi * integral * integral;
        if (params_.current_weight > Scalar(0)) {
          const Scalar current = x.current_magnitude();
          stage += params_.current_weight * current * current;  // copper loss
        }
        cost += stage;
        const Scalar ratio = std::fmax(x.flux_magnitude() / params_.flux_max,
                                       x.current_magnitude() / params_.current_max);
        violation = std::fmax(violation, ratio);
        prev = u;
      }
      if (params_.tradeoff()) {
        const Scalar a = speed_rate(model_, electromagnetic_force(model_, x), x.v, load_);  // 5
        const Scalar w_end = reference_[steps];
        const Scalar slope = (w_end - reference_[steps - 1]) / step_length_[steps - 1];
        const Scalar error =
            x.v + params_.cost_to_go_time * a - (w_end + params_.cost_to_go_time * slope);
        const LimState<Scalar> ahead =
            advance(x, derivative(model_, x, AlphaBeta<Scalar>{}, load_), params_.flux_time);
        const Scalar flux_error =
            std::hypot(ahead.lambda_alpha, ahead.lambda_beta) - params_.flux_reference;
        cost += params_.Q * params_.terminal_weight * error * error +
                params_.flux_weight * flux_error * flux_error;  // terminal cost
      }
      if (!std::isfinite(violation) || !std::isfinite(cost)) continue;
      if (violation < best_violation || (violation == best_violation && cost < best_cost)) {
        best_violation = violation;
        best_cost = cost;
        decision.sequence = sequence;
        found = true;
      }
    }
    decision.cost = best_cost;
    decision.feasible = false;
    return found;
  }

  EnmpcParams<Scalar> params_{};
  Error error_ = Error::kNone;
  LimCoefficients<Scalar> model_{};
  std::array<AlphaBeta<Scalar>, kSwitchStateCount> voltages_{};
  std::array<Scalar, kMaxPredictionSteps> step_length_{};
  std::array<Scalar, kMaxPredictionSteps> integral_gain_{};
  EnmpcSearch<Scalar> search_{};
  std::uint32_t node_budget_ = kUnlimitedNodes;

  // Between steps.
  Scalar integral_error_{};  ///< E(k) of eq (14)
  SwitchIndex applied_ = kZeroLow;
  SwitchIndex pending_ = kZeroLow;
  std::uint32_t infeasible_steps_ = 0;
  std::uint32_t fault_steps_ = 0;
  std::uint32_t budget_exhausted_steps_ = 0;
  std::array<SwitchIndex, kMaxControlHorizon> previous_optimum_{};
  bool has_previous_optimum_ = false;

  Scalar load_estimate_{};       ///< F_L-hat of the trade-off formulation [N]
  LimState<Scalar> observed_{};  ///< the state measured at k-1 (load observer)
  bool has_observation_ = false;
  Scalar reference_offset_{};  ///< s of the trade-off formulation [m/s]

  // Scratch of one search.
  std::array<Scalar, kMaxPredictionSteps + 1> reference_{};  ///< w over the prediction
  Scalar load_{};
};

}  // namespace enmpc
