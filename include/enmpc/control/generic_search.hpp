#pragma once
/// @file
/// Exact ENMPC search of objective (13) for any Machine x Converter (Section III, Algorithm 1):
/// the body of EnmpcSearch's primary template (enmpc_search.hpp). The LIM on the two-level
/// inverter has a faster specialisation (lim_two_level_search.hpp) that returns the same
/// decisions and costs bit for bit. Header-only, no heap, no virtual calls, no exceptions.
///
/// Objective, per predicted step j = 0..N-1 (step j from k+j to k+j+1, length m_j Ts):
///   J += P_j T(u_{j-1}, u_j)                           (j < Nu; u_{-1} = the applied state)
///   J += Q e(k+j+1)^2 + Pi E-hat(k+j+1)^2 [+ Q_np v_np(k+j+1)^2] [+ Q_i |i_s(k+j+1)|^2]
/// with e = speed - w, E-hat by eq (14) (integrate_clamped), the input held after the control
/// horizon (u_j = u_{Nu-1} for j >= Nu, objective 13), the machine state by forward Euler
/// (integrators.hpp), the converter's own state by its advance() with the phase currents at
/// the start of the step (the same explicit step), the bracketed terms only when the converter
/// has a neutral point (HasNeutralPoint) and when Q_i > 0 (0 by default: objective 13 as
/// printed). The stage is summed left to right as printed and then added to J.
///
/// Hard constraints: a transition the converter does not allow (allowed() false, e.g. -1 <->
/// +1 on an NPC leg) is never taken; a predicted state whose current magnitude exceeds the
/// limit (and the flux magnitude, when M::kFluxLimited) rejects the sequence; NaN rejects.
///
/// Exactness: the first minimum in the lexicographic order of sequences over the converter's
/// index order wins. Pruning (Algorithm 1: a partial cost >= J_opt cuts) stays exact because
/// every term is >= 0 and IEEE addition is monotone, so a partial sum never exceeds the sum it
/// grows into. A subtree is cut when its bound exceeds J_opt, or equals it and every sequence
/// in it comes later than the incumbent (search_incumbent.hpp). The bound of a child adds, to
/// its partial cost, the Pi E-hat^2 of the next stage, which eq (14) fixes from the child's
/// speed before the next input is chosen. Children are visited cheapest bound first and an
/// optional seed (the shifted previous optimum) gives J_opt a finite start; both change only
/// the work done.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "enmpc/control/enmpc_params.hpp"
#include "enmpc/control/search_incumbent.hpp"
#include "enmpc/error.hpp"
#include "enmpc/inverter/converter.hpp"
#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/model/integrators.hpp"
#include "enmpc/model/machine.hpp"

namespace enmpc {

template <Machine M, Converter C>
requires std::is_same_v<typename M::Scalar, typename C::Scalar>
class GenericSearch {
 public:
  using Scalar = typename M::Scalar;
  using MachineState = typename M::State;
  using ConverterState = typename C::State;
  static constexpr int kStates = C::kStateCount;

  /// Uses p's horizon, schedule, weights (Q_np weighs v_np^2 per predicted step, ignored
  /// without a neutral point; Q_i the squared primary-current magnitude), limits and eq (14)
  /// settings; the machine and the converter carry their own parameters. Only the paper's
  /// objective (13): the trade-off formulation is refused (Error::kSearchFormulation).
  Error configure(const EnmpcParams<Scalar>& p, const M& machine, const C& converter) {
    error_ = check(p);
    if (error_ != Error::kNone) return error_;
    machine_ = machine;
    converter_ = converter;
    nu_ = p.control_horizon;
    n_ = p.predicted_steps();
    steps_ = PredictionSteps<Scalar>(p);
    Q_ = p.Q;
    Pi_ = p.integral_weight();
    np_weight_ = p.neutral_point_weight;
    current_weight_ = p.current_weight;
    integral_limit_ = p.integral_limit();
    flux_max_ = p.flux_max;
    current_max_ = p.current_max;
    index_weight_[nu_ - 1] = 1;
    for (int j = nu_ - 2; j >= 0; --j) index_weight_[j] = index_weight_[j + 1] * kStates;
    return error_;
  }

  Error error() const { return error_; }
  const M& machine() const { return machine_; }
  const C& converter() const { return converter_; }

  /// Prediction steps an exhaustive, from-scratch enumeration spends: kStates^Nu sequences of
  /// N steps each (forbidden ones included, as a plain loop would visit them).
  std::uint64_t exhaustive_nodes() const {
    std::uint64_t count = 1;
    for (int j = 0; j < nu_; ++j) count *= kStates;
    return count * static_cast<std::uint64_t>(n_);
  }

  /// Minimises the objective from machine state x0 and converter state s0 (at the start of
  /// the prediction) with E-hat = integral0 and u(k-1) = previous; reference[j] = w at the
  /// start of prediction step j, j = 0..N. `seed` (Nu entries, may be null) is evaluated first.
  /// With node_budget < kUnlimitedNodes the search may stop early (budget_exhausted). Not
  /// configured (error() != kNone): returns found = false at once.
  SearchOutcome<Scalar> solve(const MachineState& x0, const ConverterState& s0, Scalar integral0,
                              SwitchIndex previous, const Scalar* reference, Scalar load,
                              const SwitchIndex* seed, std::uint32_t node_budget) {
    incumbent_.start(node_budget);
    if (error_ != Error::kNone || previous >= kStates) return incumbent_.outcome();
    reference_ = reference;
    load_ = load;
    const Point root{x0, s0, integral0};
    if (seed != nullptr) evaluate_seed(root, previous, seed);
    std::array<SwitchIndex, kMaxControlHorizon> sequence{};
    expand(0, root, Scalar(0), previous, 0, sequence);
    return incumbent_.outcome();
  }

  /// One sequence (Nu entries) predicted over the whole horizon step by step exactly as the
  /// search predicts it: its cost with every step added, its worst violation and whether the
  /// search would keep it. Where `feasible`, the cost is the one solve() compares.
  SequenceScore<Scalar> score(const MachineState& x0, const ConverterState& s0, Scalar integral0,
                              SwitchIndex previous, const Scalar* reference, Scalar load,
                              const SwitchIndex* sequence) {
    reference_ = reference;
    load_ = load;
    return score_of<true>({x0, s0, integral0}, previous, sequence);
  }

 private:
  /// The prediction at instant k+j: x(k+j), the converter state, E-hat(k+j).
  struct Point {
    MachineState x;
    ConverterState s;
    Scalar integral;
  };

  static Error check(const EnmpcParams<Scalar>& p) {
    if (const Error e = p.validate(); e != Error::kNone) return e;
    if (p.tradeoff() || p.loss_minimising()) return Error::kSearchFormulation;
    std::uint64_t count = 1;
    for (int j = 0; j < p.control_horizon; ++j) count *= kStates;
    if (count > 0xFFFFFFFFull) return Error::kSearchControlHorizonRange;
    return Error::kNone;
  }

  /// E-hat(k+j+1) from the prediction at k+j (eq 14): fixed before u(k+j) is chosen.
  Scalar next_integral(int j, const Point& p) const {
    return integrate_clamped(p.integral,
                             steps_.integral_gain[j] * (reference_[j] - machine_.speed(p.x)),
                             integral_limit_);  // eq 14
  }

  /// Prediction step j from p under input u into `next`; returns the stage cost at k+j+1 (the
  /// objective without the switching term) and whether `next` keeps the limits.
  Scalar predict(int j, const Point& p, SwitchIndex u, Point& next, bool& within) const {
    const Scalar dt = steps_.length[j];
    next.integral = next_integral(j, p);
    next.x = euler_step(machine_, p.x, converter_.voltage(u, p.s), load_, dt);  // forward Euler
    next.s = converter_.advance(p.s, u, to_three_phase(machine_.primary_current(p.x)), dt);
    const Scalar current = machine_.current_magnitude(next.x);
    within = current <= current_max_;  // NaN violates
    if constexpr (M::kFluxLimited) within = within && machine_.flux_magnitude(next.x) <= flux_max_;
    const Scalar speed_error = machine_.speed(next.x) - reference_[j + 1];
    Scalar stage = Q_ * speed_error * speed_error + Pi_ * next.integral * next.integral;  // (13)
    if constexpr (HasNeutralPoint<C>) {
      const Scalar v_np = converter_.neutral_point_voltage(next.s);
      stage += np_weight_ * v_np * v_np;  // neutral-point balancing
    }
    if (current_weight_ > Scalar(0)) stage += current_weight_ * current * current;  // copper loss
    return stage;
  }

  /// max(|i_s| / current limit, |lambda| / flux limit) of one predicted state.
  Scalar violation_of(const MachineState& x) const {
    const Scalar current = machine_.current_magnitude(x) / current_max_;
    if constexpr (M::kFluxLimited)
      return std::fmax(machine_.flux_magnitude(x) / flux_max_, current);
    return current;
  }

  /// Lower bound of the stage at k+j+1 known from the prediction at k+j: Pi E-hat(k+j+1)^2.
  Scalar stage_bound(int j, const Point& p) const {
    if (j >= n_) return Scalar(0);
    const Scalar integral = next_integral(j, p);
    return Pi_ * integral * integral;
  }

  /// One sequence, term by term in the search's order. kWhole: every step is predicted and the
  /// worst violation kept (the infeasibility policy's scan); else the first broken limit ends
  /// it with an infinite cost (the seed).
  template <bool kWhole>
  SequenceScore<Scalar> score_of(Point p, SwitchIndex previous, const SwitchIndex* sequence) const {
    SequenceScore<Scalar> out;
    const Scalar infinity = std::numeric_limits<Scalar>::infinity();
    Scalar cost = Scalar(0), violation = Scalar(0);
    bool feasible = true;
    SwitchIndex prev = previous;
    for (int j = 0; j < n_; ++j) {
      const SwitchIndex u = j < nu_ ? sequence[j] : sequence[nu_ - 1];
      if (u >= kStates) return out;
      if (j < nu_) {
        if (!converter_.allowed(prev, u)) return out;
        cost = cost + steps_.switch_weight[j] * Scalar(converter_.transitions(prev, u));  // (13)
      }
      Point next;
      bool within = false;
      const Scalar stage = predict(j, p, u, next, within);
      if (!within) {
        feasible = false;
        if constexpr (!kWhole) return out;
      }
      if constexpr (kWhole) violation = std::fmax(violation, violation_of(next.x));
      cost = cost + stage;
      p = next;
      prev = u;
    }
    out.cost = feasible || kWhole ? cost : infinity;
    out.violation = violation;
    out.feasible = feasible;
    return out;
  }

  void evaluate_seed(const Point& root, SwitchIndex previous, const SwitchIndex* seed) {
    if (!incumbent_.spend(static_cast<std::uint32_t>(n_))) return;
    std::array<SwitchIndex, kMaxControlHorizon> sequence{};
    std::uint32_t index = 0;
    for (int j = 0; j < nu_; ++j) {
      if (seed[j] >= kStates) return;
      sequence[j] = seed[j];
      index += sequence[j] * index_weight_[j];
    }
    const SequenceScore<Scalar> s = score_of<false>(root, previous, sequence.data());
    if (s.feasible) incumbent_.offer(s.cost, index, sequence);
  }

  /// The children u(k+depth) of a node with inputs u(k..k+depth-1) chosen (`prefix`, whose
  /// lexicographic index with later inputs 0 is `index`) and prediction p at k+depth.
  void expand(int depth, const Point& p, Scalar cost, SwitchIndex previous, std::uint32_t index,
              std::array<SwitchIndex, kMaxControlHorizon>& prefix) {
    const int child_depth = depth + 1;
    std::array<Point, kStates> child;
    std::array<Scalar, kStates> child_cost;
    std::array<Scalar, kStates> bound;
    std::array<std::uint8_t, kStates> order;
    int count = 0;
    // Every child's stage at k+depth+1 is at least Pi E-hat(k+depth+1)^2, fixed by p (eq 14):
    // with its switching term that bounds a child before it is predicted.
    const Scalar stage_floor = stage_bound(depth, p);
    for (int u = 0; u < kStates; ++u) {
      const auto input = static_cast<SwitchIndex>(u);
      if (!converter_.allowed(previous, input)) continue;  // hard constraint
      const std::uint32_t child_index =
          index + static_cast<std::uint32_t>(u) * index_weight_[depth];
      Scalar c =
          cost + steps_.switch_weight[depth] * Scalar(converter_.transitions(previous, input));
      if (!incumbent_.may_improve(c + stage_floor, child_index)) continue;
      if (!incumbent_.spend(1)) return;
      bool within = false;
      const Scalar stage = predict(depth, p, input, child[u], within);
      if (!within) continue;
      c = c + stage;  // objective 13, Algorithm 1's order
      child_cost[u] = c;
      bound[u] = c + stage_bound(child_depth, child[u]);
      if (!incumbent_.may_improve(bound[u], child_index)) continue;
      insert_by_bound(order, count, bound, u);  // cheapest first, ties in index order
    }
    for (int i = 0; i < count; ++i) {
      const int u = order[i];
      const std::uint32_t child_index =
          index + static_cast<std::uint32_t>(u) * index_weight_[depth];
      if (!incumbent_.may_improve(bound[u], child_index)) continue;
      prefix[depth] = static_cast<SwitchIndex>(u);
      if (child_depth == nu_) {
        hold(child_depth, child[u], child_cost[u], child_index, prefix);
      } else {
        expand(child_depth, child[u], child_cost[u], static_cast<SwitchIndex>(u), child_index,
               prefix);
      }
      if (incumbent_.exhausted()) return;
    }
  }

  /// Steps Nu..N-1 with u(k+Nu-1) = sequence[Nu-1] held (objective 13), then the offer.
  void hold(int first, Point p, Scalar cost, std::uint32_t index,
            const std::array<SwitchIndex, kMaxControlHorizon>& sequence) {
    const SwitchIndex u = sequence[nu_ - 1];
    for (int j = first; j < n_; ++j) {
      if (!incumbent_.may_improve(cost + stage_bound(j, p), index)) return;
      if (!incumbent_.spend(1)) return;
      Point next;
      bool within = false;
      const Scalar stage = predict(j, p, u, next, within);
      if (!within) return;
      cost = cost + stage;
      p = next;
    }
    incumbent_.offer(cost, index, sequence);
  }

  Error error_ = Error::kNotConfigured;  ///< until configured
  M machine_{};
  C converter_{};
  PredictionSteps<Scalar> steps_{};  ///< lengths, E-hat gains, P_j (objective 13, eq 14)
  std::array<std::uint32_t, kMaxControlHorizon> index_weight_{};
  Scalar Q_{}, Pi_{}, np_weight_{}, current_weight_{}, integral_limit_{}, flux_max_{},
      current_max_{};
  int nu_ = 1, n_ = 1;

  // Scratch of one search.
  const Scalar* reference_ = nullptr;
  Scalar load_{};
  SearchIncumbent<Scalar> incumbent_{};
};

}  // namespace enmpc
