#pragma once
/// @file
/// ENMPC speed control for any Machine x Converter (Section III with generic_search.hpp): the
/// controller around the generic search, as enmpc.hpp is around the LIM search. Objective
/// (13) (the paper's formulation) with the neutral-point and copper-loss terms of
/// generic_search.hpp.
/// What it keeps between steps: E(k) of eq (14), the applied (and, with a one-period delay,
/// the pending) switch state, the previous optimum (the seed).

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "enmpc/control/enmpc.hpp"
#include "enmpc/control/enmpc_params.hpp"
#include "enmpc/control/generic_search.hpp"

namespace enmpc {

/// What the controller is given at instant k.
template <Machine M, Converter C>
struct GenericEnmpcInput {
  typename M::State measured{};   ///< measured currents and speed, estimated flux
  typename C::State converter{};  ///< measured converter state (e.g. v_np)
  typename M::Scalar load{};      ///< load force/torque; read only with LoadKnowledge::kMeasured
  /// Speed reference as EnmpcInput::w (w[i] = w(k + reference_time(i))).
  std::array<typename M::Scalar, kMaxPredictionSteps + 2> w{};
};

template <Machine M, Converter C>
class GenericEnmpc {
 public:
  using Scalar = typename M::Scalar;
  using Input = GenericEnmpcInput<M, C>;
  static constexpr int kStates = C::kStateCount;

  /// Sets up the controller; with invalid settings every step returns a zero vector with the
  /// fault flag raised.
  Error configure(const EnmpcParams<Scalar>& params, const M& machine, const C& converter,
                  Scalar neutral_point_weight = Scalar(0), Scalar current_weight = Scalar(0)) {
    params_ = params;
    error_ = search_.configure(params, machine, converter, neutral_point_weight, current_weight);
    machine_ = machine;
    converter_ = converter;
    node_budget_ = params.node_budget ? *params.node_budget : kUnlimitedNodes;
    reset();
    return error_;
  }

  /// Back to a start: previous switch state `applied`, E(k) = integral_error.
  void reset(SwitchIndex applied = C::kInitialState, Scalar integral_error = Scalar(0)) {
    integral_error_ = integrate(integral_error, Scalar(0));
    applied_ = applied < kStates ? applied : C::kInitialState;
    pending_ = applied_;
    infeasible_steps_ = 0;
    fault_steps_ = 0;
    has_previous_optimum_ = false;
  }

  /// Time of Input::w[i] after t_k, in sampling periods (as Enmpc::reference_time).
  constexpr int reference_time(int i) const {
    const int delay = params_.computation_delay;
    if (i <= delay) return i;
    int periods = delay;
    for (int j = 0; j < i - delay && j < params_.prediction_steps; ++j)
      periods += params_.step_multiples[j];
    return periods;
  }
  constexpr int reference_count() const {
    return params_.prediction_steps + 1 + params_.computation_delay;
  }

  EnmpcDecision<Scalar> step(const Input& input) {
    EnmpcDecision<Scalar> decision;
    if (error_ != Error::kNone || !input_is_finite(input)) return fault(decision);
    typename M::State x = input.measured;
    typename C::State s = input.converter;
    Scalar integral = integral_error_;
    const Scalar load = params_.load_knowledge == LoadKnowledge::kMeasured ? input.load : Scalar(0);
    const Scalar w_now = input.w[0];
    for (int j = 0; j <= params_.prediction_steps; ++j)
      reference_[j] = params_.reference_preview ? input.w[j + params_.computation_delay] : w_now;

    // With a one-period delay the decision acts from k+1: predict the running period under
    // the state already committed (pending_).
    SwitchIndex previous = applied_;
    if (params_.computation_delay == 1) {
      const auto voltage = converter_.voltage(pending_, s);
      const auto current = to_three_phase(machine_.primary_current(x));
      integral = integrate(integral, params_.K * (w_now - machine_.speed(x)));  // eq 14
      const auto x_next = euler_step(machine_, x, voltage, load, params_.Ts);
      s = converter_.advance(s, pending_, current, params_.Ts);
      x = x_next;
      previous = pending_;
    }

    std::array<SwitchIndex, kMaxControlHorizon> seed{};
    const int nu = params_.control_horizon;
    for (int j = 0; j < nu; ++j) seed[j] = previous_optimum_[j + 1 < nu ? j + 1 : nu - 1];
    const SearchOutcome<Scalar> outcome =
        search_.solve(x, s, integral, previous, reference_.data(), load,
                      has_previous_optimum_ ? seed.data() : nullptr, node_budget_);
    decision.nodes = outcome.nodes;
    decision.budget_exhausted = outcome.budget_exhausted;
    if (outcome.found) {
      decision.feasible = true;
      decision.cost = outcome.cost;
      decision.sequence = outcome.sequence;
    } else {
      // Nothing feasible (or nothing within the budget): hold the present state, which is
      // always allowed and costs no switching.
      if (!outcome.budget_exhausted) ++infeasible_steps_;
      decision.sequence.fill(previous);
    }
    decision.switch_state = decision.sequence[0];
    previous_optimum_ = decision.sequence;
    has_previous_optimum_ = true;

    integral_error_ =
        integrate(integral_error_, params_.K * (w_now - machine_.speed(input.measured)));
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
  SwitchIndex applied() const { return applied_; }
  std::uint32_t infeasible_steps() const { return infeasible_steps_; }
  std::uint32_t fault_steps() const { return fault_steps_; }
  const GenericSearch<M, C>& search() const { return search_; }

 private:
  /// Eq (14): the one implementation (enmpc_search.hpp's integrate_clamped, with its NaN rule).
  Scalar integrate(Scalar e, Scalar increment) const {
    return integrate_clamped(e, increment, params_.integral_limit);
  }

  static bool input_is_finite(const Input& input) {
    if (!input.measured.is_finite() || !std::isfinite(input.load)) return false;
    if constexpr (requires { input.converter.is_finite(); }) {
      if (!input.converter.is_finite()) return false;  // e.g. a NaN neutral-point voltage
    }
    for (Scalar w : input.w)
      if (!std::isfinite(w)) return false;
    return true;
  }

  /// A safe answer: the zero vector (every leg at one level) allowed from the applied state
  /// with the fewest transitions, the lowest index on ties. E is left as is.
  EnmpcDecision<Scalar>& fault(EnmpcDecision<Scalar>& decision) {
    ++fault_steps_;
    const SwitchIndex from = applied_ < kStates ? applied_ : C::kInitialState;
    SwitchIndex safe = from;
    int fewest = std::numeric_limits<int>::max();
    for (int u = 0; u < kStates; ++u) {
      const auto candidate = static_cast<SwitchIndex>(u);
      bool zero = true;
      for (int leg = 1; leg < C::kLegs; ++leg)
        zero = zero && converter_.leg_level(candidate, leg) == converter_.leg_level(candidate, 0);
      if (!zero || !converter_.allowed(from, candidate)) continue;
      const int count = converter_.transitions(from, candidate);
      if (count < fewest) {
        fewest = count;
        safe = candidate;
      }
    }
    decision.switch_state = safe;
    decision.sequence.fill(safe);
    decision.fault = true;
    decision.feasible = false;
    has_previous_optimum_ = false;
    applied_ = safe;
    pending_ = safe;
    return decision;
  }

  EnmpcParams<Scalar> params_{};
  Error error_ = Error::kSearchParams;
  M machine_{};
  C converter_{};
  GenericSearch<M, C> search_{};
  std::uint32_t node_budget_ = kUnlimitedNodes;

  Scalar integral_error_{};
  SwitchIndex applied_ = C::kInitialState;
  SwitchIndex pending_ = C::kInitialState;
  std::uint32_t infeasible_steps_ = 0;
  std::uint32_t fault_steps_ = 0;
  std::array<SwitchIndex, kMaxControlHorizon> previous_optimum_{};
  bool has_previous_optimum_ = false;
  std::array<Scalar, kMaxPredictionSteps + 1> reference_{};
};

}  // namespace enmpc
