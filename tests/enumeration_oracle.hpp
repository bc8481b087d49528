#pragma once
// The exactness tests' reference: a plain exhaustive enumeration of the ENMPC objective, written
// from the paper (objective 13, eq 14, Section III's constraints) and docs/controller.md, apart
// from the production searches (no pruning, no shared prediction, no SIMD): every one of the
// S^Nu sequences is predicted from scratch with forward Euler over the multi-rate schedule and
// scored term by term, and the first minimum in the lexicographic order of sequences (u(k)
// most significant, each input in the converter's index order) is kept. For any machine and
// converter, both objectives (the trade-off one with its zero-vector tail and terminal flux
// term), the neutral-point and copper-loss terms. Double only.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "enmpc/control/enmpc_params.hpp"
#include "enmpc/inverter/converter.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "enmpc/model/integrators.hpp"
#include "enmpc/model/lim_machine.hpp"
#include "enmpc/model/machine.hpp"

namespace enmpc::test {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// One sequence: its objective (every step added, limits not applied), its worst violation
// max(|i_s| / i_max, |lambda| / lambda_max) and whether every predicted state keeps the limits.
struct Score {
  double cost = kInf;
  double violation = kInf;  // infinite for a forbidden transition
  bool feasible = false;
};

// Where the prediction starts: x(k), the converter's state, E-hat = E, u(k-1); w[j] = w at the
// start of prediction step j (j = 0..N, the shift of the trade-off formulation included) and
// the load the predictor assumes.
template <class M, class C>
struct Start {
  typename M::State x{};
  typename C::State s{};
  double E = 0;
  int previous = 0;
  const double* w = nullptr;
  double load = 0;
};

template <class C>
constexpr bool kHasNeutralPoint = requires(const C c, typename C::State s) {
  c.neutral_point_voltage(s);
};

// The objective of `sequence` (Nu entries) from `start`, step by step as objective (13) is
// printed: per step j the switching term P_j T(u_{j-1}, u_j) (j < Nu), then the stage
// Q e^2 + Pi E-hat^2 (+ Q_np v_np^2 with a neutral point) (+ Q_i |i_s|^2 when Q_i > 0) summed
// left to right and added. Paper: the last input held after Nu, E-hat by eq (14) with n_j K
// per step of n_j periods, clamped at +-integral_limit. Trade-off (studies/tradeoff/README.md): no
// Pi E-hat^2, 0 V after Nu, and at the end Q_lambda (|lambda(k+N)| - lambda*)^2.
template <class M, class C>
Score score(const EnmpcParams<double>& p, const M& machine, const C& converter,
            const Start<M, C>& start, const std::vector<int>& sequence) {
  const PaperObjective<double>* paper = p.paper_objective();
  const TradeoffObjective<double>* tradeoff = p.tradeoff_objective();
  typename M::State x = start.x;
  typename C::State s = start.s;
  double E = start.E, cost = 0, violation = 0;
  bool feasible = true;
  int u_prev = start.previous;
  const int N = p.prediction_steps, nu = p.control_horizon;
  for (int j = 0; j < N; ++j) {
    const bool free_input = j < nu;
    const int u = free_input ? sequence[j] : sequence[nu - 1];
    const auto su = static_cast<SwitchIndex>(u), sp = static_cast<SwitchIndex>(u_prev);
    if (free_input) {
      if (!converter.allowed(sp, su)) return {};
      cost += p.P[j] * converter.transitions(sp, su);
    }
    const int m = p.step_multiples[j];
    if (paper)
      E = std::clamp(E + paper->K * m * (start.w[j] - machine.speed(x)), -paper->integral_limit,
                     paper->integral_limit);  // eq 14
    const double dt = p.Ts * m;
    const auto voltage =
        tradeoff && !free_input ? AlphaBeta<double>{} : converter.voltage(su, s);  // 0 V tail
    const auto current = to_three_phase(machine.primary_current(x));
    x = euler_step(machine, x, voltage, start.load, dt);
    s = converter.advance(s, su, current, dt);
    const double i = machine.current_magnitude(x);
    double ratio = i / p.current_max;
    if (!(i <= p.current_max)) feasible = false;
    if (M::kFluxLimited) {
      const double flux = machine.flux_magnitude(x);
      ratio = std::fmax(flux / p.flux_max, ratio);
      if (!(flux <= p.flux_max)) feasible = false;
    }
    violation = std::fmax(violation, ratio);
    const double e = machine.speed(x) - start.w[j + 1];
    double stage = p.Q * e * e;
    if (paper) stage += paper->Pi * E * E;  // objective 13
    if constexpr (kHasNeutralPoint<C>) {
      const double v = converter.neutral_point_voltage(s);
      stage += p.neutral_point_weight * v * v;
    }
    if (p.current_weight > 0) stage += p.current_weight * i * i;  // copper loss
    cost += stage;
    u_prev = u;
  }
  if (tradeoff && tradeoff->flux_weight > 0) {
    const auto flux = machine.flux(x);
    const double flux_error =
        std::sqrt(flux.alpha * flux.alpha + flux.beta * flux.beta) - tradeoff->flux_reference;
    cost += tradeoff->flux_weight * flux_error * flux_error;
  }
  return {cost, violation, feasible};
}

struct Optimum {
  std::vector<int> sequence;  // empty when no sequence keeps the limits
  double cost = kInf;
};

// Every sequence in lexicographic order (u(k) most significant).
template <class C, class Visit>
void for_each_sequence(int control_horizon, Visit visit) {
  const int states = C::kStateCount;
  long count = 1;
  for (int j = 0; j < control_horizon; ++j) count *= states;
  std::vector<int> sequence(control_horizon);
  for (long index = 0; index < count; ++index) {
    long rest = index;
    for (int j = control_horizon - 1; j >= 0; --j, rest /= states)
      sequence[j] = static_cast<int>(rest % states);
    visit(sequence);
  }
}

// The optimum: the first feasible sequence of least cost.
template <class M, class C>
Optimum enumerate(const EnmpcParams<double>& p, const M& machine, const C& converter,
                  const Start<M, C>& start) {
  Optimum best;
  for_each_sequence<C>(p.control_horizon, [&](const std::vector<int>& sequence) {
    const Score s = score(p, machine, converter, start, sequence);
    if (s.feasible && s.cost < best.cost) best = {sequence, s.cost};  // strict: first minimum
  });
  return best;
}

// The least-violating sequence (docs/controller.md): least worst violation, then least cost,
// then the first in order; forbidden transitions never.
template <class M, class C>
Optimum least_violating(const EnmpcParams<double>& p, const M& machine, const C& converter,
                        const Start<M, C>& start) {
  Optimum best;
  double least = kInf;
  for_each_sequence<C>(p.control_horizon, [&](const std::vector<int>& sequence) {
    const Score s = score(p, machine, converter, start, sequence);
    if (!std::isfinite(s.violation) || !std::isfinite(s.cost)) return;
    if (s.violation < least || (s.violation == least && s.cost < best.cost)) {
      least = s.violation;
      best = {sequence, s.cost};
    }
  });
  return best;
}

// The paper's pair with its default models (Table 2, a 400 V dc link).
using Lim = LimMachine<double>;
using TwoLevel = TwoLevelConverter<double>;
using LimStart = Start<Lim, TwoLevel>;

inline LimStart lim_start(const LimState<double>& x, double E, int previous, const double* w,
                          double load = 0) {
  return {x, {}, E, previous, w, load};
}
inline Optimum enumerate(const EnmpcParams<double>& p, const LimStart& start) {
  return enumerate(p, Lim{}, TwoLevel{}, start);
}
inline Score score(const EnmpcParams<double>& p, const LimStart& start,
                   const std::vector<int>& sequence) {
  return score(p, Lim{}, TwoLevel{}, start, sequence);
}
inline Optimum least_violating(const EnmpcParams<double>& p, const LimStart& start) {
  return least_violating(p, Lim{}, TwoLevel{}, start);
}

}  // namespace enmpc::test
