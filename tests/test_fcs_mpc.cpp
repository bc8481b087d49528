// The long-horizon current FCS-MPC (control/fcs_mpc.hpp): its settings checks, its answer to
// nonsense, its decision against an independent exhaustive search of the simulated cost, and
// whole runs of the drive-quality operating point (start from rest, the limits, the harmonic
// current held as a regression of docs/controller.md's figure).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "enmpc/control/fcs_mpc.hpp"
#include "sim/fcs_mpc_loop.hpp"
#include "sim/metrics.hpp"
#include "sim/profiles.hpp"
#include "sim/scenario_file.hpp"
#include "sim/simulation.hpp"

namespace {

using enmpc::Error;
using enmpc::FcsMpc;
using enmpc::FcsMpcParams;

TEST(FcsMpc, RefusesImpossibleSettings) {
  const auto refused = [](auto change, Error want) {
    FcsMpcParams<double> p;
    change(p);
    FcsMpc<double> c;
    EXPECT_EQ(c.configure(p), want);
    // Configured wrongly it still answers with a valid switch state and the fault flag.
    const auto d = c.step({});
    EXPECT_TRUE(d.fault);
    EXPECT_LT(d.pattern.segments[0].state, enmpc::kSwitchStateCount);
  };
  refused([](auto& p) { p.horizon = 0; }, Error::kFcsMpcHorizonRange);
  refused([](auto& p) { p.horizon = enmpc::kFcsMpcMaxHorizon + 1; }, Error::kFcsMpcHorizonRange);
  refused([](auto& p) { p.switching_weight = 0; }, Error::kFcsMpcNonPositiveWeight);
  refused([](auto& p) { p.switching_weight = NAN; }, Error::kFcsMpcNonPositiveWeight);
  refused([](auto& p) { p.sampling_period = 0; }, Error::kFcsMpcPeriodRange);
  refused([](auto& p) { p.long_steps = 6; }, Error::kFcsMpcScheduleRange);
  refused([](auto& p) { p.vdc = -1; }, Error::kFcsMpcNonPositiveVdc);
  refused([](auto& p) { p.computation_delay = 2; }, Error::kFcsMpcDelayRange);
  refused([](auto& p) { p.node_budget = -1; }, Error::kFcsMpcNegativeBudget);
  refused([](auto& p) { p.rotor_flux_reference = 2; }, Error::kFcsMpcFluxNeedsTooMuchCurrent);
}

TEST(FcsMpc, NonsenseGivesAValidStateAndTheFaultFlag) {
  FcsMpc<double> c(FcsMpcParams<double>{});
  ASSERT_EQ(c.error(), Error::kNone);
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    enmpc::LimMeasurement<double> in;
    in.measured.i_alpha = bad;
    const auto d = c.step(in);
    EXPECT_TRUE(d.fault);
    EXPECT_EQ(d.pattern.segments[0].state, enmpc::kZeroLow);
  }
  EXPECT_EQ(c.counters().fault_steps, 2U);
}

// The decision is the first state of the sequence of least simulated cost over all 8^N, found
// here by brute force with RK4 on eqs 1-4 at the frozen speed and the references the controller
// reports (outer loop's id*, iq*, theta, omega_e).
TEST(FcsMpc, DecisionMinimisesTheSimulatedCostOverAllSequences) {
  FcsMpcParams<double> p;
  p.horizon = 3;
  p.switching_weight = 2;
  const enmpc::LimCoefficients<double> c = enmpc::LimCoefficients<double>::from(p.model);
  for (int trial = 0; trial < 6; ++trial) {
    FcsMpc<double> mpc(p);
    enmpc::LimMeasurement<double> in;
    const double angle = 0.7 * trial;
    in.measured = {6 * std::cos(angle + 0.8), 6 * std::sin(angle + 0.8), 0.2 * std::cos(angle),
                   0.2 * std::sin(angle), 0.3 * trial};
    in.w[0] = 0.3 * trial + 0.05;
    const auto d = mpc.step(in);
    ASSERT_FALSE(d.fault);
    const auto& r = d.references;
    double best = INFINITY;
    int best_first = -1;
    for (int code = 0; code < 512; ++code) {
      std::array<double, 4> x = {in.measured.i_alpha, in.measured.i_beta, in.measured.lambda_alpha,
                                 in.measured.lambda_beta};
      enmpc::SwitchVector last{0, 0, 0};  // a fresh controller starts from 000
      double cost = 0;
      for (int l = 0; l < 3; ++l) {
        const enmpc::SwitchVector u = enmpc::kSwitchStates[(code >> (3 * l)) & 7];
        const auto v = enmpc::primary_voltage(u, p.vdc);
        const auto f = [&](const std::array<double, 4>& y) {
          const auto dx = enmpc::derivative(
              c, enmpc::LimState<double>{y[0], y[1], y[2], y[3], in.measured.v}, v, 0.0);
          return std::array<double, 4>{dx.i_alpha, dx.i_beta, dx.lambda_alpha, dx.lambda_beta};
        };
        const double h = p.sampling_period;
        auto add = [](std::array<double, 4> y, const std::array<double, 4>& k, double s) {
          for (int i = 0; i < 4; ++i) y[i] += s * k[i];
          return y;
        };
        const auto k1 = f(x), k2 = f(add(x, k1, h / 2)), k3 = f(add(x, k2, h / 2)),
                   k4 = f(add(x, k3, h));
        for (int i = 0; i < 4; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        const double a = r.angle + r.electrical_speed * h * (l + 1);
        const double ia = std::cos(a) * r.id - std::sin(a) * r.iq;
        const double ib = std::sin(a) * r.id + std::cos(a) * r.iq;
        cost += (ia - x[0]) * (ia - x[0]) + (ib - x[1]) * (ib - x[1]) +
                p.switching_weight * enmpc::transitions(last, u);
        last = u;
      }
      if (best_first < 0 || cost < best - 1e-9 * (1 + best)) {
        best = cost;
        best_first = code & 7;
      }
    }
    EXPECT_EQ(d.pattern.segments[0].state, best_first) << "trial " << trial;
    EXPECT_NEAR(d.cost, best, 1e-7 * (1 + best));
  }
}

// On recorded states of the paper's 2 m/s experiment (ramp, load step): the controller's
// decision is the first state of the least-cost sequence of exhaustive enumeration of its own
// lattice, bit for bit, at every 400th step.
TEST(FcsMpc, DecisionEqualsExhaustiveEnumerationOnRecordedStates) {
  using namespace enmpc::sim;
  for (int horizon : {1, 3, 4}) {
    Scenario s;
    s.reference = ramp_then_hold(2.0, 0.2);
    s.controller.type = "fcs-mpc";
    s.controller.set("horizon", static_cast<double>(horizon));
    s.controller.set("switching_weight", 3.0);
    s.duration = 0.6;
    const std::vector<enmpc::LimMeasurement<double>> inputs = record_fcs_mpc_inputs(s);
    ASSERT_EQ(inputs.size(), 24000U);
    FcsMpc<double> mpc(fcs_mpc_params(s));
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      const auto d = mpc.step(inputs[k]);
      if (k % 400 != 0) continue;
      const auto& L = mpc.last_lattice().lattice;
      ASSERT_EQ(L.n, 3 * horizon);
      enmpc::LatticePoint<FcsMpc<double>::kMaxDim> u{}, best{};
      double best_cost = INFINITY;
      for (int code = 0; code < (1 << L.n); ++code) {
        for (int j = 0; j < L.n; ++j) u[j] = static_cast<std::uint8_t>((code >> j) & 1);
        const double c = enmpc::lattice_cost(L, u);
        if (c < best_cost) best_cost = c, best = u;
      }
      const enmpc::SwitchVector first{best[0], best[1], best[2]};
      EXPECT_EQ(enmpc::kSwitchStates[d.pattern.segments[0].state], first) << "step " << k;
      EXPECT_EQ(d.cost, best_cost + mpc.last_lattice().offset) << "step " << k;
    }
  }
}

// ---- Whole runs: 0 -> 2 m/s in 0.2 s from rest under a constant 350 N, steady from 0.5 s ----

enmpc::sim::Metrics run_at_2ms(double switching_weight, int horizon) {
  using namespace enmpc::sim;
  ScenarioFile file;
  std::string error;
  const std::string text = fmt::format(
      "duration = 1.0\nvdc = 400.0\n[reference]\nspeed = 2.0\nramp_time = 0.2\n[load]\n"
      "initial = 350.0\nsteps = []\n[analysis]\nsteady_from = 0.5\n[[controller]]\n"
      "type = \"fcs-mpc\"\nswitching_weight = {}\nhorizon = {}\n",
      switching_weight, horizon);
  EXPECT_TRUE(parse_scenario(text, "fcs_mpc_test.toml", file, error)) << error;
  const Scenario& s = file.runs.at(0);
  const SimulationResult r = simulate(s);
  EXPECT_FALSE(r.failed) << r.failure;
  return compute_metrics(s, r);
}

// lambda_u = 10 A^2, N = 5: pulse number about 11 at 2 m/s. The figures docs/controller.md
// reports (enmpc run scenarios/drive_quality/fcs_mpc_2ms.toml) within 10 %: I_h 0.843 A,
// 1.140 x the OPP floor, device switching 1782 Hz; started from rest, no limit broken.
TEST(FcsMpcRuns, StartsFromRestAndHoldsItsDistortionAtPulseNumberEleven) {
  const enmpc::sim::Metrics m = run_at_2ms(10, 5);
  EXPECT_TRUE(m.tracking);
  EXPECT_EQ(m.constraint_violations, 0);
  EXPECT_LE(m.max_current, 50);
  EXPECT_LE(m.max_flux, 0.45);
  EXPECT_LT(m.rms_speed_error, 0.01);
  EXPECT_NEAR(m.harmonic_current, 0.843, 0.1 * 0.843);
  EXPECT_NEAR(m.harmonic_current_vs_opp, 1.140, 0.1 * 1.140);
  EXPECT_NEAR(m.steady_switching_hz, 1782, 0.1 * 1782);
  EXPECT_GE(m.harmonic_current_vs_opp, 1.0);  // never below the physical floor
}

}  // namespace
