// The ENMPC controller's settings that the other exactness tests leave at their defaults,
// each against the exhaustive enumeration (enumeration_oracle.hpp, written from their
// documentation: docs/controller.md, enmpc_params.hpp): the measured load
// (LoadKnowledge::kMeasured) and a one-period computation delay. Bit for bit: same cost, same
// sequence, first minimum in U order.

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

Case random_case(std::mt19937_64& rng, const LimEnmpc<double>& controller) {
  std::uniform_real_distribution<double> unit(0, 1);
  const double current = 45 * std::sqrt(unit(rng)), current_angle = 2 * M_PI * unit(rng);
  const double flux = 0.44 * std::sqrt(unit(rng)), flux_angle = 2 * M_PI * unit(rng);
  Case c;
  c.input.measured = {current * std::cos(current_angle), current * std::sin(current_angle),
                      flux * std::cos(flux_angle), flux * std::sin(flux_angle),
                      -0.5 + 3 * unit(rng)};
  c.input.load = 400 * (unit(rng) - 0.5);  // [N]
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
  LimEnmpc<double> controller(p);
  std::mt19937_64 rng(seed);
  int feasible = 0;
  for (int n = 0; n < cases && !::testing::Test::HasFailure(); ++n) {
    const Case c = random_case(rng, controller);
    controller.reset(c.previous, c.integral);
    const double load = p.load_knowledge == LoadKnowledge::kMeasured ? c.input.load : 0.0;
    const Optimum best =
        test::enumerate(p, test::lim_start(c.input.measured, controller.integral_error(),
                                           c.previous, c.input.w.data(), load));
    feasible += expect_decision(controller.step(c.input), best, p.control_horizon, n);
  }
  EXPECT_GT(feasible, cases / 2);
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
  LimEnmpc<double> without(p), with(q);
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
      const auto model = LimCoefficients<double>::from(LimParameters<double>{});  // Table 2
      LimEnmpc<double> controller(p);
      std::mt19937_64 rng(140 + nu);
      const int cases = nu == 3 ? 100 : 500;
      int feasible = 0;
      for (int n = 0; n < cases && !::testing::Test::HasFailure(); ++n) {
        Case c = random_case(rng, controller);
        controller.reset(c.previous, c.integral);
        SwitchIndex committed = c.previous;
        for (int step = 0; step < 2; ++step) {
          const double load = knowledge == LoadKnowledge::kMeasured ? c.input.load : 0.0;
          const LimState<double> x = c.input.measured;
          const LimState<double> x1 = euler_step(
              model, x, primary_voltage(kSwitchStates[committed], 400.0), load, p.Ts);  // 1-5
          const PaperObjective<double>& o = *p.paper_objective();
          const double E1 = std::clamp(controller.integral_error() + o.K * (c.input.w[0] - x.v),
                                       -o.integral_limit, o.integral_limit);  // eq 14
          const Optimum best =
              test::enumerate(p, test::lim_start(x1, E1, committed, c.input.w.data() + 1, load));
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
