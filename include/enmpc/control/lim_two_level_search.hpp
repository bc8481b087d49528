#pragma once
/// @file
/// Exact branch-and-bound search of objective (13) for the LIM (eqs 1-7) on the two-level
/// inverter (eqs 8-10) over the switch sequences of the control horizon (Section III,
/// Algorithm 1), fast enough for Nu = 5 inside one sampling period: the specialisation of
/// EnmpcSearch for LimMachine x TwoLevelConverter (enmpc_search.hpp); generic_search.hpp is
/// the primary template. It also runs the trade-off formulation (studies/tradeoff/README.md).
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
#include "enmpc/control/search_incumbent.hpp"
#include "enmpc/error.hpp"
#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "enmpc/model/lim_dynamics.hpp"
#include "enmpc/model/lim_machine.hpp"

namespace enmpc {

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

template <typename ScalarT>
class LimTwoLevelSearch {
 public:
  using Scalar = ScalarT;
  using MachineState = LimState<Scalar>;
  using ConverterState = typename TwoLevelConverter<Scalar>::State;
  static constexpr int kLanes = kSwitchStateCount;

  /// Uses p's horizon, schedule, weights, limits and eq (14) settings, the machine's
  /// coefficients (eqs 1-7) and the converter's voltages (eq 9).
  Error configure(const EnmpcParams<Scalar>& p, const LimMachine<Scalar>& machine,
                  const TwoLevelConverter<Scalar>& converter) {
    if (const Error e = p.validate(); e != Error::kNone) return e;
    model_ = machine.coefficients();
    for (int u = 0; u < kLanes; ++u) {
      // The same products derivative() forms (eqs 1-2), so the sums round identically.
      const AlphaBeta<Scalar> voltage = converter.voltage(static_cast<SwitchIndex>(u), {});
      drive_alpha_.set(u, model_.voltage_gain * voltage.alpha);
      drive_beta_.set(u, model_.voltage_gain * voltage.beta);
    }
    nu_ = p.control_horizon;
    n_ = p.predicted_steps();
    steps_ = PredictionSteps<Scalar>(p);
    Q_ = p.Q;
    // The trade-off formulation replaces E-hat by an estimated load (enmpc.hpp): no Pi term.
    Pi_ = p.integral_weight();
    const TradeoffObjective<Scalar>* tradeoff = p.tradeoff_objective();
    // Objective (13) has a terminal flux term only with the loss-minimising flux reference.
    flux_weight_ = p.terminal_flux_weight();
    flux_reference_ = tradeoff ? tradeoff->flux_reference : Scalar(0);
    // Both objectives; skipped at Q_i = 0, so those costs keep their bits (and their speed).
    current_weight_ = p.current_weight;
    copper_loss_ = current_weight_ > Scalar(0);
    // After the control horizon: the last input held (objective 13) or a zero vector (eq 9:
    // 0 V, the same for (0,0,0) and (1,1,1)) with the trade-off formulation.
    zero_tail_ = p.tradeoff();
    tail_alpha_ = zero_tail_ ? CandidateLanes<Scalar>{} : drive_alpha_;
    tail_beta_ = zero_tail_ ? CandidateLanes<Scalar>{} : drive_beta_;
    integral_limit_ = p.integral_limit();
    flux_max_ = p.flux_max;
    current_max_ = p.current_max;
    flux_max_sq_ = p.flux_max * p.flux_max;
    current_max_sq_ = p.current_max * p.current_max;
    index_weight_[nu_ - 1] = 1;
    for (int j = nu_ - 2; j >= 0; --j) index_weight_[j] = index_weight_[j + 1] * kLanes;
    return Error::kNone;
  }

  /// lambda* of the terminal flux term from now on [Wb] (the loss-minimising reference).
  void set_flux_reference(Scalar flux) { flux_reference_ = flux; }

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
  SearchOutcome<Scalar> solve(const LimState<Scalar>& x0, const ConverterState&, Scalar integral0,
                              SwitchIndex previous, const Scalar* reference, Scalar load,
                              const SwitchIndex* seed, std::uint32_t node_budget) {
    begin(reference, load);
    incumbent_.start(node_budget);
    if (seed != nullptr && nu_ > 1) evaluate_seed(x0, integral0, previous, seed);

    Node root;
    root.x = x0;
    root.cost = Scalar(0);
    root.previous = previous;
    root.index = 0;
    // E-hat(k+1) = E(k) + K (w(k) - v(k)) and v(k+1) involve no input (eqs 5, 14).
    root.integral_next = integrate_clamped(
        integral0, steps_.integral_gain[0] * (reference[0] - x0.v), integral_limit_);
    root.speed_next = next_speed(x0, steps_.length[0]);
    root.stage_cost_next = stage_cost(root.speed_next, reference[1], root.integral_next);
    if (nu_ == 1) {
      last_free_batch(root);
    } else {
      expand(0, root);
    }
    return incumbent_.outcome();
  }

  /// One sequence (Nu entries) predicted over the whole horizon exactly as the search
  /// predicts it: its cost with every step added, its worst violation and whether the search
  /// would keep it. Where `feasible`, the cost is the one solve() compares.
  SequenceScore<Scalar> score(const LimState<Scalar>& x0, const ConverterState&, Scalar integral0,
                              SwitchIndex previous, const Scalar* reference, Scalar load,
                              const SwitchIndex* sequence) {
    begin(reference, load);
    return score_of<true>(x0, integral0, previous, sequence);
  }

 private:
  void begin(const Scalar* reference, Scalar load) {
    reference_ = reference;
    load_ = load;
  }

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

  bool has_terminal_cost() const { return flux_weight_ > Scalar(0); }

  /// The terminal flux term at x(k+N) (trade-off formulation, or either objective with the
  /// loss-minimising flux reference): Q_lambda (|lambda(k+N)| - lambda*)^2.
  Scalar terminal_cost(Scalar lambda_alpha, Scalar lambda_beta) const {
    const Scalar flux_error =
        std::sqrt(lambda_alpha * lambda_alpha + lambda_beta * lambda_beta) - flux_reference_;
    return flux_weight_ * flux_error * flux_error;
  }

  /// One sequence, term by term in the search's order (Algorithm 1 for one sequence). kWhole:
  /// every step is predicted and the worst violation kept (the infeasibility policy's scan);
  /// else the first broken limit ends it with an infinite cost (the seed).
  template <bool kWhole>
  SequenceScore<Scalar> score_of(const LimState<Scalar>& x0, Scalar integral0, SwitchIndex previous,
                                 const SwitchIndex* sequence) const {
    SequenceScore<Scalar> out;
    LimState<Scalar> x = x0;
    Scalar integral = integral0, cost = Scalar(0), violation = Scalar(0);
    bool feasible = true;
    SwitchIndex prev = previous;
    for (int j = 0; j < n_; ++j) {
      const SwitchIndex u = j < nu_ ? (sequence[j] < kLanes ? sequence[j] : kZeroLow)
                                    : (zero_tail_ ? kZeroLow : prev);
      if (j < nu_) cost += steps_.switch_weight[j] * Scalar(kTransitionTable[prev][u]);
      integral = integrate_clamped(integral, steps_.integral_gain[j] * (reference_[j] - x.v),
                                   integral_limit_);  // eq 14
      const Scalar speed = next_speed(x, steps_.length[j]);
      x = predict(x, u, steps_.length[j]);
      x.v = speed;
      if (violates(x)) {
        feasible = false;
        if constexpr (!kWhole) return out;
      }
      if constexpr (kWhole)
        violation = std::fmax(violation, std::fmax(x.flux_magnitude() / flux_max_,
                                                   x.current_magnitude() / current_max_));
      Scalar stage = stage_cost(x.v, reference_[j + 1], integral);
      if (copper_loss_) stage += copper_loss(x.i_alpha * x.i_alpha + x.i_beta * x.i_beta);
      cost += stage;
      prev = u;
    }
    if (has_terminal_cost()) cost += terminal_cost(x.lambda_alpha, x.lambda_beta);
    out.cost = cost;
    out.violation = violation;
    out.feasible = feasible;
    return out;
  }

  /// The seed of J_opt: the shifted previous optimum, offered if it keeps the limits.
  void evaluate_seed(const LimState<Scalar>& x0, Scalar integral0, SwitchIndex previous,
                     const SwitchIndex* seed) {
    if (!incumbent_.spend(static_cast<std::uint32_t>(n_))) return;
    std::array<SwitchIndex, kMaxControlHorizon> sequence{};
    std::uint32_t index = 0;
    for (int j = 0; j < nu_; ++j) {
      sequence[j] = seed[j] < kLanes ? seed[j] : kZeroLow;
      index += sequence[j] * index_weight_[j];
    }
    const SequenceScore<Scalar> s = score_of<false>(x0, integral0, previous, sequence.data());
    if (s.feasible) incumbent_.offer(s.cost, index, sequence);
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
    const AlphaBeta<Scalar> flux = next_flux(x, dt);
    next.lambda_alpha = flux.alpha;
    next.lambda_beta = flux.beta;
    next.v = x.v;  // replaced by the caller with next_speed()
    return next;
  }

  /// The secondary flux at the end of a step of length dt from x: independent of the input
  /// (forward Euler of eqs 3-4), so shared by every child of a node.
  AlphaBeta<Scalar> next_flux(const LimState<Scalar>& x, Scalar dt) const {
    return {x.lambda_alpha +
                dt * flux_rate_alpha(model_, x.i_alpha, x.lambda_alpha, x.lambda_beta, x.v),  // 3
            x.lambda_beta +
                dt * flux_rate_beta(model_, x.i_beta, x.lambda_alpha, x.lambda_beta, x.v)};  // 4
  }

  bool violates(const LimState<Scalar>& x) const {
    const Scalar flux_sq = x.lambda_alpha * x.lambda_alpha + x.lambda_beta * x.lambda_beta;
    const Scalar current_sq = x.i_alpha * x.i_alpha + x.i_beta * x.i_beta;
    return !(flux_sq <= flux_max_sq_) || !(current_sq <= current_max_sq_);  // NaN violates
  }

  /// A node whose children are free inputs with free inputs after them (depth < Nu-1).
  void expand(int depth, const Node& node) {
    if (!incumbent_.spend(kLanes)) return;
    const Scalar dt = steps_.length[depth];
    const LimState<Scalar>& x = node.x;
    // The parts of eqs 1-4 that do not depend on u(k+depth).
    const Scalar free_alpha =
        current_rate_alpha_free(model_, x.i_alpha, x.lambda_alpha, x.lambda_beta, x.v);  // eq 1
    const Scalar free_beta =
        current_rate_beta_free(model_, x.i_beta, x.lambda_alpha, x.lambda_beta, x.v);  // eq 2
    LimState<Scalar> next;
    const AlphaBeta<Scalar> flux = next_flux(x, dt);  // eqs 3-4
    next.lambda_alpha = flux.alpha;
    next.lambda_beta = flux.beta;
    next.v = node.speed_next;
    const Scalar flux_sq =
        next.lambda_alpha * next.lambda_alpha + next.lambda_beta * next.lambda_beta;
    if (!(flux_sq <= flux_max_sq_)) return;  // every child breaks the flux limit

    const int child_depth = depth + 1;
    const Scalar child_integral = integrate_clamped(
        node.integral_next, steps_.integral_gain[child_depth] * (reference_[child_depth] - next.v),
        integral_limit_);  // eq 14
    const Scalar child_dt = steps_.length[child_depth];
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
      child.cost =
          node.cost + steps_.switch_weight[depth] * Scalar(kTransitionTable[node.previous][u]);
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
      if (!incumbent_.may_improve(bound[u], child.index)) continue;
      insert_by_bound(order, count, bound, u);  // cheapest first, ties in U order
    }
    for (int i = 0; i < count; ++i) {
      const int u = order[i];
      if (!incumbent_.may_improve(bound[u], children[u].index)) continue;
      if (child_depth == nu_ - 1) {
        last_free_batch(children[u]);
      } else {
        expand(child_depth, children[u]);
      }
      if (incumbent_.exhausted()) return;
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
        integrate_clamped(integral, steps_.integral_gain[j - 1] * (reference_[j - 1] - speed),
                          integral_limit_);  // eq 14
    return Pi_ * next * next;
  }

  /// The last free input u(k+Nu-1) and the steps that hold it, for all 8 candidates at once,
  /// lane u holding candidate u; the loops over packs compile to branch-free SIMD. Each lane
  /// carries v-hat and the stage cost of the step after its state (both fixed by the state,
  /// eq 5), so a lane's bound is its cost plus that stage plus the Pi E^2 of the one after.
  void last_free_batch(const Node& node) {
    const int depth = nu_ - 1;
    if (!incumbent_.spend(kLanes)) return;
    const Scalar infinity = std::numeric_limits<Scalar>::infinity();
    const Pack inf = Pack{} + infinity;
    const Pack limit = Pack{} + integral_limit_;
    // State x(k+j) per lane, v-hat(k+j+1) and E-hat(k+j+1) (fixed by x(k+j)), J so far.
    Lanes ia, ib, la, lb, v, v_next, integral_next, cost;
    {
      const Scalar dt = steps_.length[depth];
      const LimState<Scalar>& x = node.x;
      const Scalar free_alpha =
          current_rate_alpha_free(model_, x.i_alpha, x.lambda_alpha, x.lambda_beta, x.v);  // 1
      const Scalar free_beta =
          current_rate_beta_free(model_, x.i_beta, x.lambda_alpha, x.lambda_beta, x.v);  // 2
      const AlphaBeta<Scalar> flux = next_flux(x, dt);                                   // eqs 3-4
      const Scalar next_la = flux.alpha, next_lb = flux.beta;
      const Scalar flux_sq = next_la * next_la + next_lb * next_lb;
      if (!(flux_sq <= flux_max_sq_)) return;
      Lanes switching;
      for (int u = 0; u < kLanes; ++u)
        switching.set(u, steps_.switch_weight[depth] * Scalar(kTransitionTable[node.previous][u]));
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
      const Scalar dt = steps_.length[j];
      const Scalar w_now = reference_[j], w_next = reference_[j + 1];
      const Scalar gain_now = steps_.integral_gain[j];
      const bool has_after = j + 1 < n_;
      const Scalar gain_next = has_after ? steps_.integral_gain[j + 1] : Scalar(0);
      Lanes bound;
      const bool prune = incumbent_.found();  // without an incumbent (Nu = 1) nothing can be cut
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
      if (!incumbent_.spend(kLanes)) return;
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
        if (cost[u] < infinity) cost.set(u, cost[u] + terminal_cost(la[u], lb[u]));
    order_zero_vectors(node.previous, depth, cost);
    std::array<SwitchIndex, kMaxControlHorizon> sequence{};
    decode_prefix(node.index, depth, sequence);
    for (int u = 0; u < kLanes; ++u) {
      if (!(cost[u] < infinity)) continue;
      const std::uint32_t index = node.index + static_cast<std::uint32_t>(u);
      sequence[depth] = static_cast<SwitchIndex>(u);
      incumbent_.offer(cost[u], index, sequence);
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
        steps_.switch_weight[depth] * Scalar(kTransitionTable[previous][kZeroLow]);
    const Scalar high_switching =
        steps_.switch_weight[depth] * Scalar(kTransitionTable[previous][kZeroHigh]);
    if (low_switching < high_switching && !(low < high))
      cost.set(kZeroHigh, std::nextafter(low, infinity));
    else if (high_switching < low_switching && !(high < low))
      cost.set(kZeroLow, std::nextafter(high, infinity));
  }

  bool any_may_improve(const Lanes& cost, std::uint32_t base) const {
    bool any = false;
    for (int u = 0; u < kLanes; ++u)
      any |= incumbent_.may_improve(cost[u], base + static_cast<std::uint32_t>(u));
    return any;
  }

  void decode_prefix(std::uint32_t index, int depth,
                     std::array<SwitchIndex, kMaxControlHorizon>& sequence) const {
    for (int j = 0; j < depth; ++j)
      sequence[j] = static_cast<SwitchIndex>((index / index_weight_[j]) % kLanes);
  }

  // Fixed by configure().
  LimCoefficients<Scalar> model_{};
  CandidateLanes<Scalar> drive_alpha_{}, drive_beta_{};  ///< V/(sigma Ls) [A/s] (eqs 1-2)
  PredictionSteps<Scalar> steps_{};  ///< lengths, E-hat gains, P_j (objective 13, eq 14)
  std::array<std::uint32_t, kMaxControlHorizon> index_weight_{};
  Scalar Q_{}, Pi_{}, integral_limit_{}, flux_max_{}, current_max_{}, flux_max_sq_{},
      current_max_sq_{};
  Scalar flux_weight_{};      ///< Q_lambda [1/Wb^2], 0 with the paper's objective
  Scalar flux_reference_{};   ///< lambda* [Wb]
  Scalar current_weight_{};   ///< Q_i [1/A^2]: copper-loss weight, both objectives
  bool copper_loss_ = false;  ///< Q_i > 0
  bool zero_tail_ = false;    ///< a zero vector after the control horizon
  CandidateLanes<Scalar> tail_alpha_{}, tail_beta_{};  ///< drive after the horizon [A/s]
  int nu_ = 1, n_ = 4;

  // Scratch of one search.
  const Scalar* reference_ = nullptr;
  Scalar load_{};

  SearchIncumbent<Scalar> incumbent_{};
  CandidateLanes<Scalar> stage_{};  ///< stage cost per lane of the step being taken
};

}  // namespace enmpc
