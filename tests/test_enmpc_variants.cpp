// The ENMPC controller's settings that the other exactness tests leave at their defaults,
// each against an exhaustive enumeration written here from their documentation
// (docs/controller.md, enmpc_params.hpp): E-hat per step (kPerStep) and frozen (kFrozen),
// the measured load (LoadKnowledge::kMeasured), and a one-period computation delay.
// Bit for bit: same cost, same sequence, first minimum in U order.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "enmpc/control/enmpc.hpp"

namespace enmpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// E-hat added over prediction step j of n_j periods (docs/controller.md):
//   scaled: n_j K (w - v);  per-step: K (w - v);  frozen: E-hat(k+1) = E(k) + K (w(k) - v(k))
//   by eq (14), then held.
double integral_gain(const EnmpcParams<double>& p, int j) {
  switch (p.integral_prediction) {
    case IntegralPrediction::kScaledByStepLength:
      return p.K * p.step_multiples[j];
    case IntegralPrediction::kPerStep:
      return p.K;
    case IntegralPrediction::kFrozen:
      return j == 0 ? p.K : 0.0;
  }
  return 0;
}

// Objective (13) of one sequence from x with E-hat = E and u(k-1) = previous, w[j] = w at the
// start of step j, predicted with load force `load`; infinity if a limit breaks.
double objective(const EnmpcParams<double>& p, LimState<double> x, double E, int previous,
                 const std::vector<int>& sequence, const double* w, double load) {
  const auto model = LimCoefficients<double>::from(p.model);
  double cost = 0;
  int u_prev = previous;
  for (int j = 0; j < p.prediction_steps; ++j) {
    const int u = j < p.control_horizon ? sequence[j] : sequence[p.control_horizon - 1];
    if (j < p.control_horizon)
      cost += p.P[j] * transitions(kSwitchStates[u_prev], kSwitchStates[u]);
    E = std::clamp(E + integral_gain(p, j) * (w[j] - x.v), -p.integral_limit,
                   p.integral_limit);  // eq 14
    const int n = p.step_multiples[j];
    x = euler_step(model, x, primary_voltage(kSwitchStates[u], p.vdc), load, n * p.Ts);
    if (std::hypot(x.lambda_alpha, x.lambda_beta) > p.flux_max ||
        std::hypot(x.i_alpha, x.i_beta) > p.current_max)
      return kInf;
    cost += p.Q * (x.v - w[j + 1]) * (x.v - w[j + 1]) + p.Pi * E * E;  // objective 13
    u_prev = u;
  }
  return cost;
}

struct Optimum {
  std::vector<int> sequence;
  double cost = kInf;
};

Optimum enumerate_all(const EnmpcParams<double>& p, const LimState<double>& x, double E,
                      int previous, const double* w, double load) {
  Optimum best;
  int count = 1;
  for (int j = 0; j < p.control_horizon; ++j) count *= 8;
  std::vector<int> sequence(p.control_horizon);
  for (int index = 0; index < count; ++index) {
    for (int j = p.control_horizon - 1, rest = index; j >= 0; --j, rest /= 8)
      sequence[j] = rest % 8;
    const double cost = objective(p, x, E, previous, sequence, w, load);
    if (cost < best.cost) best = {sequence, cost};  // strict: the first minimum stays
  }
  return best;
}

EnmpcParams<double> params_for(int nu) {
  EnmpcParams<double> p;
  p.control_horizon = nu;
  set_default_schedule(p);
  p.P = {3, 2, 1, 1, 1, 1};
  return p;
}

struct Case {
  EnmpcInput<double> input;
  double integral;
  SwitchIndex previous;
};

Case random_case(std::mt19937_64& rng, const Enmpc<double>& controller) {
  std::uniform_real_distribution<double> unit(0, 1);
  const double current = 45 * std::sqrt(unit(rng)), current_angle = 2 * M_PI * unit(rng);
  const double flux = 0.44 * std::sqrt(unit(rng)), flux_angle = 2 * M_PI * unit(rng);
  Case c;
  c.input.measured = {current * std::cos(current_angle), current * std::sin(current_angle),
                      flux * std::cos(flux_angle), flux * std::sin(flux_angle),
                      -0.5 + 3 * unit(rng)};
  c.input.load_force = 400 * (unit(rng) - 0.5);  // [N]
  const double w0 = c.input.measured.v + 0.1 * (unit(rng) - 0.5);
  const double slope = 20 * (unit(rng) - 0.5);  // [m/s^2]
  for (int i = 0; i < controller.reference_count(); ++i)
    c.input.w[i] = w0 + slope * controller.reference_time(i) * controller.params().Ts;
  c.integral = -150 + 300 * unit(rng);
  c.previous = static_cast<SwitchIndex>(rng() % 8);
  return c;
}

// Compares one decision with the optimum; returns whether some sequence was feasible.
bool expect_decision(const EnmpcDecision<double>& d, const Optimum& best, int nu, int n) {
  EXPECT_FALSE(d.fault) << n;
  if (best.cost == kInf) {
    EXPECT_FALSE(d.feasible) << n;
    return false;
  }
  EXPECT_TRUE(d.feasible) << n;
  EXPECT_EQ(d.cost, best.cost) << n;  // bit for bit
  for (int j = 0; j < nu; ++j) EXPECT_EQ(d.sequence[j], best.sequence[j]) << n << " j " << j;
  return true;
}

// No delay: the prediction starts at x(k) with E(k), u(k-1) and w(k..k+10).
void expect_exact_without_delay(EnmpcParams<double> p, int cases, std::uint64_t seed) {
  Enmpc<double> controller(p);
  std::mt19937_64 rng(seed);
  int feasible = 0;
  for (int n = 0; n < cases && !::testing::Test::HasFailure(); ++n) {
    const Case c = random_case(rng, controller);
    controller.reset(c.previous, c.integral);
    const double load = p.load_knowledge == LoadKnowledge::kMeasured ? c.input.load_force : 0.0;
    const Optimum best = enumerate_all(p, c.input.measured, controller.integral_error(), c.previous,
                                       c.input.w.data(), load);
    feasible += expect_decision(controller.step(c.input), best, p.control_horizon, n);
  }
  EXPECT_GT(feasible, cases / 2);
}

TEST(EnmpcVariants, PerStepIntegralIsTheEnumeration) {
  for (int nu = 1; nu <= 3; ++nu) {
    EnmpcParams<double> p = params_for(nu);
    p.integral_prediction = IntegralPrediction::kPerStep;
    expect_exact_without_delay(p, nu == 3 ? 200 : 1000, 100 + nu);
  }
}

// kFrozen: docs/controller.md and enmpc_params.hpp say E-hat = E-hat(k+1) over the whole
// horizon; the search held E(k) instead (integral gain 0 from the first step), one period
// stale, until the one-line fix in enmpc_search.hpp/enmpc.hpp (issue 12, i12-loop).
TEST(EnmpcVariants, FrozenIntegralIsTheEnumeration) {
  for (int nu = 1; nu <= 3; ++nu) {
    EnmpcParams<double> p = params_for(nu);
    p.integral_prediction = IntegralPrediction::kFrozen;
    expect_exact_without_delay(p, nu == 3 ? 200 : 1000, 110 + nu);
  }
}

TEST(EnmpcVariants, MeasuredLoadIsTheEnumeration) {
  for (int nu = 1; nu <= 3; ++nu) {
    EnmpcParams<double> p = params_for(nu);
    p.load_knowledge = LoadKnowledge::kMeasured;
    expect_exact_without_delay(p, nu == 3 ? 200 : 1000, 120 + nu);
  }
}

TEST(EnmpcVariants, MeasuredLoadChangesDecisions) {
  // So the test above can tell a predictor that ignores the load from one that uses it.
  EnmpcParams<double> p = params_for(1);
  EnmpcParams<double> q = p;
  q.load_knowledge = LoadKnowledge::kMeasured;
  Enmpc<double> without(p), with(q);
  std::mt19937_64 rng(130);
  int differ = 0;
  for (int n = 0; n < 500; ++n) {
    const Case c = random_case(rng, with);
    without.reset(c.previous, c.integral);
    with.reset(c.previous, c.integral);
    differ += without.step(c.input).switch_state != with.step(c.input).switch_state;
  }
  EXPECT_GT(differ, 10);
}

// One-period delay (enmpc_params.hpp): the decision acts from k+1, so the controller first
// predicts the running period under the state already committed (the decision of k-1, or
// the reset state), with E(k+1) = E(k) + K (w(k) - v(k)) by eq (14), then optimises from
// x(k+1) with w(k+1..k+11) and T counted from the committed state. Two steps per case, so the
// committed state differs from the applied one on the second.
TEST(EnmpcVariants, OnePeriodDelayIsTheEnumeration) {
  for (int nu = 1; nu <= 3; ++nu)
    for (LoadKnowledge knowledge : {LoadKnowledge::kNone, LoadKnowledge::kMeasured}) {
      EnmpcParams<double> p = params_for(nu);
      p.computation_delay = 1;
      p.load_knowledge = knowledge;
      const auto model = LimCoefficients<double>::from(p.model);
      Enmpc<double> controller(p);
      std::mt19937_64 rng(140 + nu);
      const int cases = nu == 3 ? 100 : 500;
      int feasible = 0;
      for (int n = 0; n < cases && !::testing::Test::HasFailure(); ++n) {
        Case c = random_case(rng, controller);
        controller.reset(c.previous, c.integral);
        SwitchIndex committed = c.previous;
        for (int step = 0; step < 2; ++step) {
          const double load = knowledge == LoadKnowledge::kMeasured ? c.input.load_force : 0.0;
          const LimState<double> x = c.input.measured;
          const LimState<double> x1 = euler_step(
              model, x, primary_voltage(kSwitchStates[committed], p.vdc), load, p.Ts);  // 1-5
          const double E1 = std::clamp(controller.integral_error() + p.K * (c.input.w[0] - x.v),
                                       -p.integral_limit,
                                       p.integral_limit);  // eq 14
          const Optimum best = enumerate_all(p, x1, E1, committed, c.input.w.data() + 1, load);
          const EnmpcDecision<double> d = controller.step(c.input);
          feasible += expect_decision(d, best, nu, n);
          EXPECT_EQ(controller.applied(), committed) << n;  // applied one period later
          committed = d.switch_state;
          // The next instant: the mover a little on, the reference a little on.
          c.input.measured = x1;
          for (double& w : c.input.w) w += 1e-4;
        }
      }
      EXPECT_GT(feasible, cases);  // of 2 x cases decisions
    }
}

}  // namespace
}  // namespace enmpc
