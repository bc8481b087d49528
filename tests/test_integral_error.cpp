// Eq (14), E(k+1) = E(k) + K (w - v) clamped to +-limit, implemented once (integrate_clamped
// in enmpc_search.hpp) for the controller and the searches, with one NaN rule.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "enmpc/control/enmpc.hpp"

namespace enmpc {
namespace {

TEST(IntegralError, AddsTheIncrementAndSaturatesAtTheLimit) {
  EXPECT_EQ(integrate_clamped(1.0, 2.0, 10.0), 3.0);
  EXPECT_EQ(integrate_clamped(9.0, 5.0, 10.0), 10.0);
  EXPECT_EQ(integrate_clamped(-9.0, -5.0, 10.0), -10.0);
  EXPECT_EQ(integrate_clamped(4.0, std::numeric_limits<double>::infinity(), 10.0), 10.0);
  EXPECT_EQ(integrate_clamped(1.5f, 2.0f, 10.0f), 3.5f);
}

TEST(IntegralError, ANanIncrementIntegratesNothing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(integrate_clamped(4.0, nan, 10.0), 4.0);
  EXPECT_EQ(integrate_clamped(-2.5f, std::numeric_limits<float>::quiet_NaN(), 10.0f), -2.5f);
  // inf - inf: K = 0 times an overflowed w - v is NaN too.
  EXPECT_EQ(integrate_clamped(4.0, 0.0 * std::numeric_limits<double>::infinity(), 10.0), 4.0);
}

TEST(IntegralError, TheControllerIntegratesWithTheSameFunction) {
  EnmpcParams<double> p;
  p.paper_objective()->K = 0;  // E(k+1) = E(k) + 0 x (w - v): NaN once w - v overflows
  LimEnmpc<double> controller(p);
  controller.reset(kZeroLow, 7.0);
  EnmpcInput<double> input;
  input.measured.v = -1e308;
  for (double& w : input.w) w = 1e308;  // w - v = inf
  controller.step(input);
  EXPECT_EQ(controller.integral_error(), integrate_clamped(7.0, 0.0 * (1e308 + 1e308), 1000.0));
  EXPECT_EQ(controller.integral_error(), 7.0);
}

}  // namespace
}  // namespace enmpc
