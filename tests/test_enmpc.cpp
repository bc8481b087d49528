// The ENMPC controller against the exhaustive enumeration of objective (13)
// (enumeration_oracle.hpp) on thousands of random states; eq (14); faults; the infeasible
// fallback.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "enmpc/control/enmpc.hpp"
#include "enumeration_oracle.hpp"

namespace enmpc {
namespace {

using test::kInf;
using test::Optimum;

struct RandomCase {
  LimState<double> x;
  double E;
  int previous;
  // Zeroed past reference_count() too: step() checks every entry is finite.
  std::array<double, kMaxPredictionSteps + 2> w{};
};

RandomCase random_case(std::mt19937_64& rng, const LimEnmpc<double>& controller) {
  std::uniform_real_distribution<double> unit(0, 1);
  RandomCase c;
  const double current = 45 * std::sqrt(unit(rng)), current_angle = 2 * M_PI * unit(rng);
  const double flux = 0.44 * std::sqrt(unit(rng)), flux_angle = 2 * M_PI * unit(rng);
  c.x = {current * std::cos(current_angle), current * std::sin(current_angle),
         flux * std::cos(flux_angle), flux * std::sin(flux_angle), -0.5 + 3 * unit(rng)};
  c.E = -150 + 300 * unit(rng);
  c.previous = static_cast<int>(rng() % 8);
  const double w0 = c.x.v + 0.1 * (unit(rng) - 0.5), slope = 20 * (unit(rng) - 0.5);  // [m/s^2]
  for (int i = 0; i < controller.reference_count(); ++i)
    c.w[i] = w0 + slope * controller.reference_time(i) * controller.params().Ts;
  return c;
}

void expect_matches_exhaustive(int nu, int cases, std::uint64_t seed) {
  EnmpcParams<double> p;
  p.control_horizon = nu;
  set_default_schedule(p);
  p.P = {3, 2, 1, 1, 1, 1};  // decreasing, as (12) asks, so the weights per step matter
  LimEnmpc<double> controller(p);
  std::mt19937_64 rng(seed);
  int feasible = 0, infeasible = 0;
  for (int n = 0; n < cases; ++n) {
    const RandomCase c = random_case(rng, controller);
    controller.reset(static_cast<SwitchIndex>(c.previous), c.E);
    EnmpcInput<double> input;
    input.measured = c.x;
    input.w = c.w;
    const Optimum best = test::enumerate(p, test::lim_start(c.x, c.E, c.previous, c.w.data()));
    const EnmpcDecision<double> d = controller.step(input);
    ASSERT_FALSE(d.fault);
    if (best.sequence.empty()) {
      EXPECT_FALSE(d.feasible) << "case " << n;
      ++infeasible;
      continue;
    }
    ++feasible;
    ASSERT_TRUE(d.feasible) << "case " << n;
    EXPECT_EQ(d.cost, best.cost) << "case " << n;  // bit for bit
    EXPECT_EQ(d.switch_state, best.sequence[0]) << "case " << n << " cost " << best.cost;
    for (int j = 0; j < nu; ++j) EXPECT_EQ(d.sequence[j], best.sequence[j]);
  }
  EXPECT_GT(feasible, cases / 2);
  ::testing::Test::RecordProperty("infeasible_cases", infeasible);
}

TEST(EnmpcSearch, MatchesExhaustiveEnumerationNu1) {
  expect_matches_exhaustive(1, 5000, 1);
}
TEST(EnmpcSearch, MatchesExhaustiveEnumerationNu2) {
  expect_matches_exhaustive(2, 3000, 2);
}
TEST(EnmpcSearch, MatchesExhaustiveEnumerationNu3) {
  expect_matches_exhaustive(3, 1000, 3);
}

TEST(EnmpcSearch, IntegratedErrorEnteringTheCostMatchesExhaustive) {
  // Drive E(k) away from zero through eq (14) itself, then compare one decision.
  EnmpcParams<double> p;
  LimEnmpc<double> controller(p);
  EnmpcInput<double> input;
  input.measured = {10, 0, 0.2, 0, 1.0};
  input.w.fill(1.05);
  controller.step(input);
  controller.step(input);
  const double E = controller.integral_error();
  EXPECT_NEAR(E, 2 * 150 * 0.05, 1e-9);  // eq (14) twice: E += K (w - v)
  const int previous = controller.applied();
  const Optimum best =
      test::enumerate(p, test::lim_start(input.measured, E, previous, input.w.data()));
  const auto d = controller.step(input);
  ASSERT_FALSE(best.sequence.empty());
  EXPECT_EQ(d.cost, best.cost);
  EXPECT_EQ(d.switch_state, best.sequence[0]);
}

// Prediction steps the search spends on a state where every sequence is feasible if nothing
// is cut: each node above the last free input predicts its 8 children (8 per node), and the
// last free input is predicted for all 8 candidates and held to the end (8 per step).
std::uint64_t unpruned_tree_nodes(const EnmpcParams<double>& p) {
  std::uint64_t nodes = 0, at_depth = 1;
  for (int d = 0; d + 1 < p.control_horizon; ++d, at_depth *= 8) nodes += at_depth * 8;
  return nodes +
         at_depth * 8 * static_cast<std::uint64_t>(p.prediction_steps - p.control_horizon + 1);
}

TEST(EnmpcSearch, PrunesBelowTheFullEnumeration) {
  // On states well inside the limits (every sequence feasible, so only cost bounds can cut),
  // the search must spend clearly fewer prediction steps than the same tree without pruning
  // (8^Nu N from scratch is larger still) and still return the enumeration's optimum. Nu = 1
  // is left out: its 8 candidates are predicted in lock-step and there is no incumbent to
  // cut against before they finish (enmpc_search.hpp), so nothing is pruned by design.
  for (int nu = 2; nu <= 4; ++nu) {
    EnmpcParams<double> p;
    p.control_horizon = nu;
    set_default_schedule(p);
    LimEnmpc<double> controller(p);
    std::mt19937_64 rng(7 + nu);
    std::uniform_real_distribution<double> unit(0, 1);
    std::uint64_t nodes = 0, unpruned = 0;
    int compared = 0;
    for (int n = 0; n < (nu == 4 ? 60 : 300); ++n) {
      RandomCase c = random_case(rng, controller);
      c.x.i_alpha *= 0.4;  // at most 18 A and 0.26 Wb: far from 50 A and 0.45 Wb
      c.x.i_beta *= 0.4;
      c.x.lambda_alpha *= 0.6;
      c.x.lambda_beta *= 0.6;
      const test::LimStart start = test::lim_start(c.x, c.E, c.previous, c.w.data());
      bool all_feasible = true;
      test::for_each_sequence<test::TwoLevel>(nu, [&](const std::vector<int>& sequence) {
        all_feasible = all_feasible && test::score(p, start, sequence).feasible;
      });
      if (!all_feasible) continue;
      const Optimum best = test::enumerate(p, start);
      controller.reset(static_cast<SwitchIndex>(c.previous), c.E);  // no seed: from scratch
      EnmpcInput<double> input;
      input.measured = c.x;
      input.w = c.w;
      const EnmpcDecision<double> d = controller.step(input);
      ASSERT_TRUE(d.feasible);
      EXPECT_EQ(d.cost, best.cost) << nu << " case " << n;
      EXPECT_EQ(d.switch_state, best.sequence[0]) << nu << " case " << n;
      nodes += d.nodes;
      unpruned += unpruned_tree_nodes(p);
      ++compared;
    }
    ASSERT_GT(compared, nu == 4 ? 40 : 200) << nu;
    // Measured: 42 % (Nu = 2), 22 % (3), 12 % (4) of the unpruned tree.
    EXPECT_LT(nodes * 2, unpruned) << "Nu " << nu << ": " << nodes << " of " << unpruned;
  }
}

TEST(EnmpcIntegral, Eq14AccumulatesAndSaturatesAtTheLimit) {
  EnmpcParams<double> p;
  p.paper_objective()->integral_limit = 10;
  LimEnmpc<double> controller(p);
  EnmpcInput<double> input;
  input.measured.v = 0.5;
  input.w.fill(0.52);
  controller.step(input);
  EXPECT_NEAR(controller.integral_error(), 150 * 0.02, 1e-12);
  for (int k = 0; k < 10; ++k) controller.step(input);
  EXPECT_DOUBLE_EQ(controller.integral_error(), 10);
  input.w.fill(0.48);
  controller.step(input);
  EXPECT_NEAR(controller.integral_error(), 10 - 150 * 0.02, 1e-12);  // unwinds at once
}

TEST(EnmpcFaults, NonFiniteInputGivesAValidZeroStateAndAFaultFlag) {
  LimEnmpc<double> controller(EnmpcParams<double>{});
  controller.reset(0);  // (1,0,0): the nearest zero state is (0,0,0), one transition away
  EnmpcInput<double> input;
  input.measured = {1, 1, 0.1, 0.1, 1};
  input.w.fill(1);
  input.measured.i_alpha = NAN;
  auto d = controller.step(input);
  EXPECT_TRUE(d.fault);
  EXPECT_EQ(d.switch_state, kZeroLow);
  EXPECT_EQ(controller.integral_error(), 0);
  controller.reset(3);  // (1,1,0): nearest zero state is (1,1,1)
  input.measured.i_alpha = 1;
  input.w[2] = INFINITY;
  d = controller.step(input);
  EXPECT_TRUE(d.fault);
  EXPECT_EQ(d.switch_state, kZeroHigh);
  EXPECT_EQ(controller.counters().fault_steps, 1u);
}

TEST(EnmpcIntegral, AnInfiniteLimitIsNotASetting) {
  // Found by fuzz_controllers: with |E| unguarded, E ran to infinity and then to NaN for good.
  EnmpcParams<double> p;
  p.paper_objective()->integral_limit = INFINITY;
  LimEnmpc<double> controller;
  EXPECT_EQ(controller.configure(p), Error::kEnmpcNonPositiveIntegralLimit);
  p.paper_objective()->integral_limit = 1e300;  // huge but finite: E saturates and stays finite
  p.paper_objective()->K = 1e300;
  ASSERT_EQ(controller.configure(p), Error::kNone);
  EnmpcInput<double> input;
  input.measured = {1, 0, 0.1, 0, 0.0};
  input.w.fill(1.0);
  for (int k = 0; k < 5; ++k) controller.step(input);
  EXPECT_TRUE(std::isfinite(controller.integral_error()));
}

TEST(EnmpcFaults, InvalidSettingsAreReportedAndEveryStepFaults) {
  EnmpcParams<double> p;
  p.control_horizon = 0;
  LimEnmpc<double> controller;
  EXPECT_EQ(controller.configure(p), Error::kEnmpcControlHorizonRange);
  p.control_horizon = 7;
  EXPECT_EQ(controller.configure(p), Error::kEnmpcControlHorizonRange);
  p = {};
  EXPECT_EQ(controller.configure(p, LimMachine<double>(), TwoLevelConverter<double>({-1})),
            Error::kTwoLevelNonPositiveVdc);
  LimParameters<double> massless;
  massless.M = 0;
  EXPECT_EQ(controller.configure(p, LimMachine<double>(massless)), Error::kLimNonPositiveMass);
  EnmpcInput<double> input;
  const auto d = controller.step(input);
  EXPECT_TRUE(d.fault);
  EXPECT_LT(d.switch_state, kSwitchStateCount);
}

TEST(EnmpcConstraints, WhenNothingIsFeasibleTheLeastViolatingSequenceIsApplied) {
  EnmpcParams<double> p;
  p.current_max = 20;
  LimEnmpc<double> controller(p);
  std::mt19937_64 rng(11);
  for (int n = 0; n < 200; ++n) {
    // 30 A already: every prediction breaks the 20 A limit.
    const double angle = 2 * M_PI * static_cast<double>(rng() % 1000) / 1000;
    EnmpcInput<double> input;
    input.measured = {30 * std::cos(angle), 30 * std::sin(angle), 0.1, 0.0, 1.0};
    input.w.fill(1.0);
    const int previous = static_cast<int>(rng() % 8);
    controller.reset(static_cast<SwitchIndex>(previous));
    const test::LimStart start = test::lim_start(input.measured, 0.0, previous, input.w.data());
    ASSERT_TRUE(test::enumerate(p, start).sequence.empty());
    const Optimum least = test::least_violating(p, start);
    const auto d = controller.step(input);
    EXPECT_FALSE(d.feasible);
    EXPECT_FALSE(d.fault);
    // The least worst-case violation, then the least cost, then the first: bit for bit.
    ASSERT_FALSE(least.sequence.empty());
    EXPECT_EQ(d.switch_state, least.sequence[0]) << n;
    EXPECT_EQ(d.cost, least.cost) << n;
  }
  EXPECT_EQ(controller.counters().infeasible_steps, 1u);  // reset() clears the count each case
}

TEST(EnmpcConstraints, FeasibleDecisionsKeepEveryPredictedStateInsideTheLimits) {
  EnmpcParams<double> p;
  p.control_horizon = 2;
  set_default_schedule(p);
  LimEnmpc<double> controller(p);
  std::mt19937_64 rng(5);
  for (int n = 0; n < 1000; ++n) {
    const RandomCase c = random_case(rng, controller);
    controller.reset(static_cast<SwitchIndex>(c.previous));
    EnmpcInput<double> input;
    input.measured = c.x;
    input.w = c.w;
    const auto d = controller.step(input);
    if (!d.feasible) continue;
    const std::vector<int> sequence(d.sequence.begin(), d.sequence.begin() + 2);
    EXPECT_LE(test::score(p, test::lim_start(c.x, 0, c.previous, c.w.data()), sequence).violation,
              1.0);
  }
}

TEST(EnmpcDelay, WithOnePeriodDelayTheDecisionIsAppliedAtTheNextStep) {
  EnmpcParams<double> p;
  p.computation_delay = 1;
  LimEnmpc<double> controller(p);
  EnmpcInput<double> input;
  input.measured = {10, 5, 0.2, 0.05, 1.0};
  SwitchIndex decided_before = controller.applied();
  for (int k = 0; k < 20; ++k) {
    input.w.fill(1.0 + 0.01 * k);
    const auto d = controller.step(input);
    EXPECT_EQ(controller.applied(), decided_before) << "step " << k;
    decided_before = d.switch_state;
  }
  EXPECT_EQ(controller.reference_time(0), 0);
  EXPECT_EQ(controller.reference_time(1), 1);
  EXPECT_EQ(controller.reference_time(2), 2);
  EXPECT_EQ(controller.reference_time(5), 11);
}

TEST(EnmpcParamsTest, DefaultSchedules) {
  EnmpcParams<double> p;
  EXPECT_EQ(p.horizon_periods(), 10);  // Ts, Ts, 4Ts, 4Ts
  p.control_horizon = 2;
  set_default_schedule(p);
  EXPECT_EQ(p.prediction_steps, 4);
  EXPECT_EQ(p.horizon_periods(), 10);
  p.control_horizon = 5;
  set_default_schedule(p);
  EXPECT_EQ(p.prediction_steps, 7);
  EXPECT_EQ(p.step_multiples[4], 1);
  EXPECT_EQ(p.step_multiples[5], 4);
  EXPECT_EQ(p.horizon_periods(), 13);
}

TEST(EnmpcFloat, FloatControllerRunsAndAgreesOnAPlainState) {
  EnmpcParams<float> pf;
  LimEnmpc<float> f(pf, LimMachine<float>(LimParameters<double>{}.as<float>()));
  LimEnmpc<double> d(EnmpcParams<double>{});
  EnmpcInput<float> in_f;
  EnmpcInput<double> in_d;
  in_f.measured = {12.f, -4.f, 0.15f, 0.2f, 1.0f};
  in_d.measured = {12, -4, 0.15, 0.2, 1.0};
  in_f.w.fill(1.02f);
  in_d.w.fill(1.02);
  const auto a = f.step(in_f);
  const auto b = d.step(in_d);
  EXPECT_TRUE(a.feasible);
  EXPECT_EQ(a.switch_state, b.switch_state);
}

}  // namespace
}  // namespace enmpc
