// float32 is safe for ENMPC (issue 13, docs/EMBEDDED.md):
//  - on the recorded states of both paper experiments (2 m/s and 0.1 m/s, Section V), the
//    float controller decides as the double one on all but <= 0.1 % of the steps;
//  - a float controller and estimator on the double plant give the closed-loop rms speed error
//    and transition rate of the double controller within 2 %. The closed loop is chaotic (a
//    1e-7 relative change of the plant's Rs moves a single run's rms error by several %), so
//    both are compared as means over the same ensemble of eight such perturbed runs.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "recorded_states.hpp"
#include "sim/metrics.hpp"
#include "sim/precision.hpp"
#include "sim/simulation.hpp"
#include "sim/trace_sink.hpp"

namespace enmpc {
namespace {

EnmpcInput<float> to_float(const EnmpcInput<double>& in) {
  EnmpcInput<float> out;
  out.measured = {float(in.measured.i_alpha), float(in.measured.i_beta),
                  float(in.measured.lambda_alpha), float(in.measured.lambda_beta),
                  float(in.measured.v)};
  out.load_force = float(in.load_force);
  for (std::size_t i = 0; i < in.w.size(); ++i) out.w[i] = float(in.w[i]);
  return out;
}

struct Mismatch {
  long steps = 0, differing = 0;
};

// Each recorded instant decided afresh from the recorded E(k) and u(k-1), in both arithmetics.
Mismatch mismatch(const sim::Scenario& scenario) {
  const EnmpcParams<double> params = bench::controller_params(scenario);
  Enmpc<double> reference(params);
  Enmpc<float> single(sim::with_scalar<float>(params));
  Mismatch m;
  for (const bench::RecordedStep& s : bench::record_steps(scenario)) {
    reference.reset(s.previous, s.integral_error);
    single.reset(s.previous, float(s.integral_error));
    const SwitchIndex d = reference.step(s.input).switch_state;
    const SwitchIndex f = single.step(to_float(s.input)).switch_state;
    ++m.steps;
    m.differing += d != f;
  }
  return m;
}

class FloatDecisions : public ::testing::TestWithParam<int> {};

TEST_P(FloatDecisions, DifferFromDoubleOnAtMostOnePerMilleOfRecordedStates) {
  const int nu = GetParam();
  Mismatch total;
  for (double speed : {2.0, 0.1}) {
    const Mismatch m = mismatch(bench::experiment(speed, nu));
    std::printf("Nu = %d, %.1f m/s: %ld of %ld decisions differ (%.4f %%)\n", nu, speed,
                m.differing, m.steps, 100.0 * double(m.differing) / double(m.steps));
    EXPECT_EQ(m.steps, 10000);
    total.steps += m.steps;
    total.differing += m.differing;
  }
  EXPECT_LE(double(total.differing), 1e-3 * double(total.steps));
}

INSTANTIATE_TEST_SUITE_P(Horizons, FloatDecisions, ::testing::Values(1, 2));

struct EnsembleMean {
  double rms_speed_error = 0, transitions_per_s = 0;
};

EnsembleMean closed_loop(double speed, sim::ControllerPrecision precision) {
  constexpr int kRuns = 8;
  EnsembleMean mean;
  for (int i = 0; i < kRuns; ++i) {
    sim::Scenario s = bench::experiment(speed, 1);
    s.controller.set("precision",
                     precision == sim::ControllerPrecision::kFloat ? "float" : "double");
    s.plant.set("rs_scale", 1 + (i - 3.5) * 2e-7);  // below any measurement of Rs
    const sim::SimulationResult result = sim::simulate(s);
    EXPECT_FALSE(result.failed) << result.failure;
    const sim::Metrics m = sim::compute_metrics(s, result);
    mean.rms_speed_error += m.rms_speed_error / kRuns;
    mean.transitions_per_s += m.transitions_per_s / kRuns;
  }
  return mean;
}

class FloatClosedLoop : public ::testing::TestWithParam<double> {};

TEST_P(FloatClosedLoop, MatchesDoubleWithinTwoPercent) {
  const double speed = GetParam();
  const EnsembleMean d = closed_loop(speed, sim::ControllerPrecision::kDouble);
  const EnsembleMean f = closed_loop(speed, sim::ControllerPrecision::kFloat);
  std::printf(
      "%.1f m/s: rms error double %.6f float %.6f m/s (%+.2f %%), transitions double "
      "%.1f float %.1f /s (%+.2f %%)\n",
      speed, d.rms_speed_error, f.rms_speed_error,
      100 * (f.rms_speed_error / d.rms_speed_error - 1), d.transitions_per_s, f.transitions_per_s,
      100 * (f.transitions_per_s / d.transitions_per_s - 1));
  EXPECT_NEAR(f.rms_speed_error / d.rms_speed_error, 1.0, 0.02);
  EXPECT_NEAR(f.transitions_per_s / d.transitions_per_s, 1.0, 0.02);
}

INSTANTIATE_TEST_SUITE_P(PaperExperiments, FloatClosedLoop, ::testing::Values(2.0, 0.1));

// The float loop is really float: its runs are not the double runs.
TEST(FloatClosedLoop, IsNotTheDoubleLoop) {
  sim::Scenario s = bench::experiment(2.0, 1);
  sim::TraceRecorder d, f;
  sim::simulate(s, &d);
  s.controller.set("precision", "float");
  sim::simulate(s, &f);
  bool estimate_differs = false;
  for (std::size_t k = 0; k < d.rows.size() && k < f.rows.size(); ++k)
    estimate_differs |= d.rows[k].lambda_est.alpha != f.rows[k].lambda_est.alpha;
  EXPECT_TRUE(estimate_differs);
}

}  // namespace
}  // namespace enmpc
