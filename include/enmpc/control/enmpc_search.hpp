#pragma once
/// @file
/// Exact branch-and-bound search of objective (13) over the switch sequences of the control
/// horizon (Section III, Algorithm 1), fast enough for Nu = 5 inside one sampling period.
///
/// It returns bit for bit what exhaustive enumeration returns: every candidate's cost is
/// accumulated in the same order as Algorithm 1 (per step j: J += P_j T(u_j, u_{j-1}), then
/// J += Q e^2 + Pi E^2 [+ Q_i |i_s|^2]) from the same forward-Euler prediction, and the first
/// minimum in the lexicographic order of sequences over U (eq 10) wins. The copper-loss term
/// Q_i |i_s(k+j)|^2 (both objectives, off at Q_i = 0) is >= 0 and added per step like the
/// others, so every partial cost and bound below stays a lower bound. Only what is skipped
/// changes:
///  - forward Euler makes the flux and the speed at k+j+1 independent of u(k+j) (eqs 3-5), and
///    the current affine in the voltage (eqs 1-2): a node computes its children's common part
///    once and only the current per child;
///  - (0,0,0) and (1,1,1) give the same voltage (eq 9), so they share one prediction;
///  - the speed error at k+j+2 is known as soon as the child at k+j+1 is, so each child is
///    bounded from below one step ahead of Algorithm 1's step 5, children are visited
///    cheapest bound first, and the shifted previous optimum seeds J_opt;
///  - the last free input and its held steps are evaluated for all 8 candidates in lock-step
///    arrays the compiler vectorises.
/// A subtree is cut when its bound exceeds J_opt, or equals it and every sequence in it comes
/// later in U order than the incumbent (so ties still go to the first sequence).

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "enmpc/control/enmpc_params.hpp"
#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/model/lim_dynamics.hpp"

namespace enmpc {

/// Node budget meaning "no budget": the search always completes (the exact default).
inline constexpr std::uint32_t kUnlimitedNodes = 0xFFFFFFFFu;

/// A 16-byte GCC/Clang vector of Scalar (SSE2 / NEON width, so it needs no special flags).
template <typename Scalar>
struct SimdPack;
template <>
struct SimdPack<double> {
  typedef double type __attribute__((vector_size(16)));
};
template <>
struct SimdPack<float> {
  typedef float type __attribute__((vector_size(16)));
};

/// Eight values, one per switch state of U (eq 10), held in 16-byte packs. Element-wise
/// arithmetic is the scalar IEEE arithmetic, so every bit agrees with the scalar prediction.
template <typename Scalar>
struct CandidateLanes {
  using Pack = typename SimdPack<Scalar>::type;
  static constexpr int kPerPack = static_cast<int>(16 / sizeof(Scalar));
  static constexpr int kPacks = kSwitchStateCount / kPerPack;
  std::array<Pack, kPacks> p;

  Scalar operator[](int u) const { return p[u / kPerPack][u % kPerPack]; }
  void set(int u, Scalar x) { p[u / kPerPack][u % kPerPack] = x; }
};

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

/// What one search found.
template <typename Scalar>
struct SearchOutcome {
  std::array<SwitchIndex, kMaxControlHorizon> sequence{};  ///< best u(k..k+Nu-1) found
  Scalar cost = std::numeric_limits<Scalar>::infinity();   ///< its objective (13)
  bool found = false;             ///< some sequence kept flux and current within limits
  bool budget_exhausted = false;  ///< the node budget ran out before optimality was proved
  std::uint32_t nodes = 0;        ///< prediction steps computed (8 per batched step)
};

template <typename Scalar>
class EnmpcSearch {
 public:
  static constexpr int kLanes = kSwitchStateCount;

  void configure(const EnmpcParams<Scalar>& p) {
    model_ = LimCoefficients<Scalar>::from(p.model);
    const auto voltages = voltage_table(p.vdc);
    for (int u = 0; u < kLanes; ++u) {
      // The same products derivative() forms (eqs 1-2), so the sums round identically.
      drive_alpha_.set(u, model_.voltage_gain * voltages[u].alpha);
      drive_beta_.set(u, model_.voltage_gain * voltages[u].beta);
    }
    nu_ = p.control_horizon;
    n_ = p.predicted_steps();
    for (int j = 0; j < n_; ++j) {
      step_length_[j] = p.Ts * Scalar(p.step_multiples[j]);
      switch (p.integral_prediction) {
        case IntegralPrediction::kScaledByStepLength:
          integral_gain_[j] = p.K * Scalar(p.step_multiples[j]);
          break;
        case IntegralPrediction::kPerStep:
          integral_gain_[j] = p.K;
          break;
        case IntegralPrediction::kFrozen:
          // E-hat(k+1) = E(k) + K (w(k) - v(k)) (eq 14), then held (enmpc_params.hpp).
          integral_gain_[j] = j == 0 ? p.K : Scalar(0);
          break;
      }
    }
    for (int j = 0; j < kMaxControlHorizon; ++j) switch_weight_[j] = p.P[j];
    Q_ = p.Q;
    // The trade-off formulation replaces E-hat by an estimated load (enmpc.hpp): no Pi term.
    Pi_ = p.tradeoff() ? Scalar(0) : p.Pi;
    terminal_weight_ = p.tradeoff() ? p.Q * p.terminal_weight : Scalar(0);
    cost_to_go_time_ = p.cost_to_go_time;
    flux_weight_ = p.tradeoff() ? p.flux_weight : Scalar(0);
    flux_reference_ = p.flux_reference;
    flux_time_ = p.flux_time;
    // Both objectives; skipped at Q_i = 0, so those costs keep their bits (and their speed).
    current_weight_ = p.current_weight;
    copper_loss_ = current_weight_ > Scalar(0);
    // After the control horizon: the last input held (objective 13) or a zero vector (eq 9:
    // 0 V, the same for (0,0,0) and (1,1,1)) with the trade-off formulation.
    zero_tail_ = p.tradeoff();
    tail_alpha_ = zero_tail_ ? CandidateLanes<Scalar>{} : drive_alpha_;
    tail_beta_ = zero_tail_ ? CandidateLanes<Scalar>{} : drive_beta_;
    integral_limit_ = p.integral_limit;
    flux_max_sq_ = p.flux_max * p.flux_max;
    current_max_sq_ = p.current_max * p.current_max;
    index_weight_[nu_ - 1] = 1;
    for (int j = nu_ - 2; j >= 0; --j) index_weight_[j] = index_weight_[j + 1] * kLanes;
  }

  /// Prediction steps an exhaustive, from-scratch enumeration spends: 8^Nu sequences of N.
  std::uint64_t exhaustive_nodes() const {
    std::uint64_t count = 1;
    for (int j = 0; j < nu_; ++j) count *= kLanes;
    return count * static_cast<std::uint64_t>(n_);
  }

  /// Minimises objective (13) from state x0 (at the start of the prediction) with E-hat = E0
  /// and u(k-1) = previous. reference[j] = w at the start of prediction step j, j = 0..N.
  /// `seed` (Nu entries, may be null) is evaluated first to give J_opt a finite start.
  /// With node_budget < kUnlimitedNodes the search may stop early (budget_exhausted).
  SearchOutcome<Scalar> solve(const LimState<Scalar>& x0, Scalar integral0, SwitchIndex previous,
                              const Scalar* reference, Scalar load, const SwitchIndex* seed,
                              std::uint32_t node_budget) {
    reference_ = reference;
    load_ = load;
    // w extrapolated over T_c along the slope of the last prediction step (terminal cost).
    terminal_reference_ = reference[n_] + cost_to_go_time_ * ((reference[n_] - reference[n_ - 1]) /
                                                              step_length_[n_ - 1]);
    budget_ = node_budget;
    out_ = SearchOutcome<Scalar>{};
    // With J_opt = infinity no index is below 0, so an infeasible (infinite) cost never
    // counts as an improvement.
    best_index_ = 0;
    if (seed != nullptr && nu_ > 1) evaluate_seed(x0, integral0, previous, seed);

    Node root;
    root.x = x0;
    root.cost = Scalar(0);
    root.previous = previous;
    root.index = 0;
    // E-hat(k+1) = E(k) + K (w(k) - v(k)) and v(k+1) involve no input (eqs 5, 14).
    root.integral_next =
        integrate_clamped(integral0, integral_gain_[0] * (reference[0] - x0.v), integral_limit_);
    root.speed_next = next_speed(x0, step_length_[0]);
    root.stage_cost_next = stage_cost(root.speed_next, reference[1], root.integral_next);
    if (nu_ == 1) {
      last_free_batch(root);
    } else {
      expand(0, root);
    }
    return out_;
  }

 private:
  /// A node at depth d: inputs u(k..k+d-1) chosen, state x(k+d) predicted.
  struct Node {
    LimState<Scalar> x;
    Scalar cost;             ///< J after steps 1..d, in Algorithm 1's order
    Scalar integral_next;    ///< E-hat(k+d+1), fixed by x(k+d) (eq 14)
    Scalar speed_next;       ///< v-hat(k+d+1), fixed by x(k+d) (eq 5, forward Euler)
    Scalar stage_cost_next;  ///< Q e(k+d+1)^2 + Pi E-hat(k+d+1)^2, the same for every child
    SwitchIndex previous;    ///< u(k+d-1)
    std::uint32_t index;     ///< lexicographic index of the chosen prefix, later inputs 0
  };

  /// v at the end of a step of length dt from x: exactly euler_step(...).v (eq 5).
  Scalar next_speed(const LimState<Scalar>& x, Scalar dt) const {
    return x.v + dt * speed_rate(model_, electromagnetic_force(model_, x), x.v, load_);  // eq 5
  }

  /// The part of objective (13) at one predicted instant that does not count switchings.
  Scalar stage_cost(Scalar speed, Scalar w, Scalar integral) const {
    const Scalar speed_error = speed - w;
    return Q_ * speed_error * speed_error + Pi_ * integral * integral;  // objective 13
  }

  /// Q_i |i_s|^2 at one predicted instant from the squared current magnitude: written as
  /// Q_i |i_s| |i_s| with |i_s| = sqrt(i_alpha^2 + i_beta^2), LimState::current_magnitude(),
  /// the generic search's expression, so both searches agree bit for bit (copper loss).
  Scalar copper_loss(Scalar current_sq) const {
    const Scalar magnitude = std::sqrt(current_sq);
    return current_weight_ * magnitude * magnitude;
  }

  bool has_terminal_cost() const {
    return terminal_weight_ > Scalar(0) || flux_weight_ > Scalar(0);
  }

  /// The cost-to-go of the trade-off formulation at x(k+N): Q_T times the square of the speed
  /// error extrapolated over T_c with the predicted acceleration (eq 5), plus Q_lambda times
  /// the square of the magnitude error of the flux extrapolated over T_lambda (eqs 3-4).
  Scalar terminal_cost(Scalar i_alpha, Scalar i_beta, Scalar lambda_alpha, Scalar lambda_beta,
                       Scalar v) const {
    const Scalar force =
        electromagnetic_force(model_, i_alpha, i_beta, lambda_alpha, lambda_beta);  // eq 6
    const Scalar acceleration = speed_rate(model_, force, v, load_);                // eq 5
    const Scalar error = v + cost_to_go_time_ * acceleration - terminal_reference_;
    const Scalar ahead_alpha =
        lambda_alpha +
        flux_time_ * flux_rate_alpha(model_, i_alpha, lambda_alpha, lambda_beta, v);  // eq 3
    const Scalar ahead_beta =
        lambda_beta +
        flux_time_ * flux_rate_beta(model_, i_beta, lambda_alpha, lambda_beta, v);  // eq 4
    const Scalar flux_error =
        std::sqrt(ahead_alpha * ahead_alpha + ahead_beta * ahead_beta) - flux_reference_;
    return terminal_weight_ * error * error + flux_weight_ * flux_error * flux_error;
  }

  /// Can a sequence whose cost is at least `bound` and whose index is at least `index` still
  /// beat the incumbent under the (cost, index) order?
  bool may_improve(Scalar bound, std::uint32_t index) const {
    return bound < out_.cost || (bound == out_.cost && index < best_index_);
  }

  void offer(Scalar cost, std::uint32_t index,
             const std::array<SwitchIndex, kMaxControlHorizon>& sequence) {
    if (cost < out_.cost || (cost == out_.cost && index < best_index_)) {
      out_.cost = cost;
      out_.sequence = sequence;
      out_.found = true;
      best_index_ = index;
    }
  }

  bool spend(std::uint32_t nodes) {
    if (budget_ != kUnlimitedNodes && out_.nodes + nodes > budget_) {
      out_.budget_exhausted = true;
      return false;
    }
    out_.nodes += nodes;
    return true;
  }

  /// Algorithm 1 for one given sequence: the seed of J_opt.
  void evaluate_seed(const LimState<Scalar>& x0, Scalar integral0, SwitchIndex previous,
                     const SwitchIndex* seed) {
    if (!spend(static_cast<std::uint32_t>(n_))) return;
    std::array<SwitchIndex, kMaxControlHorizon> sequence{};
    std::uint32_t index = 0;
    for (int j = 0; j < nu_; ++j) {
      sequence[j] = seed[j] < kLanes ? seed[j] : kZeroLow;
      index += sequence[j] * index_weight_[j];
    }
    LimState<Scalar> x = x0;
    Scalar integral = integral0, cost = Scalar(0);
    SwitchIndex prev = previous;
    for (int j = 0; j < n_; ++j) {
      const SwitchIndex u = j < nu_ ? sequence[j] : (zero_tail_ ? kZeroLow : prev);
      if (j < nu_) cost += switch_weight_[j] * Scalar(kTransitionTable[prev][u]);
      integral = integrate_clamped(integral, integral_gain_[j] * (reference_[j] - x.v),
                                   integral_limit_);  // eq 14
      const Scalar speed = next_speed(x, step_length_[j]);
      x = predict(x, u, step_length_[j]);
      x.v = speed;
      if (violates(x)) return;
      Scalar stage = stage_cost(x.v, reference_[j + 1], integral);
      if (copper_loss_) stage += copper_loss(x.i_alpha * x.i_alpha + x.i_beta * x.i_beta);
      cost += stage;
      prev = u;
    }
    if (has_terminal_cost())
      cost += terminal_cost(x.i_alpha, x.i_beta, x.lambda_alpha, x.lambda_beta, x.v);
    offer(cost, index, sequence);
  }

  /// euler_step(model, x, V(u), load, dt) written out so the flux part can be shared; the
  /// expressions are derivative()'s (eqs 1-4), so every bit agrees.
  LimState<Scalar> predict(const LimState<Scalar>& x, SwitchIndex u, Scalar dt) const {
    LimState<Scalar> next;
    next.i_alpha = x.i_alpha + dt * (current_rate_alpha_free(model_, x.i_alpha, x.lambda_alpha,
                                                             x.lambda_beta, x.v) +
                                     drive_alpha_[u]);  // eq 1
    next.i_beta = x.i_beta + dt * (current_rate_beta_free(model_, x.i_beta, x.lambda_alpha,
                                                          x.lambda_beta, x.v) +
                                   drive_beta_[u]);  // eq 2
    next.lambda_alpha =
        x.lambda_alpha + dt * flux_rate_alpha(model_, x.i_alpha, x.lambda_alpha, x.lambda_beta,
                                              x.v);  // eq 3
    next.lambda_beta =
        x.lambda_beta + dt * flux_rate_beta(model_, x.i_beta, x.lambda_alpha, x.lambda_beta,
                                            x.v);  // eq 4
    next.v = x.v;                                  // replaced by the caller with next_speed()
    return next;
  }

  bool violates(const LimState<Scalar>& x) const {
    const Scalar flux_sq = x.lambda_alpha * x.lambda_alpha + x.lambda_beta * x.lambda_beta;
    const Scalar current_sq = x.i_alpha * x.i_alpha + x.i_beta * x.i_beta;
    return !(flux_sq <= flux_max_sq_) || !(current_sq <= current_max_sq_);  // NaN violates
  }

  /// A node whose children are free inputs with free inputs after them (depth < Nu-1).
  void expand(int depth, const Node& node) {
    if (!spend(kLanes)) return;
    const Scalar dt = step_length_[depth];
    const LimState<Scalar>& x = node.x;
    // The parts of eqs 1-4 that do not depend on u(k+depth).
    const Scalar free_alpha =
        current_rate_alpha_free(model_, x.i_alpha, x.lambda_alpha, x.lambda_beta, x.v);  // eq 1
    const Scalar free_beta =
        current_rate_beta_free(model_, x.i_beta, x.lambda_alpha, x.lambda_beta, x.v);  // eq 2
    LimState<Scalar> next;
    next.lambda_alpha =
        x.lambda_alpha + dt * flux_rate_alpha(model_, x.i_alpha, x.lambda_alpha, x.lambda_beta,
                                              x.v);  // eq 3
    next.lambda_beta =
        x.lambda_beta + dt * flux_rate_beta(model_, x.i_beta, x.lambda_alpha, x.lambda_beta,
                                            x.v);  // eq 4
    next.v = node.speed_next;
    const Scalar flux_sq =
        next.lambda_alpha * next.lambda_alpha + next.lambda_beta * next.lambda_beta;
    if (!(flux_sq <= flux_max_sq_)) return;  // every child breaks the flux limit

    const int child_depth = depth + 1;
    const Scalar child_integral = integrate_clamped(
        node.integral_next, integral_gain_[child_depth] * (reference_[child_depth] - next.v),
        integral_limit_);  // eq 14
    const Scalar child_dt = step_length_[child_depth];
    const Scalar w_after = reference_[child_depth + 1];

    std::array<Node, kLanes> children;
    std::array<Scalar, kLanes> bound;
    std::array<std::uint8_t, kLanes> order;
    int count = 0;
    for (int u = 0; u < kLanes; ++u) {
      Node& child = children[u];
      child.x = next;
      child.x.i_alpha = x.i_alpha + dt * (free_alpha + drive_alpha_[u]);  // eq 1
      child.x.i_beta = x.i_beta + dt * (free_beta + drive_beta_[u]);      // eq 2
      const Scalar current_sq = child.x.i_alpha * child.x.i_alpha + child.x.i_beta * child.x.i_beta;
      if (!(current_sq <= current_max_sq_)) continue;
      const auto input = static_cast<SwitchIndex>(u);
      child.cost = node.cost + switch_weight_[depth] * Scalar(kTransitionTable[node.previous][u]);
      // Objective 13 at k+depth+1, with the copper loss of the child's current.
      child.cost +=
          copper_loss_ ? node.stage_cost_next + copper_loss(current_sq) : node.stage_cost_next;
      child.previous = input;
      child.index = node.index + static_cast<std::uint32_t>(u) * index_weight_[depth];
      child.integral_next = child_integral;
      child.speed_next = next_speed(child.x, child_dt);
      child.stage_cost_next = stage_cost(child.speed_next, w_after, child_integral);
      // Every completion adds at least the (input-independent) next stage cost.
      bound[u] = child.cost + child.stage_cost_next;
      bound[u] += integral_bound(child_depth + 2, child_integral, child.speed_next);
      if (!may_improve(bound[u], child.index)) continue;
      // Insertion by (bound, index): cheapest first, ties in U order.
      int slot = count++;
      while (slot > 0 && bound[order[slot - 1]] > bound[u]) {
        order[slot] = order[slot - 1];
        --slot;
      }
      order[slot] = static_cast<std::uint8_t>(u);
    }
    for (int i = 0; i < count; ++i) {
      const int u = order[i];
      if (!may_improve(bound[u], children[u].index)) continue;
      if (child_depth == nu_ - 1) {
        last_free_batch(children[u]);
      } else {
        expand(child_depth, children[u]);
      }
      if (out_.budget_exhausted) return;
    }
  }

  using Lanes = CandidateLanes<Scalar>;
  using Pack = typename Lanes::Pack;
  static constexpr int kPacks = Lanes::kPacks;

  /// copper_loss() lane by lane (sqrt has no vector operator; the same IEEE sqrt per lane).
  Pack copper_loss(Pack current_sq) const {
    Pack magnitude = current_sq;
    for (int l = 0; l < Lanes::kPerPack; ++l) magnitude[l] = std::sqrt(magnitude[l]);
    return current_weight_ * magnitude * magnitude;
  }

  /// Pi E-hat(k+j)^2 for the E-hat that speed v at k+j-1 leads to: a lower bound of the stage
  /// cost at k+j, known one step before that stage's speed (eq 14 lags the speed by a step).
  Scalar integral_bound(int j, Scalar integral, Scalar speed) const {
    if (j > n_) return Scalar(0);
    const Scalar next =
        integrate_clamped(integral, integral_gain_[j - 1] * (reference_[j - 1] - speed),
                          integral_limit_);  // eq 14
    return Pi_ * next * next;
  }

  /// The last free input u(k+Nu-1) and the steps that hold it, for all 8 candidates at once,
  /// lane u holding candidate u; the loops over packs compile to branch-free SIMD. Each lane
  /// carries v-hat and the stage cost of the step after its state (both fixed by the state,
  /// eq 5), so a lane's bound is its cost plus that stage plus the Pi E^2 of the one after.
  void last_free_batch(const Node& node) {
    const int depth = nu_ - 1;
    if (!spend(kLanes)) return;
    const Scalar infinity = std::numeric_limits<Scalar>::infinity();
    const Pack inf = Pack{} + infinity;
    const Pack limit = Pack{} + integral_limit_;
    // State x(k+j) per lane, v-hat(k+j+1) and E-hat(k+j+1) (fixed by x(k+j)), J so far.
    Lanes ia, ib, la, lb, v, v_next, integral_next, cost;
    {
      const Scalar dt = step_length_[depth];
      const LimState<Scalar>& x = node.x;
      const Scalar free_alpha =
          current_rate_alpha_free(model_, x.i_alpha, x.lambda_alpha, x.lambda_beta, x.v);  // 1
      const Scalar free_beta =
          current_rate_beta_free(model_, x.i_beta, x.lambda_alpha, x.lambda_beta, x.v);  // 2
      const Scalar next_la =
          x.lambda_alpha + dt * flux_rate_alpha(model_, x.i_alpha, x.lambda_alpha, x.lambda_beta,
                                                x.v);  // eq 3
      const Scalar next_lb =
          x.lambda_beta + dt * flux_rate_beta(model_, x.i_beta, x.lambda_alpha, x.lambda_beta,
                                              x.v);  // eq 4
      const Scalar flux_sq = next_la * next_la + next_lb * next_lb;
      if (!(flux_sq <= flux_max_sq_)) return;
      Lanes switching;
      for (int u = 0; u < kLanes; ++u)
        switching.set(u, switch_weight_[depth] * Scalar(kTransitionTable[node.previous][u]));
      for (int k = 0; k < kPacks; ++k) {
        ia.p[k] = x.i_alpha + dt * (free_alpha + drive_alpha_.p[k]);  // eq 1
        ib.p[k] = x.i_beta + dt * (free_beta + drive_beta_.p[k]);     // eq 2
        la.p[k] = Pack{} + next_la;
        lb.p[k] = Pack{} + next_lb;
        v.p[k] = Pack{} + node.speed_next;
        integral_next.p[k] = Pack{} + node.integral_next;
        Pack c = node.cost + switching.p[k];
        const Pack current_sq = ia.p[k] * ia.p[k] + ib.p[k] * ib.p[k];
        if (copper_loss_) {
          c += node.stage_cost_next + copper_loss(current_sq);  // objective 13 at k+Nu, Q_i
        } else {
          c += node.stage_cost_next;  // objective 13 at k+Nu
        }
        cost.p[k] = current_sq <= current_max_sq_ ? c : inf;
      }
    }
    // Steps j = Nu .. N-1 hold u; lanes enter step j with x(k+j), v-hat(k+j), E-hat(k+j).
    for (int j = depth + 1; j < n_; ++j) {
      const Scalar dt = step_length_[j];
      const Scalar w_now = reference_[j], w_next = reference_[j + 1];
      const Scalar gain_now = integral_gain_[j];
      const bool has_after = j + 1 < n_;
      const Scalar gain_next = has_after ? integral_gain_[j + 1] : Scalar(0);
      Lanes bound;
      const bool prune = out_.found;  // without an incumbent (Nu = 1) nothing can be cut
      for (int k = 0; k < kPacks; ++k) {
        // v-hat(k+j+1) from x(k+j) (eq 5) and E-hat(k+j+1) from v(k+j) (eq 14): the stage
        // cost at k+j+1 is known before x(k+j+1) is.
        const Pack force =
            electromagnetic_force(model_, ia.p[k], ib.p[k], la.p[k], lb.p[k]);  // eq 6
        const Pack dv = speed_rate(model_, force, v.p[k], load_);               // eq 5
        v_next.p[k] = v.p[k] + dt * dv;
        const Pack e_raw = integral_next.p[k] + gain_now * (w_now - v.p[k]);  // eq 14
        const Pack e_next = e_raw > limit ? limit : (e_raw < -limit ? -limit : e_raw);
        integral_next.p[k] = e_next;
        const Pack speed_error = v_next.p[k] - w_next;
        stage_.p[k] = Q_ * speed_error * speed_error + Pi_ * e_next * e_next;  // obj. 13
      }
      if (prune) {
        for (int k = 0; k < kPacks; ++k) {
          Pack lower = cost.p[k] + stage_.p[k];
          if (has_after) {
            const Pack e_raw_after = integral_next.p[k] + gain_next * (w_next - v_next.p[k]);
            const Pack e_after =
                e_raw_after > limit ? limit : (e_raw_after < -limit ? -limit : e_raw_after);
            lower = lower + Pi_ * e_after * e_after;  // eq 14 one step on
          }
          bound.p[k] = lower;
        }
        if (!any_may_improve(bound, node.index)) return;
      }
      if (!spend(kLanes)) return;
      for (int k = 0; k < kPacks; ++k) {
        Pack& i_a = ia.p[k];
        Pack& i_b = ib.p[k];
        Pack& l_a = la.p[k];
        Pack& l_b = lb.p[k];
        // The held input's voltage, or 0 V after the horizon (trade-off formulation).
        const Pack dia =
            current_rate_alpha_free(model_, i_a, l_a, l_b, v.p[k]) + tail_alpha_.p[k];  // eq 1
        const Pack dib =
            current_rate_beta_free(model_, i_b, l_a, l_b, v.p[k]) + tail_beta_.p[k];  // eq 2
        const Pack dla = flux_rate_alpha(model_, i_a, l_a, l_b, v.p[k]);              // eq 3
        const Pack dlb = flux_rate_beta(model_, i_b, l_a, l_b, v.p[k]);               // eq 4
        i_a = i_a + dt * dia;
        i_b = i_b + dt * dib;
        l_a = l_a + dt * dla;
        l_b = l_b + dt * dlb;
        v.p[k] = v_next.p[k];
        const Pack current_sq = i_a * i_a + i_b * i_b;
        // The stage at k+j+1; its copper loss needs the current just predicted.
        const Pack c = copper_loss_ ? cost.p[k] + (stage_.p[k] + copper_loss(current_sq))
                                    : cost.p[k] + stage_.p[k];
        const auto within =
            (l_a * l_a + l_b * l_b <= flux_max_sq_) & (current_sq <= current_max_sq_);
        cost.p[k] = within ? c : inf;
      }
    }
    if (has_terminal_cost())
      for (int u = 0; u < kLanes; ++u)
        if (cost[u] < infinity)
          cost.set(u, cost[u] + terminal_cost(ia[u], ib[u], la[u], lb[u], v[u]));
    order_zero_vectors(node.previous, depth, cost);
    std::array<SwitchIndex, kMaxControlHorizon> sequence{};
    decode_prefix(node.index, depth, sequence);
    for (int u = 0; u < kLanes; ++u) {
      if (!(cost[u] < infinity)) continue;
      const std::uint32_t index = node.index + static_cast<std::uint32_t>(u);
      sequence[depth] = static_cast<SwitchIndex>(u);
      offer(cost[u], index, sequence);
    }
  }

  /// (0,0,0) and (1,1,1) share one prediction (eq 9) and hold it to the end, so exactly their
  /// costs differ by their switching terms alone. In float an objective near 1e7 (Pi E^2 with
  /// E ~ 100 under load at low speed) has an ulp near 1, the size of P_j: where rounding erased
  /// or inverted that difference, the one with more transitions is made the dearer again.
  /// Double resolves the difference, so this never changes a double decision or cost.
  void order_zero_vectors(SwitchIndex previous, int depth, Lanes& cost) const {
    const Scalar infinity = std::numeric_limits<Scalar>::infinity();
    const Scalar low = cost[kZeroLow], high = cost[kZeroHigh];
    if (!(low < infinity) || !(high < infinity)) return;
    const Scalar low_switching =
        switch_weight_[depth] * Scalar(kTransitionTable[previous][kZeroLow]);
    const Scalar high_switching =
        switch_weight_[depth] * Scalar(kTransitionTable[previous][kZeroHigh]);
    if (low_switching < high_switching && !(low < high))
      cost.set(kZeroHigh, std::nextafter(low, infinity));
    else if (high_switching < low_switching && !(high < low))
      cost.set(kZeroLow, std::nextafter(high, infinity));
  }

  bool any_may_improve(const Lanes& cost, std::uint32_t base) const {
    bool any = false;
    for (int u = 0; u < kLanes; ++u)
      any |= may_improve(cost[u], base + static_cast<std::uint32_t>(u));
    return any;
  }

  void decode_prefix(std::uint32_t index, int depth,
                     std::array<SwitchIndex, kMaxControlHorizon>& sequence) const {
    for (int j = 0; j < depth; ++j)
      sequence[j] = static_cast<SwitchIndex>((index / index_weight_[j]) % kLanes);
  }

  // Fixed by configure().
  LimCoefficients<Scalar> model_{};
  CandidateLanes<Scalar> drive_alpha_{}, drive_beta_{};      ///< V/(sigma Ls) [A/s] (eqs 1-2)
  std::array<Scalar, kMaxPredictionSteps> step_length_{};    ///< [s]
  std::array<Scalar, kMaxPredictionSteps> integral_gain_{};  ///< K per prediction step (eq 14)
  std::array<Scalar, kMaxControlHorizon> switch_weight_{};   ///< P_j (objective 13)
  std::array<std::uint32_t, kMaxControlHorizon> index_weight_{};
  Scalar Q_{}, Pi_{}, integral_limit_{}, flux_max_sq_{}, current_max_sq_{};
  Scalar terminal_weight_{};  ///< Q_T = Q x terminal_weight, 0 with the paper's objective
  Scalar cost_to_go_time_{};  ///< T_c [s]
  Scalar flux_weight_{};      ///< Q_lambda [1/Wb^2], 0 with the paper's objective
  Scalar flux_reference_{};   ///< lambda* [Wb]
  Scalar flux_time_{};        ///< T_lambda [s]
  Scalar current_weight_{};   ///< Q_i [1/A^2]: copper-loss weight, both objectives
  bool copper_loss_ = false;  ///< Q_i > 0
  bool zero_tail_ = false;    ///< a zero vector after the control horizon
  CandidateLanes<Scalar> tail_alpha_{}, tail_beta_{};  ///< drive after the horizon [A/s]
  int nu_ = 1, n_ = 4;

  // Scratch of one search.
  const Scalar* reference_ = nullptr;
  Scalar load_{};
  Scalar terminal_reference_{};  ///< w(k+N) + T_c dw/dt [m/s]
  std::uint32_t budget_ = kUnlimitedNodes;
  std::uint32_t best_index_ = 0;
  SearchOutcome<Scalar> out_{};
  CandidateLanes<Scalar> stage_{};  ///< stage cost per lane of the step being taken
};

}  // namespace enmpc
