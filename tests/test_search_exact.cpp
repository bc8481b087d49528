// The fast branch-and-bound search (lim_two_level_search.hpp) against the exhaustive
// enumeration of objective (13) (enumeration_oracle.hpp), for Nu = 1..5, bit for bit (same
// cost, same sequence, first minimum in U order), on random and recorded states; and the
// anytime mode.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "enmpc/control/enmpc.hpp"
#include "enumeration_oracle.hpp"
#include "recorded_states.hpp"

namespace enmpc {
namespace {

using test::kInf;
using test::Optimum;

EnmpcParams<double> params_for(int nu) {
  EnmpcParams<double> p;
  p.control_horizon = nu;
  set_default_schedule(p);
  p.P = {3, 2, 1, 1, 1, 1};  // decreasing as (12) asks, so the per-step weights matter
  return p;
}

// A prediction start near the limits, with a reference near the speed.
EnmpcInput<double> random_input(std::mt19937_64& rng, const LimEnmpc<double>& controller) {
  std::uniform_real_distribution<double> unit(0, 1);
  const double current = 48 * std::sqrt(unit(rng)), current_angle = 2 * M_PI * unit(rng);
  const double flux = 0.445 * std::sqrt(unit(rng)), flux_angle = 2 * M_PI * unit(rng);
  EnmpcInput<double> input;
  input.measured = {current * std::cos(current_angle), current * std::sin(current_angle),
                    flux * std::cos(flux_angle), flux * std::sin(flux_angle), -0.5 + 3 * unit(rng)};
  const double w0 = input.measured.v + 0.1 * (unit(rng) - 0.5);
  const double slope = 20 * (unit(rng) - 0.5);  // [m/s^2]
  for (int i = 0; i < controller.reference_count(); ++i)
    input.w[i] = w0 + slope * controller.reference_time(i) * controller.params().Ts;
  return input;
}

// One decision of `controller` (already in the state to test) against the enumeration.
void expect_exact(LimEnmpc<double>& controller, const EnmpcInput<double>& input, const char* what,
                  int n) {
  const EnmpcParams<double>& p = controller.params();
  const Optimum best =
      test::enumerate(p, test::lim_start(input.measured, controller.integral_error(),
                                         controller.applied(), input.w.data()));
  const EnmpcDecision<double> d = controller.step(input);
  ASSERT_FALSE(d.fault);
  ASSERT_FALSE(d.budget_exhausted);
  if (best.cost == kInf) {
    EXPECT_FALSE(d.feasible) << what << " case " << n;
    return;
  }
  ASSERT_TRUE(d.feasible) << what << " case " << n;
  EXPECT_EQ(d.cost, best.cost) << what << " case " << n;  // bit for bit
  for (int j = 0; j < p.control_horizon; ++j)
    ASSERT_EQ(d.sequence[j], best.sequence[j]) << what << " case " << n << " j " << j;
  EXPECT_EQ(d.switch_state, best.sequence[0]);
}

void random_states(int nu, int cases, std::uint64_t seed) {
  LimEnmpc<double> controller(params_for(nu));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int n = 0; n < cases; ++n) {
    const EnmpcInput<double> input = random_input(rng, controller);
    controller.reset(static_cast<SwitchIndex>(rng() % 8), -150 + 300 * unit(rng));
    expect_exact(controller, input, "random", n);
  }
}

TEST(SearchExact, RandomStatesNu1) {
  random_states(1, 4000, 11);
}
TEST(SearchExact, RandomStatesNu2) {
  random_states(2, 2000, 12);
}
TEST(SearchExact, RandomStatesNu3) {
  random_states(3, 400, 13);
}
TEST(SearchExact, RandomStatesNu4) {
  random_states(4, 40, 14);
}
TEST(SearchExact, RandomStatesNu5) {
  random_states(5, 6, 15);
}

TEST(SearchExact, TiesGoToTheFirstSequenceInUOrder) {
  // With Q = Pi = 0 only switchings cost: from (1,0,0) staying costs 0 and (0,0,0), (1,1,0),
  // (1,0,1) cost 1 each, so u(k+1) after staying is free; every tie must go to the first.
  EnmpcParams<double> p = params_for(3);
  p.Q = 0;
  p.paper_objective()->Pi = 0;
  LimEnmpc<double> controller(p);
  std::mt19937_64 rng(5);
  for (int n = 0; n < 50; ++n) {
    const EnmpcInput<double> input = random_input(rng, controller);
    controller.reset(static_cast<SwitchIndex>(n % 8));
    expect_exact(controller, input, "ties", n);
  }
}

// The controller as it runs in the loop (its J_opt seeded by its previous optimum) on the
// states of the paper's experiments, every `stride`-th step compared with the enumeration.
void recorded_states(int nu, double speed, int stride) {
  const sim::Scenario scenario = bench::experiment(speed, nu);
  const std::vector<bench::RecordedStep> steps = bench::record_steps(scenario);
  ASSERT_EQ(steps.size(), 10000u);
  LimEnmpc<double> controller(bench::controller_params(scenario));
  for (std::size_t k = 0; k < steps.size(); ++k) {
    ASSERT_EQ(controller.applied(), steps[k].previous);  // the replay is the recorded run
    ASSERT_EQ(controller.integral_error(), steps[k].integral_error);
    if (k % static_cast<std::size_t>(stride) == 0) {
      expect_exact(controller, steps[k].input, "recorded", static_cast<int>(k));
    } else {
      controller.step(steps[k].input);
    }
  }
}

TEST(SearchExact, RecordedStatesNu1) {
  recorded_states(1, 2.0, 7);
  recorded_states(1, 0.1, 7);
}
TEST(SearchExact, RecordedStatesNu2) {
  recorded_states(2, 2.0, 23);
  recorded_states(2, 0.1, 23);
}
TEST(SearchExact, RecordedStatesNu3) {
  recorded_states(3, 2.0, 211);
  recorded_states(3, 0.1, 211);
}
TEST(SearchExact, RecordedStatesNu4) {
  recorded_states(4, 2.0, 1999);
}
TEST(SearchExact, RecordedStatesNu5) {
  recorded_states(5, 0.1, 4999);
}

TEST(SearchExact, FloatCompilesAndDecides) {
  EnmpcParams<float> p;
  p.control_horizon = 3;
  set_default_schedule(p);
  LimEnmpc<float> controller(p);
  EnmpcInput<float> input;
  input.measured = {5.f, 0.f, 0.2f, 0.f, 1.f};
  input.w.fill(1.02f);
  const auto d = controller.step(input);
  EXPECT_TRUE(d.feasible);
  EXPECT_LT(d.switch_state, kSwitchStateCount);
}

// Anytime mode.

TEST(SearchAnytime, AmpleBudgetIsExact) {
  EnmpcParams<double> p = params_for(3);
  p.node_budget = 1u << 30;
  LimEnmpc<double> controller(p);
  std::mt19937_64 rng(21);
  for (int n = 0; n < 100; ++n) {
    controller.reset(static_cast<SwitchIndex>(n % 8));
    expect_exact(controller, random_input(rng, controller), "ample budget", n);
  }
}

TEST(SearchAnytime, TightBudgetStopsEarlyFlagsItAndAppliesAFeasibleSequence) {
  EnmpcParams<double> exact_params = params_for(4);
  EnmpcParams<double> p = exact_params;
  p.node_budget = 200;
  LimEnmpc<double> bounded(p), exact(exact_params);
  std::mt19937_64 rng(22);
  int exhausted = 0, worse = 0;
  for (int n = 0; n < 40; ++n) {
    const EnmpcInput<double> input = random_input(rng, bounded);
    const auto previous = static_cast<SwitchIndex>(n % 8);
    bounded.reset(previous);
    exact.reset(previous);
    const auto d = bounded.step(input);
    const auto best = exact.step(input);
    ASSERT_FALSE(d.fault);
    EXPECT_LE(d.nodes, 200u);
    ASSERT_LT(d.switch_state, kSwitchStateCount);
    if (!d.budget_exhausted) {
      EXPECT_EQ(d.cost, best.cost);
      continue;
    }
    ++exhausted;
    if (!d.feasible) continue;
    // What it applies is a real sequence with its real cost, never better than the optimum.
    const std::vector<int> sequence(d.sequence.begin(), d.sequence.begin() + 4);
    const test::Score s =
        test::score(p, test::lim_start(input.measured, 0.0, previous, input.w.data()), sequence);
    ASSERT_TRUE(s.feasible);
    EXPECT_EQ(d.cost, s.cost);
    EXPECT_GE(d.cost, best.cost);
    worse += d.cost > best.cost;
  }
  EXPECT_GT(exhausted, 0);
  ::testing::Test::RecordProperty("worse_than_optimum", worse);
}

TEST(SearchAnytime, BudgetIsDeterministic) {
  EnmpcParams<double> p = params_for(5);
  p.node_budget = 3000;
  LimEnmpc<double> a(p), b(p);
  std::mt19937_64 rng(23);
  for (int n = 0; n < 20; ++n) {
    const EnmpcInput<double> input = random_input(rng, a);
    const auto da = a.step(input);
    const auto db = b.step(input);
    EXPECT_EQ(da.switch_state, db.switch_state);
    EXPECT_EQ(da.nodes, db.nodes);
    EXPECT_EQ(da.budget_exhausted, db.budget_exhausted);
  }
  EXPECT_EQ(a.counters().budget_exhausted_steps, b.counters().budget_exhausted_steps);
}

TEST(SearchAnytime, ZeroBudgetStillReturnsAValidStateWithoutSwitching) {
  EnmpcParams<double> p = params_for(2);
  p.node_budget = 0;
  LimEnmpc<double> controller(p);
  controller.reset(3);
  EnmpcInput<double> input;
  input.measured = {5, 0, 0.2, 0, 1};
  input.w.fill(1.0);
  const auto d = controller.step(input);
  EXPECT_TRUE(d.budget_exhausted);
  EXPECT_FALSE(d.fault);
  EXPECT_EQ(d.switch_state, 3);  // nothing evaluated: hold u(k-1)
  EXPECT_EQ(d.nodes, 0u);
}

TEST(SearchAnytime, InfeasibleStartStaysWithinTheBudget) {
  // Flux beyond 0.45 Wb decays far too slowly to come back within the horizon: no sequence
  // is feasible, and the exhaustive least-violating scan (8^5 x 7 steps) must not run.
  EnmpcParams<double> p = params_for(5);
  p.node_budget = 5000;
  LimEnmpc<double> controller(p);
  controller.reset(2);
  EnmpcInput<double> input;
  input.measured = {5, 0, 0.6, 0, 1};
  input.w.fill(1.0);
  const auto d = controller.step(input);
  EXPECT_FALSE(d.feasible);
  EXPECT_TRUE(d.budget_exhausted);
  EXPECT_FALSE(d.fault);
  EXPECT_LE(d.nodes, 5000u);
  EXPECT_EQ(d.switch_state, 2);  // holds u(k-1)
  EXPECT_EQ(controller.counters().infeasible_steps, 1u);
  EXPECT_EQ(controller.counters().budget_exhausted_steps, 1u);

  // Without a budget the same state gets the least-violating sequence.
  LimEnmpc<double> exact(params_for(5));
  exact.reset(2);
  const auto e = exact.step(input);
  EXPECT_FALSE(e.feasible);
  EXPECT_FALSE(e.budget_exhausted);
  EXPECT_GT(e.nodes, 200000u);
}

}  // namespace
}  // namespace enmpc
