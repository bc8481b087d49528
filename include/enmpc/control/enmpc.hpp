#pragma once
/// @file
/// Enumerative nonlinear MPC of the speed (Section III) for any Machine x Converter: every
/// switch sequence over the control horizon is predicted with the forward-Euler model, scored
/// by objective (13) and pruned by Algorithm 1 (the search, enmpc_search.hpp); sequences
/// breaking the flux or current limit are rejected. The controller around the search keeps
/// what lives between steps: E(k) of eq (14), the applied (and, with a one-period delay, the
/// committed) switch state, the previous optimum (the seed), the counters; and it holds the
/// policies: a fault gives a zero vector, an infeasible step the least-violating sequence
/// (docs/controller.md), a node budget the best sequence found so far.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "enmpc/control/controller.hpp"
#include "enmpc/control/enmpc_params.hpp"
#include "enmpc/control/enmpc_search.hpp"
#include "enmpc/error.hpp"
#include "enmpc/inverter/converter.hpp"
#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/inverter/switching_pattern.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "enmpc/model/integrators.hpp"
#include "enmpc/model/lim_dynamics.hpp"
#include "enmpc/model/lim_machine.hpp"
#include "enmpc/model/machine.hpp"

namespace enmpc {

static_assert(kMaxReferences >= kMaxPredictionSteps + 2,
              "w(k), the end of every prediction step and one period of delay");

/// What ENMPC decided at instant k.
template <typename Scalar>
struct EnmpcDecision : Decision<Scalar> {
  SwitchIndex switch_state = kZeroLow;                     ///< u(k): the optimum's first input
  std::array<SwitchIndex, kMaxControlHorizon> sequence{};  ///< optimal u(k..k+Nu-1)
  Scalar cost = std::numeric_limits<Scalar>::infinity();   ///< J* of the objective
  bool feasible = false;    ///< some sequence kept flux and current within limits
  std::uint32_t nodes = 0;  ///< prediction steps (model evaluations) spent on this decision
  /// The node budget (EnmpcParams::node_budget) ran out: `sequence` is the best found so far,
  /// not necessarily the optimum.
  bool budget_exhausted = false;
};

/// ENMPC on machine M and converter C with the search `Search` (EnmpcSearch: the fast path on
/// the LIM and the two-level inverter, the generic search elsewhere; a test may choose).
template <Machine M, Converter C, class Search = EnmpcSearch<M, C>>
requires std::is_same_v<typename M::Scalar, typename C::Scalar>
class Enmpc {
 public:
  using Scalar = typename M::Scalar;
  using Input = Measurement<Scalar, typename M::State, typename C::State>;
  using Output = EnmpcDecision<Scalar>;
  static constexpr int kStates = C::kStateCount;

  Enmpc() = default;
  explicit Enmpc(const EnmpcParams<Scalar>& params, const M& machine = M{},
                 const C& converter = C{}) {
    configure(params, machine, converter);
  }

  /// Sets up the controller with its settings and its models of the machine (the prediction
  /// model) and of the converter (by default the paper's: Table 2 and a 400 V dc link).
  /// With an invalid setting it stays in a fault state in which every step returns a zero
  /// vector with the fault flag raised.
  Error configure(const EnmpcParams<Scalar>& params, const M& machine = M{},
                  const C& converter = C{}) {
    params_ = params;
    machine_ = machine;
    converter_ = converter;
    error_ = params.validate();
    if constexpr (requires { machine.parameters().validate(); })
      if (error_ == Error::kNone) error_ = machine.parameters().validate();
    if constexpr (requires { converter.parameters().validate(); })
      if (error_ == Error::kNone) error_ = converter.parameters().validate();
    if (error_ == Error::kNone) error_ = search_.configure(params, machine, converter);
    if constexpr (kTradeoffCapable)
      if (error_ == Error::kNone && params.loss_minimising())
        error_ = flux_rule_.configure(machine.parameters(), params.loss_minimising_flux);
    node_budget_ = params.node_budget ? *params.node_budget : kUnlimitedNodes;
    reset();
    return error_;
  }

  /// Back to a start: previous switch state `applied`, integrated error E(k) = `integral_error`;
  /// the counters restart.
  void reset(SwitchIndex applied = C::kInitialState, Scalar integral_error = Scalar(0)) {
    integral_error_ = integrate(integral_error, Scalar(0));
    applied_ = applied < kStates ? applied : C::kInitialState;
    pending_ = applied_;
    counters_ = StepCounters{};
    has_previous_optimum_ = false;
    load_estimate_ = Scalar(0);
    has_observation_ = false;
    reference_offset_ = Scalar(0);
    flux_rule_.reset();
  }

  Error error() const { return error_; }
  /// Ts [s].
  Scalar period() const { return params_.Ts; }
  /// Time of Input::w[i] after t_k, in sampling periods: the instants that start and end each
  /// prediction step (from k+1 with a computation delay).
  constexpr int reference_time(int i) const {
    const int delay = params_.computation_delay;
    if (i <= delay) return i;
    int periods = delay;
    for (int j = 0; j < i - delay && j < params_.prediction_steps; ++j)
      periods += params_.step_multiples[j];
    return periods;
  }
  /// Number of entries of Input::w the controller reads.
  constexpr int reference_count() const {
    return params_.prediction_steps + 1 + params_.computation_delay;
  }
  StepCounters counters() const { return counters_; }

  /// One sampling instant: decides the switch state and advances E by eq (14).
  Output step(const Input& input) {
    Output decision;
    // Every return returns `decision` itself, so it is built in place (no copy of the pattern).
    if (error_ != Error::kNone || !input_is_finite(input)) {
      fault(decision);
      return decision;
    }
    typename M::State x = input.measured;
    typename C::State s = input.converter;
    Scalar integral = integral_error_;
    const Scalar w_now = input.w[0];
    const Scalar speed = machine_.speed(input.measured);
    if constexpr (kTradeoffCapable)
      if (params_.tradeoff()) observe_load(input.measured);
    load_ = params_.load_knowledge == LoadKnowledge::kMeasured ? input.load
            : params_.tradeoff()                               ? load_estimate_
                                                               : Scalar(0);
    if constexpr (kTradeoffCapable && requires(Search & search) { search.set_flux_reference(0); })
      if (params_.loss_minimising()) {
        // The thrust of eq (6) at the measured current and the flux the controller is given
        // (never the plant's load), through the rule's clamp and lag.
        const Scalar thrust = electromagnetic_force(machine_.coefficients(), input.measured);
        search_.set_flux_reference(flux_rule_.step(thrust, params_.Ts));
      }
    for (int j = 0; j <= params_.prediction_steps; ++j)
      reference_[j] = (params_.reference_preview ? input.w[j + params_.computation_delay] : w_now) +
                      reference_offset_;

    // With a one-period delay the state decided now acts from k+1: predict over the period
    // still running under the state already committed (pending_).
    SwitchIndex previous = applied_;
    if (params_.computation_delay == 1) {
      const auto voltage = converter_.voltage(pending_, s);
      const auto current = to_three_phase(machine_.primary_current(x));
      integral = integrate(integral, params_.integral_gain() * (w_now - speed));  // eq 14
      const auto x_next = euler_step(machine_, x, voltage, load_, params_.Ts);    // forward Euler
      s = converter_.advance(s, pending_, current, params_.Ts);
      x = x_next;
      previous = pending_;
    }

    // The previous optimum shifted by one period seeds J_opt; it changes only the work done.
    std::array<SwitchIndex, kMaxControlHorizon> seed{};
    const int nu = params_.control_horizon;
    for (int j = 0; j < nu; ++j) seed[j] = previous_optimum_[j + 1 < nu ? j + 1 : nu - 1];
    const SearchOutcome<Scalar> outcome =
        search_.solve(x, s, integral, previous, reference_.data(), load_,
                      has_previous_optimum_ ? seed.data() : nullptr, node_budget_);
    decision.nodes = outcome.nodes;
    decision.budget_exhausted = outcome.budget_exhausted;
    // The least-violating scan visits all S^Nu sequences: under a budget it runs only if it
    // fits in what is left.
    const bool scan_fits =
        node_budget_ == kUnlimitedNodes ||
        std::uint64_t(outcome.nodes) + search_.exhaustive_nodes() <= node_budget_;
    if (outcome.found) {
      decision.feasible = true;
      decision.cost = outcome.cost;
      decision.sequence = outcome.sequence;
    } else if (outcome.budget_exhausted || !scan_fits) {
      // Nothing feasible seen within the budget: hold the seed (or the present state), which
      // costs no switching and is always allowed.
      if (!outcome.budget_exhausted) ++counters_.infeasible_steps;
      decision.budget_exhausted = true;
      if (has_previous_optimum_) {
        decision.sequence = seed;
      } else {
        decision.sequence.fill(previous);
      }
    } else {
      ++counters_.infeasible_steps;
      if (!least_violating(x, s, integral, previous, decision)) {
        fault(decision);
        return decision;
      }
    }
    if (decision.budget_exhausted) ++counters_.budget_exhausted_steps;
    counters_.nodes += decision.nodes;
    decision.switch_state = decision.sequence[0];
    previous_optimum_ = decision.sequence;
    has_previous_optimum_ = true;

    integral_error_ = integrate(integral_error_, params_.integral_gain() * (w_now - speed));  // 14
    if constexpr (kTradeoffCapable)
      if (const TradeoffObjective<Scalar>* o = params_.tradeoff_objective();
          o && o->offset_time > Scalar(0)) {
        // Offset-free: integrate the measured speed error into a reference shift, kept within
        // +-1 m/s so a blocked mover cannot wind it up without bound.
        const Scalar next = reference_offset_ + params_.Ts * (w_now - speed) / o->offset_time;
        reference_offset_ = next > Scalar(1) ? Scalar(1) : (next < Scalar(-1) ? Scalar(-1) : next);
      }
    if (params_.computation_delay == 1) {
      applied_ = pending_;
      pending_ = decision.switch_state;
    } else {
      applied_ = decision.switch_state;
    }
    hold(decision.pattern, applied_);
    return decision;
  }

  const EnmpcParams<Scalar>& params() const { return params_; }
  const M& machine() const { return machine_; }
  const C& converter() const { return converter_; }
  const Search& search() const { return search_; }
  /// E(k) of eq (14).
  Scalar integral_error() const { return integral_error_; }
  /// Switch state the converter holds over the coming period (the decision, or with a delay
  /// the previous one).
  SwitchIndex applied() const { return applied_; }
  /// F_L-hat [N] the trade-off formulation predicts with (0 with the paper's objective).
  Scalar load_estimate() const { return load_estimate_; }
  /// Reference shift s [m/s] of the trade-off formulation added to every w(k+j).
  Scalar reference_offset() const { return reference_offset_; }
  /// lambda_r* [Wb] the terminal flux term aims at with the loss-minimising rule.
  Scalar loss_minimising_flux_reference() const { return flux_rule_.reference(); }

 private:
  /// The trade-off formulation (load observer, reference shift) is the LIM's on two levels.
  static constexpr bool kTradeoffCapable =
      std::is_same_v<M, LimMachine<Scalar>> && std::is_same_v<C, TwoLevelConverter<Scalar>>;

  /// `state` held over the coming period (the pattern a decision starts with is empty).
  void hold(SwitchingPattern<Scalar>& pattern, SwitchIndex state) const {
    pattern.segments[0] = {state, params_.Ts};
    pattern.count = 1;
  }

  /// Eq (14) with the paper's guard against wind-up: E saturates at +-integral_limit (the one
  /// implementation, integrate_clamped, with its NaN rule); E stays 0 with the trade-off
  /// formulation (gain and limit 0).
  Scalar integrate(Scalar e, Scalar increment) const {
    return integrate_clamped(e, increment, params_.integral_limit());
  }

  /// Load-force observer of the trade-off formulation: the speed measured now against the one
  /// eq (5) predicted one period ago from the state measured then (forward Euler: v(k+1) does
  /// not depend on u(k)), corrected with time constant T_o. Uses measurements only, like the
  /// baselines' speed loops.
  void observe_load(const typename M::State& measured) requires kTradeoffCapable {
    const TradeoffObjective<Scalar>* o = params_.tradeoff_objective();
    if (has_observation_ && o) {
      const LimCoefficients<Scalar>& model = machine_.coefficients();
      const Scalar predicted =
          observed_.v + params_.Ts * speed_rate(model, electromagnetic_force(model, observed_),
                                                observed_.v, load_estimate_);  // eq 5
      const Scalar next = load_estimate_ + machine_.parameters().M * (predicted - measured.v) /
                                               o->load_observer_time;
      // A wild measurement must not carry the estimate to infinity.
      constexpr Scalar kLimit = Scalar(1e6);  // [N]
      load_estimate_ = next > kLimit ? kLimit : (next < -kLimit ? -kLimit : next);
    }
    observed_ = measured;
    has_observation_ = true;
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
  /// with the fewest transitions, the lowest index on ties ((0,0,0) for two levels). E is
  /// left as is.
  void fault(Output& decision) {
    ++counters_.fault_steps;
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
    hold(decision.pattern, safe);
  }

  /// The infeasibility policy: no sequence keeps the limits, so apply the one whose worst
  /// predicted state exceeds them least (relative to each limit), then the cheapest, then the
  /// first in index order; each sequence is the search's own prediction and objective
  /// (Search::score). Forbidden transitions are never taken. Returns false if no sequence has
  /// a finite violation and cost.
  bool least_violating(const typename M::State& x0, const typename C::State& s0, Scalar integral0,
                       SwitchIndex previous, Output& decision) {
    const int nu = params_.control_horizon;
    std::uint32_t count = 1;
    for (int j = 0; j < nu; ++j) count *= static_cast<std::uint32_t>(kStates);
    Scalar best_violation = std::numeric_limits<Scalar>::infinity();
    Scalar best_cost = std::numeric_limits<Scalar>::infinity();
    bool found = false;
    std::array<SwitchIndex, kMaxControlHorizon> sequence{};
    for (std::uint32_t index = 0; index < count; ++index) {
      std::uint32_t rest = index;
      for (int j = nu - 1; j >= 0; --j, rest /= static_cast<std::uint32_t>(kStates))
        sequence[j] = static_cast<SwitchIndex>(rest % static_cast<std::uint32_t>(kStates));
      const SequenceScore<Scalar> score =
          search_.score(x0, s0, integral0, previous, reference_.data(), load_, sequence.data());
      if (!std::isfinite(score.violation) || !std::isfinite(score.cost)) continue;
      if (score.violation < best_violation ||
          (score.violation == best_violation && score.cost < best_cost)) {
        best_violation = score.violation;
        best_cost = score.cost;
        decision.sequence = sequence;
        found = true;
      }
    }
    decision.nodes += static_cast<std::uint32_t>(search_.exhaustive_nodes());
    decision.cost = best_cost;
    decision.feasible = false;
    return found;
  }

  // What every step reads first, then the search, then the models (read on rare paths): near
  // the start of the object, so a Cortex-M reaches each member with one immediate offset.
  EnmpcParams<Scalar> params_{};
  Error error_ = Error::kNotConfigured;
  std::uint32_t node_budget_ = kUnlimitedNodes;

  // Between steps.
  Scalar integral_error_{};  ///< E(k) of eq (14)
  SwitchIndex applied_ = C::kInitialState;
  SwitchIndex pending_ = C::kInitialState;
  StepCounters counters_{};
  std::array<SwitchIndex, kMaxControlHorizon> previous_optimum_{};
  bool has_previous_optimum_ = false;

  Scalar load_estimate_{};        ///< F_L-hat of the trade-off formulation [N]
  typename M::State observed_{};  ///< the state measured at k-1 (load observer)
  bool has_observation_ = false;
  Scalar reference_offset_{};  ///< s of the trade-off formulation [m/s]
  LossMinimisingFlux<Scalar>
      flux_rule_{};  ///< lambda_r*(F) with FluxReferenceRule::kLossMinimising

  // Scratch of one step.
  std::array<Scalar, kMaxPredictionSteps + 1> reference_{};  ///< w over the prediction
  Scalar load_{};

  Search search_{};
  M machine_{};
  C converter_{};
};

/// The paper's controller: ENMPC of the LIM (eqs 1-7) on the two-level inverter (eqs 8-10),
/// on the fast search.
template <typename Scalar>
using LimEnmpc = Enmpc<LimMachine<Scalar>, TwoLevelConverter<Scalar>>;

/// What LimEnmpc is given at instant k.
template <typename Scalar>
using EnmpcInput = typename LimEnmpc<Scalar>::Input;

static_assert(Controller<LimEnmpc<double>>);
static_assert(Controller<LimEnmpc<float>>);

}  // namespace enmpc
