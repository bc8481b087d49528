// The C interface with its built-in flux estimator (eq 15) under bad current samples: a NaN,
// an infinity or an absurd value (beyond the documented plausibility bound) is a fault for
// that step only, without poisoning the estimator, so later good samples are used again and a
// single glitch does not leave limits_hit set; enmpc_reset refuses non-finite values.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "enmpc/enmpc.h"
#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "enmpc/model/integrators.hpp"
#include "enmpc/model/lim_machine.hpp"

namespace enmpc {
namespace {

// The simulated LIM (Table 2): RK4 with 10 sub-steps, the voltage held over each period.
class LimPlant {
 public:
  const LimState<double>& state() const { return x_; }
  void advance(const AlphaBeta<double>& voltage, double load, double period) {
    for (int i = 0; i < 10; ++i) x_ = rk4_step(machine_, x_, voltage, load, period / 10);
  }

 private:
  LimMachine<double> machine_{};
  LimState<double> x_{};
};

struct Step {
  int fault = 0, limits_hit = 0;
  unsigned switch_state = 0;
  double v = 0;  // plant speed after the period [m/s]
};

// The paper's 2 m/s experiment for `steps` periods (ramp over 0.2 s, 350 N), the C interface
// deciding from the measured currents and speed with its own estimator; at the periods in
// `glitches` the measured alpha current is replaced by `glitch`.
std::vector<Step> closed_loop(int steps, const std::vector<int>& glitches, double glitch) {
  std::vector<unsigned char> memory(enmpc_memory_size());
  enmpc_controller* c = nullptr;
  EXPECT_EQ(enmpc_init(memory.data(), memory.size(), &c), ENMPC_OK);
  enmpc_params p;
  enmpc_default_params(&p);
  EXPECT_EQ(enmpc_configure(c, &p), ENMPC_OK) << enmpc_message(c);
  LimPlant plant;
  std::vector<Step> out;
  for (int k = 0; k < steps; ++k) {
    const LimState<double>& x = plant.state();
    enmpc_measurements m{};
    m.i_alpha = x.i_alpha;
    m.i_beta = x.i_beta;
    m.v = x.v;
    for (int i = 0; i < enmpc_reference_count(c); ++i) {
      const double t = (k + enmpc_reference_time(c, i)) * p.Ts;
      m.w[i] = t < 0.2 ? 10.0 * t : 2.0;  // [m/s]
    }
    for (int g : glitches)
      if (k == g) m.i_alpha = glitch;
    enmpc_decision d{};
    EXPECT_EQ(enmpc_step(c, &m, &d), ENMPC_OK);
    plant.advance(primary_voltage(kSwitchStates[d.switch_state], p.vdc), 350.0, p.Ts);
    out.push_back({d.fault, d.limits_hit, d.switch_state, plant.state().v});
  }
  return out;
}

constexpr int kSteps = 3000;  // 0.3 s
constexpr int kGlitch = 1500;

// Mean speed over the last 50 ms [m/s] (the switching ripple averaged out).
double final_speed(const std::vector<Step>& run) {
  double sum = 0;
  for (std::size_t k = run.size() - 500; k < run.size(); ++k) sum += run[k].v;
  return sum / 500;
}

void expect_recovers(double glitch, const char* what) {
  const std::vector<Step> clean = closed_loop(kSteps, {}, 0.0);
  const std::vector<Step> run = closed_loop(kSteps, {kGlitch}, glitch);
  int faults = 0, limits_hit_after = 0;
  for (int k = 0; k < kSteps; ++k) {
    faults += run[k].fault;
    if (k > kGlitch) limits_hit_after += run[k].limits_hit;
    if (k < kGlitch) {
      ASSERT_EQ(run[k].switch_state, clean[k].switch_state) << what << " " << k;
    }
  }
  EXPECT_EQ(run[kGlitch].fault, 1) << what;
  EXPECT_EQ(faults, 1) << what << ": the bad sample faults its own step only";
  EXPECT_EQ(limits_hit_after, 0) << what << ": the estimate is not poisoned";
  // The drive goes on tracking: at the end as close to 2 m/s as without the glitch.
  EXPECT_NEAR(final_speed(run), final_speed(clean), 0.002) << what;
  EXPECT_NEAR(final_speed(run), 2.0, 0.005) << what;
}

TEST(CapiEstimator, ANanCurrentFaultsOnceAndLaterSamplesAreUsedAgain) {
  expect_recovers(std::numeric_limits<double>::quiet_NaN(), "NaN");
}
TEST(CapiEstimator, AnInfiniteCurrentFaultsOnceAndLaterSamplesAreUsedAgain) {
  expect_recovers(std::numeric_limits<double>::infinity(), "+Inf");
  expect_recovers(-std::numeric_limits<double>::infinity(), "-Inf");
}
TEST(CapiEstimator, AnAbsurdCurrentFaultsOnceAndLaterSamplesAreUsedAgain) {
  expect_recovers(1e100, "1e100 A");
  expect_recovers(1000.0, "1000 A");
  expect_recovers(-1000.0, "-1000 A");
}

TEST(CapiEstimator, ARunOfBadSamplesFaultsThemAllAndTheEstimatorBridgesTheGap) {
  std::vector<int> glitches;
  for (int k = kGlitch; k < kGlitch + 50; ++k) glitches.push_back(k);
  const std::vector<Step> run =
      closed_loop(kSteps, glitches, std::numeric_limits<double>::quiet_NaN());
  int faults = 0, limits_hit_after = 0;
  for (int k = 0; k < kSteps; ++k) {
    faults += run[k].fault;
    if (k > kGlitch + 50) limits_hit_after += run[k].limits_hit;
  }
  EXPECT_EQ(faults, 50);  // 5 ms without a current measurement, the zero vector applied
  // The estimator integrates the 5 ms it missed at the next usable sample (trapezoidal in the
  // current): without that its pure integrator keeps an offset of about Rs i 5 ms, and the
  // limits are hit and the mover stays about 0.45 m/s short (measured).
  EXPECT_EQ(limits_hit_after, 0);
  EXPECT_NEAR(final_speed(run), 2.0, 0.05);  // measured: 1.967 m/s, 0.15 s after
}

TEST(CapiEstimator, ResetRefusesNonFiniteValues) {
  std::vector<unsigned char> memory(enmpc_memory_size());
  enmpc_controller* c = nullptr;
  ASSERT_EQ(enmpc_init(memory.data(), memory.size(), &c), ENMPC_OK);
  EXPECT_EQ(enmpc_reset(c, 6, 0.0), ENMPC_ERROR_NOT_CONFIGURED);
  enmpc_params p;
  enmpc_default_params(&p);
  ASSERT_EQ(enmpc_configure(c, &p), ENMPC_OK);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {nan, inf, -inf}) {
    EXPECT_EQ(enmpc_reset(c, 6, bad), ENMPC_ERROR_PARAMS) << bad;
    EXPECT_NE(std::string(enmpc_message(c)).find("integral_error"), std::string::npos)
        << enmpc_message(c);
  }
  EXPECT_EQ(enmpc_reset(c, 8, 0.0), ENMPC_ERROR_PARAMS);  // not an index into U
  EXPECT_NE(std::string(enmpc_message(c)).find("previous"), std::string::npos);
  EXPECT_EQ(enmpc_reset(nullptr, 6, 0.0), ENMPC_ERROR_NULL);
  // A refused reset changes nothing: the controller still decides, without a fault.
  enmpc_measurements m{};
  m.i_alpha = 5;
  m.v = 1;
  for (double& w : m.w) w = 1.0;
  enmpc_decision d{};
  ASSERT_EQ(enmpc_step(c, &m, &d), ENMPC_OK);
  EXPECT_EQ(d.fault, 0);
  EXPECT_EQ(enmpc_reset(c, 3, 12.5), ENMPC_OK);
  ASSERT_EQ(enmpc_step(c, &m, &d), ENMPC_OK);
  EXPECT_EQ(d.fault, 0);
}

}  // namespace
}  // namespace enmpc
