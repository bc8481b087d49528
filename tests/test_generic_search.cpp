// The generic ENMPC search (generic_search.hpp) and controller (generic_enmpc.hpp) against an
// exhaustive enumeration of the objective written here with plain loops (no pruning, every
// sequence predicted from scratch, the first minimum in index order kept): bit for bit, same
// cost and same sequence, for Nu = 1..3 on the NPC's 27 states and Nu = 1..5 on the two-level
// inverter's 8, on random states, ties and states of a closed loop; and, for the LIM and the
// two-level inverter, against the LIM's own fast search (enmpc_search.hpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "enmpc/control/enmpc_search.hpp"
#include "enmpc/control/generic_enmpc.hpp"
#include "enmpc/control/generic_search.hpp"
#include "enmpc/inverter/npc3_converter.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "enmpc/model/lim_machine.hpp"
#include "enmpc/model/pmsm_machine.hpp"
#include "recorded_states.hpp"
#include "sim/generic_bench.hpp"

namespace enmpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Lim = LimMachine<double>;
using TwoLevel = TwoLevelConverter<double>;
using Npc3 = Npc3Converter<double>;

// The weights beyond objective (13): Q_np [1/V^2] and Q_i [1/A^2] (a bare number is Q_np).
struct Weights {
  Weights(double neutral_point = 0, double current_weight = 0)  // NOLINT: implicit on purpose
      : np(neutral_point), current(current_weight) {}
  double np, current;
};

template <class C>
constexpr bool kHasNp = requires(const C c, typename C::State s) {
  c.neutral_point_voltage(s);
};

// The objective of one sequence, predicted step by step: per step j the switching term
// P_j T(u_{j-1}, u_j) (j < Nu), then Q e^2 + Pi E^2 (+ Q_np v_np^2) summed and added; the
// last input held after Nu; infinity for a forbidden transition or a broken limit.
template <class M, class C>
double objective(const EnmpcParams<double>& p, const M& machine, const C& converter, Weights qnp,
                 typename M::State x, typename C::State s, double E, int previous,
                 const std::vector<int>& sequence, const double* w, double load) {
  double cost = 0;
  int u_prev = previous;
  for (int j = 0; j < p.prediction_steps; ++j) {
    const int u = j < p.control_horizon ? sequence[j] : sequence[p.control_horizon - 1];
    const auto su = static_cast<SwitchIndex>(u), sp = static_cast<SwitchIndex>(u_prev);
    if (j < p.control_horizon) {
      if (!converter.allowed(sp, su)) return kInf;
      cost += p.P[j] * converter.transitions(sp, su);
    }
    const int m = p.step_multiples[j];
    // E-hat over step j (docs/controller.md): scaled n_j K, per-step K, frozen: E-hat(k+1) by
    // eq (14), then held.
    const double gain = p.integral_prediction == IntegralPrediction::kScaledByStepLength ? p.K * m
                        : p.integral_prediction == IntegralPrediction::kPerStep          ? p.K
                        : j == 0                                                         ? p.K
                                                                                         : 0.0;
    E = std::clamp(E + gain * (w[j] - machine.speed(x)), -p.integral_limit,
                   p.integral_limit);  // eq 14
    const double dt = p.Ts * m;
    const auto voltage = converter.voltage(su, s);
    const auto current = to_three_phase(machine.primary_current(x));
    x = euler_step(machine, x, voltage, load, dt);
    s = converter.advance(s, su, current, dt);
    if (!(machine.current_magnitude(x) <= p.current_max)) return kInf;
    if (M::kFluxLimited && !(machine.flux_magnitude(x) <= p.flux_max)) return kInf;
    const double e = machine.speed(x) - w[j + 1];
    double stage = p.Q * e * e + p.Pi * E * E;  // objective 13
    if constexpr (kHasNp<C>) {
      const double v = converter.neutral_point_voltage(s);
      stage += qnp.np * v * v;
    }
    if (qnp.current > 0) {
      const double i = machine.current_magnitude(x);
      stage += qnp.current * i * i;  // copper loss
    }
    cost += stage;
    u_prev = u;
  }
  return cost;
}

struct Optimum {
  std::vector<int> sequence;
  double cost = kInf;
};

template <class M, class C>
Optimum enumerate_all(const EnmpcParams<double>& p, const M& machine, const C& converter,
                      Weights qnp, const typename M::State& x, const typename C::State& s, double E,
                      int previous, const double* w, double load) {
  Optimum best;
  const int states = C::kStateCount;
  int count = 1;
  for (int j = 0; j < p.control_horizon; ++j) count *= states;
  std::vector<int> sequence(p.control_horizon);
  for (int index = 0; index < count; ++index) {
    for (int j = p.control_horizon - 1, rest = index; j >= 0; --j, rest /= states)
      sequence[j] = rest % states;
    const double cost = objective(p, machine, converter, qnp, x, s, E, previous, sequence, w, load);
    if (cost < best.cost) best = {sequence, cost};  // strict: the first minimum stays
  }
  return best;
}

EnmpcParams<double> params_for(int nu) {
  EnmpcParams<double> p;
  p.control_horizon = nu;
  set_default_schedule(p);
  p.P = {3, 2, 1, 1, 1, 1};  // decreasing, so the per-step weights matter
  return p;
}

LimState<double> random_lim_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0, 1);
  const double current = 48 * std::sqrt(unit(rng)), current_angle = 2 * M_PI * unit(rng);
  const double flux = 0.445 * std::sqrt(unit(rng)), flux_angle = 2 * M_PI * unit(rng);
  return {current * std::cos(current_angle), current * std::sin(current_angle),
          flux * std::cos(flux_angle), flux * std::sin(flux_angle), -0.5 + 3 * unit(rng)};
}

// w(k+j) at the starts of the prediction steps: near the speed, with a random slope.
std::vector<double> random_reference(std::mt19937_64& rng, const EnmpcParams<double>& p, double v) {
  std::uniform_real_distribution<double> unit(0, 1);
  const double w0 = v + 0.1 * (unit(rng) - 0.5), slope = 20 * (unit(rng) - 0.5);
  std::vector<double> w(p.prediction_steps + 1);
  int periods = 0;
  for (int j = 0; j <= p.prediction_steps; ++j) {
    w[j] = w0 + slope * periods * p.Ts;
    if (j < p.prediction_steps) periods += p.step_multiples[j];
  }
  return w;
}

template <class C>
typename C::State random_converter_state(std::mt19937_64& rng) {
  if constexpr (kHasNp<C>) {
    std::uniform_real_distribution<double> unit(0, 1);
    return {-6 + 12 * unit(rng)};  // v_np [V]
  } else {
    return {};
  }
}

// One search against the enumeration, bit for bit; true if some sequence was feasible.
template <class C>
bool expect_search_exact(const EnmpcParams<double>& p, const C& converter, Weights qnp,
                         const LimState<double>& x, const typename C::State& s, double E,
                         int previous, const std::vector<double>& w, double load, const char* what,
                         int n) {
  const Lim machine(p.model);
  GenericSearch<Lim, C> search;
  EXPECT_EQ(search.configure(p, machine, converter, qnp.np, qnp.current), Error::kNone);
  const Optimum best = enumerate_all(p, machine, converter, qnp, x, s, E, previous, w.data(), load);
  const auto out = search.solve(x, s, E, static_cast<SwitchIndex>(previous), w.data(), load,
                                nullptr, kUnlimitedNodes);
  EXPECT_FALSE(out.budget_exhausted);
  EXPECT_LE(out.nodes, search.exhaustive_nodes());
  if (best.cost == kInf) {
    EXPECT_FALSE(out.found) << what << " case " << n;
    return false;
  }
  EXPECT_TRUE(out.found) << what << " case " << n;
  EXPECT_EQ(out.cost, best.cost) << what << " case " << n;  // bit for bit
  for (int j = 0; j < p.control_horizon; ++j)
    EXPECT_EQ(out.sequence[j], best.sequence[j]) << what << " case " << n << " j " << j;
  return true;
}

template <class C>
void random_searches(const C& converter, Weights qnp, int nu, int cases, std::uint64_t seed,
                     double Q = 1e6, double Pi = 500, double pj = 0) {
  EnmpcParams<double> p = params_for(nu);
  p.Q = Q;
  p.Pi = Pi;
  if (pj > 0) p.P.fill(pj);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  int feasible = 0;
  for (int n = 0; n < cases; ++n) {
    const LimState<double> x = random_lim_state(rng);
    const auto s = random_converter_state<C>(rng);
    const double E = -150 + 300 * unit(rng);
    const int previous = static_cast<int>(rng() % C::kStateCount);
    const double load = n % 3 == 0 ? 0.0 : 300 * (unit(rng) - 0.5);  // [N]
    const std::vector<double> w = random_reference(rng, p, x.v);
    feasible += expect_search_exact(p, converter, qnp, x, s, E, previous, w, load, "random", n);
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(feasible, cases / 2);  // the comparisons are mostly of real optima
}

constexpr double kNpWeight = 100;  // [1/V^2]: 1 V of v_np costs as much as 1 cm/s of error

TEST(GenericSearch, Npc3RandomStatesNu1) {
  random_searches(Npc3{}, kNpWeight, 1, 3000, 21);
}
TEST(GenericSearch, Npc3RandomStatesNu2) {
  random_searches(Npc3{}, kNpWeight, 2, 400, 22);
}
TEST(GenericSearch, Npc3RandomStatesNu3) {
  random_searches(Npc3{}, kNpWeight, 3, 25, 23);
}
TEST(GenericSearch, Npc3WithoutTheBalancingTerm) {
  random_searches(Npc3{}, 0.0, 2, 300, 24);
}
TEST(GenericSearch, CopperLossTermIsTheEnumeration) {
  // Q_i = 1e3 /A^2: 10 A costs 1e5, as much as 3 mm/s of speed error under Q = 1e6.
  for (int nu = 1; nu <= 3; ++nu)
    random_searches(Npc3{}, Weights(kNpWeight, 1e3), nu, nu == 3 ? 15 : 300, 25 + nu);
  for (int nu = 1; nu <= 3; ++nu) random_searches(TwoLevel{}, Weights(0, 1e3), nu, 300, 35 + nu);
}

TEST(GenericSearch, CopperLossTermChangesDecisions) {
  // So the test above tells a search that drops the term from one that weighs it.
  const EnmpcParams<double> p = params_for(1);
  GenericSearch<Lim, TwoLevel> plain, lossy;
  ASSERT_EQ(plain.configure(p, Lim(p.model), TwoLevel{}), Error::kNone);
  ASSERT_EQ(lossy.configure(p, Lim(p.model), TwoLevel{}, 0, 1e3), Error::kNone);
  std::mt19937_64 rng(36);
  int differ = 0;
  for (int n = 0; n < 300; ++n) {
    const LimState<double> x = random_lim_state(rng);
    const std::vector<double> w = random_reference(rng, p, x.v);
    const auto a = plain.solve(x, {}, 0.0, 6, w.data(), 0.0, nullptr, kUnlimitedNodes);
    const auto b = lossy.solve(x, {}, 0.0, 6, w.data(), 0.0, nullptr, kUnlimitedNodes);
    differ += a.found && b.found && a.sequence[0] != b.sequence[0];
  }
  EXPECT_GT(differ, 10);
}

TEST(GenericSearch, FrozenAndPerStepIntegralsAreTheEnumeration) {
  for (IntegralPrediction mode : {IntegralPrediction::kFrozen, IntegralPrediction::kPerStep})
    for (int nu = 1; nu <= 2; ++nu) {
      EnmpcParams<double> p = params_for(nu);
      p.integral_prediction = mode;
      std::mt19937_64 rng(45 + nu);
      std::uniform_real_distribution<double> unit(0, 1);
      for (int n = 0; n < 200 && !::testing::Test::HasFailure(); ++n) {
        const LimState<double> x = random_lim_state(rng);
        const std::vector<double> w = random_reference(rng, p, x.v);
        expect_search_exact(p, Npc3{}, kNpWeight, x, Npc3::State{-6 + 12 * unit(rng)},
                            -150 + 300 * unit(rng), static_cast<int>(rng() % 27), w,
                            300 * (unit(rng) - 0.5), "integral", n);
      }
    }
}

TEST(GenericSearch, HeavySwitchingWeightsAreTheEnumeration) {
  // Fig. 6's P_j = 10000: switchings dominate, so children are cut before they are predicted.
  for (int nu = 1; nu <= 3; ++nu)
    random_searches(Npc3{}, kNpWeight, nu, nu == 3 ? 15 : 300, 55 + nu, 1e6, 500, 1e4);
  for (int nu = 1; nu <= 4; ++nu)
    random_searches(TwoLevel{}, 0.0, nu, nu == 4 ? 20 : 300, 65 + nu, 1e6, 500, 1e4);
}

TEST(GenericSearch, TwoLevelRandomStatesNu1To5) {
  const int cases[] = {3000, 1000, 200, 25, 4};
  for (int nu = 1; nu <= 5; ++nu) random_searches(TwoLevel{}, 0.0, nu, cases[nu - 1], 30 + nu);
}

TEST(GenericSearch, TiesGoToTheFirstSequenceInIndexOrder) {
  // Q = Pi = Q_np = 0: only switchings cost, so many sequences tie (the two two-level zero
  // vectors and the three NPC ones predict alike, and redundant small vectors too).
  for (int nu = 1; nu <= 3; ++nu)
    random_searches(Npc3{}, 0.0, nu, nu == 3 ? 10 : 60, 40 + nu, 0, 0);
  for (int nu = 1; nu <= 4; ++nu) random_searches(TwoLevel{}, 0.0, nu, 60, 50 + nu, 0, 0);
  // Only the balancing term and switchings: P-type and N-type twins differ by v_np alone.
  random_searches(Npc3{}, kNpWeight, 2, 100, 60, 0, 0);
}

TEST(GenericSearch, NeverTakesAForbiddenTransition) {
  // From (1,1,1) toward a reference far below the speed: the unconstrained optimum would jump
  // legs to -1; every returned step must be allowed.
  const EnmpcParams<double> p = params_for(3);
  const Lim machine(p.model);
  const Npc3 npc;
  GenericSearch<Lim, Npc3> search;
  ASSERT_EQ(search.configure(p, machine, npc, kNpWeight), Error::kNone);
  std::mt19937_64 rng(70);
  for (int n = 0; n < 20; ++n) {
    const LimState<double> x = random_lim_state(rng);
    std::vector<double> w(p.prediction_steps + 1, x.v - 0.5);
    const SwitchIndex top = npc3_index({1, 1, 1});
    const auto out = search.solve(x, {0.0}, 0.0, top, w.data(), 0.0, nullptr, kUnlimitedNodes);
    ASSERT_TRUE(out.found);
    SwitchIndex prev = top;
    for (int j = 0; j < p.control_horizon; ++j) {
      EXPECT_TRUE(npc.allowed(prev, out.sequence[j])) << n << " " << j;
      prev = out.sequence[j];
    }
    expect_search_exact(p, npc, kNpWeight, x, Npc3::State{0.0}, 0.0, top, w, 0.0, "forbidden", n);
  }
}

// The LIM and the two-level inverter: the generic search must return exactly what the LIM's
// fast search returns (another implementation, with its own pruning and batching).
void expect_same_as_fast(const EnmpcParams<double>& p, const LimState<double>& x, double E,
                         SwitchIndex previous, const double* w, double load, int n) {
  EnmpcSearch<double> fast;
  fast.configure(p);
  GenericSearch<Lim, TwoLevel> generic;
  ASSERT_EQ(generic.configure(p, Lim(p.model), TwoLevel({p.vdc}), 0.0, p.current_weight),
            Error::kNone);
  const auto a = fast.solve(x, E, previous, w, load, nullptr, kUnlimitedNodes);
  const auto b = generic.solve(x, {}, E, previous, w, load, nullptr, kUnlimitedNodes);
  ASSERT_EQ(a.found, b.found) << n;
  if (!a.found) return;
  EXPECT_EQ(a.cost, b.cost) << n;
  for (int j = 0; j < p.control_horizon; ++j) ASSERT_EQ(a.sequence[j], b.sequence[j]) << n;
}

TEST(GenericSearch, LimTwoLevelIsTheFastSearchOnRecordedStates) {
  for (int nu = 1; nu <= 3; ++nu)
    for (double speed : {2.0, 0.1}) {
      const sim::Scenario scenario = bench::experiment(speed, nu);  // the paper's settings
      const EnmpcParams<double> p = bench::controller_params(scenario);
      const std::vector<bench::RecordedStep> steps = bench::record_steps(scenario);
      const int stride = nu == 3 ? 97 : 13;
      for (std::size_t k = 0; k < steps.size(); k += stride) {
        const auto& r = steps[k];
        expect_same_as_fast(p, r.input.measured, r.integral_error, r.previous, r.input.w.data(),
                            0.0, static_cast<int>(k));
      }
    }
}

TEST(GenericSearch, LimTwoLevelIsTheFastSearchOnRandomStates) {
  std::mt19937_64 rng(80);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int nu = 1; nu <= 5; ++nu) {
    EnmpcParams<double> p;  // the paper's settings
    p.control_horizon = nu;
    set_default_schedule(p);
    for (int n = 0; n < (nu <= 3 ? 300 : 20); ++n) {
      const LimState<double> x = random_lim_state(rng);
      const std::vector<double> w = random_reference(rng, p, x.v);
      expect_same_as_fast(p, x, -150 + 300 * unit(rng), static_cast<SwitchIndex>(rng() % 8),
                          w.data(), 0.0, n);
    }
  }
}

TEST(GenericSearch, LimTwoLevelIsTheFastSearchWithPerStepOrFrozenIntegralAndALoad) {
  std::mt19937_64 rng(81);
  std::uniform_real_distribution<double> unit(0, 1);
  for (IntegralPrediction mode : {IntegralPrediction::kPerStep, IntegralPrediction::kFrozen})
    for (int nu = 1; nu <= 3; ++nu) {
      EnmpcParams<double> p;
      p.control_horizon = nu;
      set_default_schedule(p);
      p.integral_prediction = mode;
      for (int n = 0; n < 200; ++n) {
        const LimState<double> x = random_lim_state(rng);
        const std::vector<double> w = random_reference(rng, p, x.v);
        expect_same_as_fast(p, x, -150 + 300 * unit(rng), static_cast<SwitchIndex>(rng() % 8),
                            w.data(), 400 * (unit(rng) - 0.5), n);
      }
    }
}

// The copper-loss term Q_i |i_s|^2 of both searches (EnmpcParams::current_weight for the fast
// one, the configure() argument for the generic one): the same definition, the same bits.
TEST(GenericSearch, LimTwoLevelIsTheFastSearchWithACopperLossTerm) {
  std::mt19937_64 rng(82);
  std::uniform_real_distribution<double> unit(0, 1);
  for (double qi : {1.0, 30.0, 1e4})
    for (int nu = 1; nu <= 4; ++nu) {
      EnmpcParams<double> p;  // the paper's objective (13)
      p.control_horizon = nu;
      set_default_schedule(p);
      p.current_weight = qi;
      for (int n = 0; n < (nu <= 3 ? 150 : 15); ++n) {
        const LimState<double> x = random_lim_state(rng);
        const std::vector<double> w = random_reference(rng, p, x.v);
        expect_same_as_fast(p, x, -150 + 300 * unit(rng), static_cast<SwitchIndex>(rng() % 8),
                            w.data(), 400 * (unit(rng) - 0.5), n);
      }
    }
  for (int nu = 1; nu <= 2; ++nu) {
    sim::Scenario scenario = bench::experiment(0.1, nu);
    scenario.controller.set("current_weight", 30.0);
    const EnmpcParams<double> p = bench::controller_params(scenario);
    ASSERT_EQ(p.current_weight, 30);
    const std::vector<bench::RecordedStep> steps = bench::record_steps(scenario);
    for (std::size_t k = 0; k < steps.size(); k += 17) {
      const auto& r = steps[k];
      expect_same_as_fast(p, r.input.measured, r.integral_error, r.previous, r.input.w.data(), 0.0,
                          static_cast<int>(k));
    }
  }
}

// A closed loop of the LIM fed by the NPC, controlled by GenericEnmpc: plant by RK4 with the
// switch state held over the period, the neutral point by the converter's own advance().
struct Npc3Loop {
  EnmpcParams<double> p;
  Lim machine;
  Npc3 npc;
  GenericEnmpc<Lim, Npc3> controller;
  // Pre-magnetised: from exact rest with no flux a held vector gives i parallel to lambda,
  // so no force within the horizon and the paper's objective keeps a zero vector at Nu = 1
  // (the LIM's own Enmpc does the same).
  LimState<double> x{10, 0, 0.2, 0, 0};
  Npc3::State s{};

  Npc3Loop(int nu, double qnp) : p(params_for(nu)), machine(p.model) {
    p.P.fill(1);
    EXPECT_EQ(controller.configure(p, machine, npc, qnp), Error::kNone);
  }
  static double reference(double t) { return t < 0.2 ? 2.0 * t / 0.2 : 2.0; }  // [m/s]
  GenericEnmpcInput<Lim, Npc3> input(long k) const {
    GenericEnmpcInput<Lim, Npc3> in;
    in.measured = x;
    in.converter = s;
    for (int i = 0; i < controller.reference_count(); ++i)
      in.w[i] = reference(static_cast<double>(k + controller.reference_time(i)) * p.Ts);
    return in;
  }
  void apply(SwitchIndex u) {
    const auto voltage = npc.voltage(u, s);
    const auto current = to_three_phase(machine.primary_current(x));
    x = rk4_step(machine, x, voltage, 0.0, p.Ts);
    s = npc.advance(s, u, current, p.Ts);
  }
};

TEST(GenericEnmpc, Npc3ClosedLoopDecisionsAreTheEnumeration) {
  for (int nu = 1; nu <= 3; ++nu) {
    Npc3Loop loop(nu, kNpWeight);
    const long steps = 3000, stride = nu == 3 ? 331 : 37;
    for (long k = 0; k < steps; ++k) {
      const auto in = loop.input(k);
      if (k % stride == 0) {
        const Optimum best = enumerate_all(loop.p, loop.machine, loop.npc, kNpWeight, in.measured,
                                           in.converter, loop.controller.integral_error(),
                                           loop.controller.applied(), in.w.data(), 0.0);
        const auto d = loop.controller.step(in);
        ASSERT_TRUE(d.feasible) << k;
        EXPECT_EQ(d.cost, best.cost) << nu << " " << k;
        for (int j = 0; j < nu; ++j) ASSERT_EQ(d.sequence[j], best.sequence[j]) << nu << " " << k;
        loop.apply(d.switch_state);
      } else {
        loop.apply(loop.controller.step(in).switch_state);
      }
    }
    EXPECT_NEAR(loop.x.v, Npc3Loop::reference(steps * loop.p.Ts), 0.05) << nu;  // it tracks
  }
}

TEST(GenericEnmpc, BalancingTermHoldsTheNeutralPoint) {
  // The same 0.3 s run from v_np = 5 V with and without Q_np: without it nothing steers v_np
  // (it drifts by tens of volts); with it v_np stays within a few volts.
  double worst[2] = {0, 0};
  const double weights[2] = {0.0, kNpWeight};
  for (int i = 0; i < 2; ++i) {
    Npc3Loop loop(1, weights[i]);
    loop.s = {5.0};
    for (long k = 0; k < 3000; ++k) {
      loop.apply(loop.controller.step(loop.input(k)).switch_state);
      if (k > 500) worst[i] = std::max(worst[i], std::abs(loop.s.v_np));
    }
  }
  EXPECT_LT(worst[1], 4.5);
  EXPECT_GT(worst[0], 10.0);
}

// Prediction steps of the same tree search without any cost cut: every allowed child is
// predicted, a child that breaks a limit ends its branch, the held tail of a leaf is walked
// to the end or to its first broken limit.
template <class M, class C>
std::uint64_t unpruned_tree_nodes(const EnmpcParams<double>& p, const M& machine,
                                  const C& converter, typename M::State x, typename C::State s,
                                  int depth, int previous, double load) {
  std::uint64_t count = 0;
  const auto within = [&](const typename M::State& y) {
    return machine.current_magnitude(y) <= p.current_max &&
           (!M::kFluxLimited || machine.flux_magnitude(y) <= p.flux_max);
  };
  const auto step = [&](int j, typename M::State& y, typename C::State& c, int u) {
    const double dt = p.Ts * p.step_multiples[j];
    const auto su = static_cast<SwitchIndex>(u);
    const auto current = to_three_phase(machine.primary_current(y));
    y = euler_step(machine, y, converter.voltage(su, c), load, dt);
    c = converter.advance(c, su, current, dt);
  };
  for (int u = 0; u < C::kStateCount; ++u) {
    if (!converter.allowed(static_cast<SwitchIndex>(previous), static_cast<SwitchIndex>(u)))
      continue;
    auto y = x;
    auto c = s;
    ++count;
    step(depth, y, c, u);
    if (!within(y)) continue;
    if (depth + 1 < p.control_horizon) {
      count += unpruned_tree_nodes(p, machine, converter, y, c, depth + 1, u, load);
      continue;
    }
    for (int j = depth + 1; j < p.prediction_steps; ++j) {
      ++count;
      step(j, y, c, u);
      if (!within(y)) break;
    }
  }
  return count;
}

TEST(GenericSearch, PrunesWellBelowTheUnprunedTreeAndStaysExact) {
  // On closed-loop states the cost bounds must cut: far fewer prediction steps than the same
  // tree walked without them (and far fewer than 27^Nu N), with every decision exact.
  for (int nu = 1; nu <= 3; ++nu) {
    Npc3Loop loop(nu, kNpWeight);
    std::uint64_t nodes = 0, unpruned = 0, exhaustive = 0;
    for (long k = 0; k < 400; ++k) {
      const auto in = loop.input(k);
      const SwitchIndex previous = loop.controller.applied();
      const double integral = loop.controller.integral_error();
      const auto d = loop.controller.step(in);
      if (k % 40 == 0) {
        ASSERT_TRUE(d.feasible);
        const Optimum best = enumerate_all(loop.p, loop.machine, loop.npc, kNpWeight, in.measured,
                                           in.converter, integral, previous, in.w.data(), 0.0);
        EXPECT_EQ(d.cost, best.cost) << nu << " " << k;
        EXPECT_EQ(d.switch_state, best.sequence[0]) << nu << " " << k;
      }
      nodes += d.nodes;
      unpruned += unpruned_tree_nodes(loop.p, loop.machine, loop.npc, in.measured, in.converter, 0,
                                      previous, 0.0);
      exhaustive += loop.controller.search().exhaustive_nodes();
      loop.apply(d.switch_state);
    }
    // Measured: Nu = 1 cuts ~25 % of the tree (the speed at k+1 is the same for every input,
    // so the first step hardly separates candidates), Nu = 2 ~50 %, Nu = 3 ~70 %.
    if (nu == 1) {
      EXPECT_LT(nodes * 10, unpruned * 9);
    } else {
      EXPECT_LT(nodes * 3, unpruned * 2) << nu;
    }
    if (nu == 3) {
      EXPECT_LT(nodes * 20, exhaustive);
    }
    std::printf("Nu %d: %.1f nodes per decision, unpruned tree %.1f, 27^Nu N = %.0f\n", nu,
                double(nodes) / 400, double(unpruned) / 400, double(exhaustive) / 400);
  }
}

TEST(GenericSearch, RefusesWhatItDoesNotImplement) {
  GenericSearch<Lim, Npc3> search;
  EnmpcParams<double> p;
  p.formulation = CostFormulation::kTradeoff;
  EXPECT_EQ(search.configure(p, Lim{}, Npc3{}), Error::kSearchFormulation);
  p = EnmpcParams<double>{};
  EXPECT_EQ(search.configure(p, Lim{}, Npc3{}, -1.0), Error::kSearchNeutralPointWeight);
  EXPECT_EQ(search.configure(p, Lim{}, Npc3{}, NAN), Error::kSearchNeutralPointWeight);
  EXPECT_EQ(search.configure(p, Lim{}, Npc3{}, 0, -1.0), Error::kSearchCurrentWeight);
  p.Q = -1;
  EXPECT_EQ(search.configure(p, Lim{}, Npc3{}), Error::kSearchParams);
  const std::vector<double> w(5, 1.0);
  EXPECT_FALSE(search.solve({}, {}, 0, 13, w.data(), 0, nullptr, kUnlimitedNodes).found);
  GenericEnmpc<Lim, Npc3> controller;
  EXPECT_EQ(controller.configure(p, Lim{}, Npc3{}), Error::kSearchParams);
  GenericEnmpcInput<Lim, Npc3> in;
  const auto d = controller.step(in);
  EXPECT_TRUE(d.fault);
  EXPECT_EQ(d.switch_state, 13);  // (0,0,0): the zero vector allowed from the initial state
}

TEST(GenericSearch, NodeBudgetStopsEarlyAndSaysSo) {
  EnmpcParams<double> p = params_for(3);
  GenericSearch<Lim, Npc3> search;
  ASSERT_EQ(search.configure(p, Lim(p.model), Npc3{}, kNpWeight), Error::kNone);
  std::mt19937_64 rng(90);
  const LimState<double> x = random_lim_state(rng);
  const std::vector<double> w = random_reference(rng, p, x.v);
  const auto out = search.solve(x, {1.0}, 0.0, 13, w.data(), 0.0, nullptr, 100);
  EXPECT_TRUE(out.budget_exhausted);
  EXPECT_LE(out.nodes, 100u);
}

TEST(GenericEnmpc, FaultOnNonFiniteInputReturnsAnAllowedZeroVector) {
  GenericEnmpc<Lim, Npc3> controller;
  ASSERT_EQ(controller.configure(params_for(1), Lim{}, Npc3{}), Error::kNone);
  controller.reset(npc3_index({1, 1, -1}));
  GenericEnmpcInput<Lim, Npc3> in;
  in.measured.v = NAN;
  const auto d = controller.step(in);
  EXPECT_TRUE(d.fault);
  // Allowed from (1,1,-1): (0,0,0) only ((1,1,1) and (-1,-1,-1) jump a leg).
  EXPECT_EQ(d.switch_state, npc3_index({0, 0, 0}));
  // A NaN neutral-point voltage is nonsense too.
  controller.reset(npc3_index({1, 1, 1}));
  in.measured = {5, 0, 0.2, 0, 1};
  in.converter.v_np = NAN;
  const auto e = controller.step(in);
  EXPECT_TRUE(e.fault);
  EXPECT_EQ(e.switch_state, npc3_index({1, 1, 1}));  // already a zero vector: 0 transitions
  EXPECT_EQ(controller.fault_steps(), 1u);           // reset() clears the count
}

TEST(GenericSearch, FloatCompilesAndDecides) {
  EnmpcParams<float> p;
  p.control_horizon = 2;
  set_default_schedule(p);
  GenericEnmpc<LimMachine<float>, Npc3Converter<float>> controller;
  ASSERT_EQ(controller.configure(p, LimMachine<float>(p.model), Npc3Converter<float>{}, 100.f),
            Error::kNone);
  GenericEnmpcInput<LimMachine<float>, Npc3Converter<float>> in;
  in.measured = {5.f, 0.f, 0.2f, 0.f, 1.f};
  in.converter.v_np = 1.f;
  in.w.fill(1.02f);
  const auto d = controller.step(in);
  EXPECT_TRUE(d.feasible);
  EXPECT_LT(d.switch_state, 27);
}

TEST(GenericBench, TimesEveryRecordedDecisionOnTheNpcTwin) {
  EXPECT_EQ(sim::npc3_twin(0), npc3_index({1, -1, -1}));  // (1,0,0)
  EXPECT_EQ(sim::npc3_twin(kZeroLow), npc3_index({-1, -1, -1}));
  EXPECT_EQ(sim::npc3_twin(kZeroHigh), npc3_index({1, 1, 1}));
  const sim::Scenario scenario = bench::experiment(2.0, 2);
  std::vector<bench::RecordedStep> steps = bench::record_steps(scenario);
  steps.resize(2000);
  const sim::GenericBenchRow row =
      sim::measure_generic_search(steps, bench::controller_params(scenario), 2);
  EXPECT_EQ(row.nu, 2);
  EXPECT_EQ(row.ns.size(), 4000u);
  EXPECT_EQ(row.exhaustive_nodes, 27.0 * 27.0 * 4.0);
  EXPECT_GT(row.nodes, 0.0);
  EXPECT_LT(row.nodes, row.exhaustive_nodes / 4);  // pruned
}

// The surface PMSM of pmsm_machine.hpp under the generic ENMPC (the settings of
// Pmsm.EnmpcWithTheGenericSearchTracks, tests/test_machines.cpp), 1 s: ramp to 100 rad/s,
// 100 -> 200 N m load step. Returns {rms speed error after 50 ms [rad/s], rms i_d [A]}.
std::pair<double, double> pmsm_run(double current_weight) {
  const PmsmMachine<double> plant;
  const TwoLevel converter({400.0});
  EnmpcParams<double> params;
  params.prediction_steps = 3;
  params.step_multiples = {1, 1, 1};
  params.Q = 1e3;
  params.Pi = 0.5;
  params.K = 1.5;
  params.current_max = 300;
  GenericEnmpc<PmsmMachine<double>, TwoLevel> enmpc;
  EXPECT_EQ(enmpc.configure(params, plant, converter, 0.0, current_weight), Error::kNone);
  const auto w = [](double t) { return t < 0.2 ? 500.0 * t : 100.0; };
  const auto load = [](double t) { return t < 0.5 ? 100.0 : 200.0; };
  PmsmState<double> x{};
  double e2 = 0, id2 = 0;
  int count = 0;
  for (int k = 0; k < 10000; ++k) {
    const double t = k * params.Ts;
    GenericEnmpcInput<PmsmMachine<double>, TwoLevel> input;
    input.measured = x;
    for (int i = 0; i < enmpc.reference_count(); ++i)
      input.w[i] = w(t + enmpc.reference_time(i) * params.Ts);
    const auto v = converter.voltage(enmpc.step(input).switch_state, {});
    for (int i = 0; i < 20; ++i) x = rk4_step(plant, x, v, load(t), params.Ts / 20);
    if (t >= 0.05) {
      const double e = w(t + params.Ts) - x.omega_m;
      e2 += e * e;
      id2 += x.i_d * x.i_d;
      ++count;
    }
  }
  return {std::sqrt(e2 / count), std::sqrt(id2 / count)};
}

TEST(GenericEnmpc, CopperLossTermTamesThePmsmDirectAxisCurrent) {
  // Objective (13) has no current term, so on the surface PMSM i_d (no torque) wanders inside
  // the 300 A limit; Q_i = 1e-4 /A^2 pulls it down at little cost in tracking. Measured:
  // rms i_d 134.5 -> 22.5 A, rms error 0.061 -> 0.076 rad/s.
  const auto [e0, id0] = pmsm_run(0.0);
  const auto [e1, id1] = pmsm_run(1e-4);
  EXPECT_GT(id0, 100.0);
  EXPECT_LT(id1, 40.0);
  EXPECT_LT(e0, 0.1);
  EXPECT_LT(e1, 0.1);
}

}  // namespace
}  // namespace enmpc
