#pragma once
/// @file
/// What both ENMPC searches (generic_search.hpp, lim_two_level_search.hpp) share: eq (14) with
/// its guard, the length and E-hat gain of each prediction step, the outcome of one search, the
/// score of one sequence, and the incumbent of the branch and bound with its node budget.
///
/// Exactness rests on the incumbent's order: sequences are compared by (cost, lexicographic
/// index), so the first minimum in index order wins, and a subtree may be cut only when its
/// lower bound cannot beat the incumbent in that order (may_improve).

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "enmpc/control/enmpc_params.hpp"
#include "enmpc/inverter/switch_state.hpp"

namespace enmpc {

/// Node budget meaning "no budget": the search always completes (the exact default).
inline constexpr std::uint32_t kUnlimitedNodes = 0xFFFFFFFFu;

/// Eq (14), E(k+1) = E(k) + K (w(k) - v(k)) = e + increment, with the paper's guard against
/// wind-up: E saturates at +-limit. The one implementation: the controller's E(k) (enmpc.hpp)
/// and every predicted E-hat of the searches use it. A NaN sum (K = 0 times an overflowed
/// w - v, found by fuzz_controllers) integrates nothing: E stays e.
template <typename Scalar>
constexpr Scalar integrate_clamped(Scalar e, Scalar increment, Scalar limit) {
  const Scalar next = e + increment;
  if (!(next == next)) return e;
  return next > limit ? limit : (next < -limit ? -limit : next);
}

/// The schedule both searches predict over: length [s], E-hat gain K_j (eq 14 over a step of
/// m_j periods) and switching weight P_j (objective 13) of each prediction step.
template <typename Scalar>
struct PredictionSteps {
  std::array<Scalar, kMaxPredictionSteps> length{};         ///< m_j Ts [s]
  std::array<Scalar, kMaxPredictionSteps> integral_gain{};  ///< K_j [1/(m/s)]
  std::array<Scalar, kMaxControlHorizon> switch_weight{};   ///< P_j [-], j < Nu

  PredictionSteps() = default;
  explicit constexpr PredictionSteps(const EnmpcParams<Scalar>& p) {
    for (int j = 0; j < p.predicted_steps(); ++j) {
      length[j] = p.Ts * Scalar(p.step_multiples[j]);
      // E += m_j K (w - v): E-hat integrates at the Ts rate of eq (14); no E-hat (0) with the
      // trade-off formulation.
      integral_gain[j] = p.integral_gain() * Scalar(p.step_multiples[j]);
    }
    for (int j = 0; j < kMaxControlHorizon; ++j) switch_weight[j] = p.P[j];
  }
};

/// What one search found.
template <typename Scalar>
struct SearchOutcome {
  std::array<SwitchIndex, kMaxControlHorizon> sequence{};  ///< best u(k..k+Nu-1) found
  Scalar cost = std::numeric_limits<Scalar>::infinity();   ///< its objective
  bool found = false;             ///< some sequence kept flux and current within limits
  bool budget_exhausted = false;  ///< the node budget ran out before optimality was proved
  std::uint32_t nodes = 0;        ///< prediction steps computed
};

/// One sequence predicted over the whole horizon by a search's own prediction and objective.
template <typename Scalar>
struct SequenceScore {
  /// The objective with every step added, the limits not applied (infinite for a forbidden
  /// transition).
  Scalar cost = std::numeric_limits<Scalar>::infinity();
  /// The worst predicted max(|i_s| / current limit, |lambda| / flux limit) [-] (the flux only
  /// where it is limited); > 1 breaks a limit; infinite for a forbidden transition.
  Scalar violation = std::numeric_limits<Scalar>::infinity();
  bool feasible = false;  ///< every predicted state within the limits, by the search's own test
};

/// The best sequence so far in the (cost, index) order and the nodes spent against the budget.
template <typename Scalar>
class SearchIncumbent {
 public:
  /// A new search: no incumbent (J_opt = infinity), `budget` prediction steps allowed.
  void start(std::uint32_t budget) {
    out_ = SearchOutcome<Scalar>{};
    best_index_ = 0;  // with J_opt infinite no index is below it: infinite costs never improve
    budget_ = budget;
  }

  /// Can a sequence whose cost is at least `bound` and whose index is at least `index` still
  /// beat the incumbent under the (cost, index) order?
  bool may_improve(Scalar bound, std::uint32_t index) const {
    return bound < out_.cost || (bound == out_.cost && index < best_index_);
  }

  /// A complete feasible sequence: it becomes the incumbent if it comes first in that order.
  void offer(Scalar cost, std::uint32_t index,
             const std::array<SwitchIndex, kMaxControlHorizon>& sequence) {
    if (may_improve(cost, index)) {
      out_.cost = cost;
      out_.sequence = sequence;
      out_.found = true;
      best_index_ = index;
    }
  }

  /// Pays for `nodes` prediction steps; false (and budget_exhausted) if they do not fit.
  bool spend(std::uint32_t nodes) {
    if (budget_ != kUnlimitedNodes && out_.nodes + nodes > budget_) {
      out_.budget_exhausted = true;
      return false;
    }
    out_.nodes += nodes;
    return true;
  }

  bool found() const { return out_.found; }
  bool exhausted() const { return out_.budget_exhausted; }
  const SearchOutcome<Scalar>& outcome() const { return out_; }

 private:
  SearchOutcome<Scalar> out_{};
  std::uint32_t best_index_ = 0;
  std::uint32_t budget_ = kUnlimitedNodes;
};

/// Children are visited cheapest bound first: inserts child u into the first `count` entries
/// of `order` (ascending bound; offered in index order, so ties stay in index order).
template <typename Scalar, std::size_t kChildren>
void insert_by_bound(std::array<std::uint8_t, kChildren>& order, int& count,
                     const std::array<Scalar, kChildren>& bound, int u) {
  int slot = count++;
  while (slot > 0 && bound[order[slot - 1]] > bound[u]) {
    order[slot] = order[slot - 1];
    --slot;
  }
  order[slot] = static_cast<std::uint8_t>(u);
}

}  // namespace enmpc
