// The linearised MPC (docs/lmpc.md): its Jacobians against finite differences of the model,
// its discretisations against independent references, and the closed loop (limits, hexagon,
// tracking, robustness to Rs, the fallback when the solver fails).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <utility>

#include "enmpc/control/lmpc_active_set.hpp"
#include "enmpc/control/lmpc_qp.hpp"
#include "lmpc_recorded.hpp"
#include "sim/lmpc_loop.hpp"
#include "sim/metrics.hpp"
#include "sim/simulation.hpp"
#include "sim/writers.hpp"

namespace enmpc {
namespace {

using detail::hexagon_normal;  // internals under test
using detail::matrix_exponential;
using detail::to_vector;

const LimCoefficients<double> kModel = LimCoefficients<double>::from(LimParameters<double>{});

LimState<double> random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> current(-40, 40), flux(-0.4, 0.4), speed(-3, 3);
  return {current(rng), current(rng), flux(rng), flux(rng), speed(rng)};
}

// f is at most bilinear in (x, V), so central differences carry no truncation error: what
// remains is rounding, ~eps |f| / h, far below 1e-6 of the entries for h = 1e-3.
TEST(LmpcModel, JacobiansMatchCentralDifferencesOfTheModel) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> volt(-400, 400), load(-600, 600);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const LimState<double> x0 = random_state(rng);
    const AlphaBeta<double> v0{volt(rng), volt(rng)};
    const double fl = load(rng);
    const LinearisedLim<double> lin = linearise(kModel, x0, v0, fl);
    const auto xv = to_vector(x0);
    for (int j = 0; j < kLimStates + 2; ++j) {
      const double h = 1e-3;
      auto xp = xv, xm = xv;
      AlphaBeta<double> vp = v0, vm = v0;
      if (j < kLimStates) {
        xp[j] += h;
        xm[j] -= h;
      } else {
        (j == kLimStates ? vp.alpha : vp.beta) += h;
        (j == kLimStates ? vm.alpha : vm.beta) -= h;
      }
      const auto as_state = [](const std::array<double, kLimStates>& a) {
        return LimState<double>{a[0], a[1], a[2], a[3], a[4]};
      };
      const auto fp = to_vector(derivative(kModel, as_state(xp), vp, fl));
      const auto fm = to_vector(derivative(kModel, as_state(xm), vm, fl));
      for (int i = 0; i < kLimStates; ++i) {
        const double fd = (fp[i] - fm[i]) / (2 * h);
        const double analytic = j < kLimStates ? lin.A(i, j) : lin.B(i, j - kLimStates);
        // Relative to the entry, or to 1 for the entries that are zero.
        const double rel = std::fabs(fd - analytic) / std::fmax(1.0, std::fabs(analytic));
        worst = std::fmax(worst, rel);
        ASSERT_LE(rel, 1e-6) << "d f" << i << " / d x" << j << ": analytic " << analytic
                             << ", finite difference " << fd;
      }
    }
    // The affine model reproduces f at the linearisation point.
    const auto f0 = to_vector(derivative(kModel, x0, v0, fl));
    for (int i = 0; i < kLimStates; ++i) {
      double affine = lin.c[i] + lin.B(i, 0) * v0.alpha + lin.B(i, 1) * v0.beta;
      for (int k = 0; k < kLimStates; ++k) affine += lin.A(i, k) * xv[k];
      EXPECT_NEAR(affine, f0[i], 1e-9 * std::fmax(1.0, std::fabs(f0[i])));
    }
  }
  std::printf("worst relative Jacobian error: %.3g\n", worst);
}

// exp of a rotation generator and of a nilpotent block have closed forms.
TEST(LmpcModel, MatrixExponentialMatchesClosedForms) {
  Matrix<double, 3, 3> M{};
  const double w = 7.3;  // > 1/2 so scaling and squaring is exercised
  M(0, 1) = -w;
  M(1, 0) = w;
  M(0, 2) = 2.0;  // with the third row zero: exp gives the integral of the rotation
  const auto E = matrix_exponential(M);
  EXPECT_NEAR(E(0, 0), std::cos(w), 1e-13);
  EXPECT_NEAR(E(0, 1), -std::sin(w), 1e-13);
  EXPECT_NEAR(E(1, 0), std::sin(w), 1e-13);
  EXPECT_NEAR(E(1, 1), std::cos(w), 1e-13);
  EXPECT_NEAR(E(2, 2), 1.0, 1e-14);
  // int_0^1 R(s) ds [2; 0] = 2 [sin w / w; (1 - cos w) / w]
  EXPECT_NEAR(E(0, 2), 2 * std::sin(w) / w, 1e-13);
  EXPECT_NEAR(E(1, 2), 2 * (1 - std::cos(w)) / w, 1e-13);
}

// Zero-order hold is exact for the affine model with V held: compare with the affine ODE
// integrated by RK4 in 2000 sub-steps. Euler differs by O(Ts^2); the figures go to docs/lmpc.md.
TEST(LmpcModel, ZeroOrderHoldIsTheExactAffineStepAndEulerIsNot) {
  std::mt19937 rng(5);
  const double Tc = 1e-4;
  double worst_zoh = 0, worst_euler = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const LimState<double> x0 = random_state(rng);
    const AlphaBeta<double> v0{150, -220};
    const LinearisedLim<double> lin = linearise(kModel, x0, v0, 0.0);
    const DiscreteLim<double> zoh = discretise(lin, Tc, LmpcDiscretisation::kZeroOrderHold);
    const DiscreteLim<double> eul = discretise(lin, Tc, LmpcDiscretisation::kEuler);
    const AlphaBeta<double> v{-100, 300};
    auto x = to_vector(x0);
    const auto rate = [&](const std::array<double, kLimStates>& s) {
      std::array<double, kLimStates> d{};
      for (int i = 0; i < kLimStates; ++i) {
        d[i] = lin.c[i] + lin.B(i, 0) * v.alpha + lin.B(i, 1) * v.beta;
        for (int k = 0; k < kLimStates; ++k) d[i] += lin.A(i, k) * s[k];
      }
      return d;
    };
    const int sub = 2000;
    const double h = Tc / sub;
    for (int n = 0; n < sub; ++n) {
      const auto k1 = rate(x);
      std::array<double, kLimStates> t{};
      for (int i = 0; i < kLimStates; ++i) t[i] = x[i] + h / 2 * k1[i];
      const auto k2 = rate(t);
      for (int i = 0; i < kLimStates; ++i) t[i] = x[i] + h / 2 * k2[i];
      const auto k3 = rate(t);
      for (int i = 0; i < kLimStates; ++i) t[i] = x[i] + h * k3[i];
      const auto k4 = rate(t);
      for (int i = 0; i < kLimStates; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    const auto xs = to_vector(x0);
    const double scale[kLimStates] = {1, 1, 1, 1, 1};  // A, A, Wb, Wb, m/s
    for (int i = 0; i < kLimStates; ++i) {
      double z = zoh.cd[i] + zoh.Bd(i, 0) * v.alpha + zoh.Bd(i, 1) * v.beta;
      double e = eul.cd[i] + eul.Bd(i, 0) * v.alpha + eul.Bd(i, 1) * v.beta;
      for (int k = 0; k < kLimStates; ++k) {
        z += zoh.Ad(i, k) * xs[k];
        e += eul.Ad(i, k) * xs[k];
      }
      worst_zoh = std::fmax(worst_zoh, std::fabs(z - x[i]) / scale[i]);
      worst_euler = std::fmax(worst_euler, std::fabs(e - x[i]) / scale[i]);
    }
  }
  std::printf("one period of 100 us: |ZOH - exact| <= %.3g, |Euler - exact| <= %.3g\n", worst_zoh,
              worst_euler);
  EXPECT_LT(worst_zoh, 1e-9);
  EXPECT_GT(worst_euler, 1e-3);  // Euler is measurably different (currents, ~0.01 A)
}

TEST(LmpcQp, HexagonProjectionKeepsTheAngleAndReachesTheBoundary) {
  const double vdc = 400;
  // Vertex direction (0 deg): the hexagon reaches |V| = Vdc; edge middle (30 deg): sqrt3/2 Vdc.
  const auto a = project_into_hexagon<double>({1000, 0}, vdc);
  EXPECT_NEAR(a.alpha, vdc, 1e-9);
  EXPECT_NEAR(a.beta, 0, 1e-9);
  const double c30 = std::cos(std::numbers::pi / 6), s30 = std::sin(std::numbers::pi / 6);
  const auto b = project_into_hexagon<double>({1000 * c30, 1000 * s30}, vdc);
  EXPECT_NEAR(std::hypot(b.alpha, b.beta), std::sqrt(3.0) / 2 * vdc, 1e-9);
  EXPECT_NEAR(std::atan2(b.beta, b.alpha), std::numbers::pi / 6, 1e-12);
  const auto inside = project_into_hexagon<double>({100, -50}, vdc);
  EXPECT_EQ(inside.alpha, 100);
  EXPECT_EQ(inside.beta, -50);
  const auto nan = project_into_hexagon<double>({std::nan(""), 0}, vdc);
  EXPECT_EQ(nan.alpha, 0);
  EXPECT_EQ(nan.beta, 0);
  // Every active vector of eq (9) lies on the hexagon: on two of the six edges, inside the rest.
  for (const AlphaBeta<double>& v : voltage_table(vdc)) {
    int on = 0;
    for (int k = 0; k < 6; ++k) {
      const auto n = hexagon_normal<double>(k);
      const double d = n.alpha * v.alpha + n.beta * v.beta;
      EXPECT_LE(d, std::sqrt(3.0) / 2 * vdc + 1e-9);
      on += std::fabs(d - std::sqrt(3.0) / 2 * vdc) < 1e-9;
    }
    EXPECT_TRUE(on == 2 || (v.alpha == 0 && v.beta == 0)) << v.alpha << " " << v.beta;
  }
}

struct LoopRun {
  sim::SimulationResult result;
  sim::Metrics metrics;
  std::vector<sim::TraceRow> rows;
};

LoopRun run(const sim::Scenario& s) {
  EXPECT_EQ(sim::validate(s), "");
  LoopRun r;
  sim::TraceRecorder recorder;
  r.result = sim::simulate(s, &recorder);
  r.rows = std::move(recorder.rows);
  r.metrics = sim::compute_metrics(s, r.result);
  EXPECT_FALSE(r.result.failed) << r.result.failure;
  return r;
}

void print(const char* what, const sim::Metrics& m) {
  std::printf("%s: rms %.5f m/s, max %.5f m/s, peak %.4f Wb %.2f A, %.0f transitions/s\n", what,
              m.rms_speed_error, m.max_speed_error, m.max_flux, m.max_current, m.transitions_per_s);
}

// At nominal Rs: no period exceeds a limit, no solver failure, and every QP's first move (the
// voltage applied) lies in the hexagon; with the current limit tightened to 25 A (the flux
// build-up at start reaches ~38 A unconstrained) the constraint becomes active and holds.
TEST(LmpcClosedLoop, HexagonAndLimitsHoldAtNominalRs) {
  sim::Scenario s = test::lmpc_experiment(2.0, 0.3);
  const LoopRun free = run(s);
  print("2 m/s", free.metrics);
  EXPECT_EQ(free.result.constraint_violations, 0);
  EXPECT_EQ(free.result.solver_failures, 0);
  EXPECT_LE(free.metrics.max_flux, 0.45);
  EXPECT_LE(free.metrics.max_current, 50.0);
  EXPECT_GT(free.metrics.max_current, 30.0);  // the tightened limit below binds

  // The QP bounds the current at the sampling instants (inside a 16-gon, so <= 25 A); the
  // SVPWM ripple between them adds a few tenths of an ampere (measured 25.31 A peak).
  s.limits.current_max = 25.0;
  const LoopRun tight = run(s);
  print("2 m/s, |i| <= 25 A", tight.metrics);
  EXPECT_EQ(tight.result.solver_failures, 0);
  double sampled = 0;
  for (const sim::TraceRow& row : tight.rows)
    sampled = std::fmax(sampled, row.x.current_magnitude());
  std::printf("sampled |i| <= %.3f A\n", sampled);
  EXPECT_LE(sampled, 25.0 * 1.001);
  EXPECT_LE(tight.metrics.max_current, 25.0 * 1.03);
  EXPECT_LE(tight.metrics.max_flux, 0.45);

  // The QPs of the tightened run: every move inside the hexagon, checked by SVPWM's own
  // linear-range condition max(v_abc) - min(v_abc) <= 1.5 Vdc (independent of the QP's rows).
  const LmpcParams<double> p = test::lmpc_params_of(s);
  const auto instants = test::record_instants(s, tight.rows);
  auto qp = std::make_unique<LmpcQp<double>>();
  auto pred = std::make_unique<LmpcPrediction<double>>();
  LmpcActiveSet<double> solver;
  std::array<double, kLmpcMaxVariables> z{};
  std::vector<double> mu(kLmpcMaxConstraints);
  double worst = -1, largest = 0;
  for (std::size_t k = 0; k < instants.size(); k += 7) {
    test::build_recorded(p, instants[k], *qp, *pred);
    ASSERT_TRUE(solver.solve(*qp, p.max_iterations, z.data(), mu.data()).converged);
    for (int j = 0; j < p.control_horizon; ++j) {
      const ThreePhase<double> v = to_three_phase<double>({z[2 * j] * s.vdc, z[2 * j + 1] * s.vdc});
      const double span = std::max({v.a, v.b, v.c}) - std::min({v.a, v.b, v.c});
      worst = std::fmax(worst, span / (1.5 * s.vdc) - 1);
      largest = std::fmax(largest, span / (1.5 * s.vdc));
    }
  }
  std::printf("moves use up to %.6f of the linear range\n", largest);
  EXPECT_LE(worst, 1e-9) << "a move outside the hexagon";
}

// Bounds measured (docs/lmpc.md) with a margin of about 1.5x: 0.35 s, ramp 0.1 s, load step
// 350 -> 500 N at 0.21 s, active-set solver (agrees with Ipopt, test_lmpc_solvers). Measured:
// 2 m/s 0.00036 m/s rms, 0.0086 m/s max; 0.1 m/s 0.00034 m/s rms, 0.0088 m/s max.
TEST(LmpcClosedLoop, TracksAtHighAndLowSpeed) {
  const LoopRun fast = run(test::lmpc_experiment(2.0, 0.35));
  print("2 m/s", fast.metrics);
  EXPECT_LT(fast.metrics.rms_speed_error, 0.0006);
  EXPECT_LT(fast.metrics.max_speed_error, 0.013);
  EXPECT_EQ(fast.result.solver_failures, 0);
  const LoopRun slow = run(test::lmpc_experiment(0.1, 0.35));
  print("0.1 m/s", slow.metrics);
  EXPECT_LT(slow.metrics.rms_speed_error, 0.0006);
  EXPECT_LT(slow.metrics.max_speed_error, 0.013);
  EXPECT_EQ(slow.result.solver_failures, 0);
}

// With the drift-safe estimator of the Fig. 5 scenarios (current-model blend below 3000 rad/s):
// eq (15) alone, with the nominal Rs, drifts at 0.1 m/s whatever the controller (docs/lmpc.md).
TEST(LmpcClosedLoop, RobustToRsPlusMinus50PercentAtLowSpeed) {
  for (double scale : {1.5, 0.5}) {
    sim::Scenario s = test::lmpc_experiment(0.1, 0.35, scale);
    s.controller.set("flux_estimator", "current-model-blend");
    s.controller.set("flux_crossover", 3000.0);
    const LoopRun r = run(s);
    print(scale > 1 ? "0.1 m/s, Rs +50 %" : "0.1 m/s, Rs -50 %", r.metrics);
    // Measured 0.00036 / 0.00032 m/s rms and 0.0092 / 0.0085 m/s max (+50 % / -50 %). With
    // Rs -50 % the current briefly exceeds 50 A (51.3 A): the prediction has the nominal Rs.
    EXPECT_LT(r.metrics.rms_speed_error, 0.0006) << scale;
    EXPECT_LT(r.metrics.max_speed_error, 0.013) << scale;
    EXPECT_EQ(r.result.solver_failures, 0) << scale;
  }
}

// Ipopt with an iteration limit of 1 cannot converge: every step takes the fallback (the
// previous voltage projected into the hexagon, here 0 V from the start), counted, no NaN.
TEST(LmpcClosedLoop, InjectedSolverFailureUsesTheFallbackAndIsCounted) {
  sim::Scenario s = test::lmpc_experiment(2.0, 0.01, 1.0, LmpcSolver::kIpopt);
  s.controller.set("max_iterations", 1.0);
  const LoopRun r = run(s);
  const long steps = sim::step_count(s);
  EXPECT_EQ(r.result.solver_failures, steps);
  EXPECT_EQ(r.metrics.solver_failures, steps);
  for (const sim::TraceRow& row : r.rows) {
    ASSERT_TRUE(row.x.is_finite());
    for (double d : row.u) ASSERT_TRUE(std::isfinite(d) && d >= 0 && d <= 1);
  }
  EXPECT_EQ(sim::summary_json(s, r.result, r.metrics)["solver_failures"].get<long>(), steps);

  // Directly: the loop reports the fallback and a voltage inside the hexagon.
  sim::LmpcLoop loop(sim::lmpc_settings(s), s.reference);
  const LimState<double> x{10, -5, 0.2, 0.05, 1.0};
  loop.step(0.0, x, 350);
  EXPECT_TRUE(loop.last_step().solver_failed);
  EXPECT_TRUE(std::isfinite(loop.last_step().voltage.alpha));
  EXPECT_EQ(loop.counters().solver_failures, 1);

  // The same run with the default limit converges every step (20 steps: Ipopt is slow).
  s.controller.set("max_iterations", 200.0);
  s.duration = 0.002;
  EXPECT_EQ(run(s).result.solver_failures, 0);
}

TEST(LmpcClosedLoop, NonsenseInputGivesTheZeroVectorAndAFault) {
  sim::Scenario s = test::lmpc_experiment(2.0, 0.01);
  sim::LmpcLoop loop(sim::lmpc_settings(s), s.reference);
  const SwitchingPattern<double> p = loop.step(0.0, {std::nan(""), 0, 0, 0, 0}, 350);
  EXPECT_EQ(p.count, 1);
  EXPECT_EQ(p.segments[0].state, kZeroLow);
  EXPECT_NEAR(p.period(), loop.period(), 1e-15);
  EXPECT_TRUE(loop.last_step().fault);
  EXPECT_EQ(loop.counters().fault_steps, 1);
}

TEST(LmpcSettings, ImpossibleSettingsAreNamed) {
  // Keys each within their range that together are not a controller: LmpcParams::validate().
  const auto error_of = [](std::initializer_list<std::pair<const char*, double>> keys) {
    sim::Scenario s = test::lmpc_experiment(2.0, 0.1);
    for (const auto& [key, value] : keys) s.controller.set(key, value);
    return sim::validate(s);
  };
  EXPECT_NE(error_of({{"n", 1}, {"nu", 2}}).find("prediction horizon N"), std::string::npos);
  EXPECT_EQ(error_of({}), "");
  // Values no key allows are refused by the key's own range, which names the key; the
  // parameters' own check names the same settings (LmpcParams::validate, as the loop sees it).
  EXPECT_NE(error_of({{"n", 0}}).find("controller.n must be an integer in 1.."), std::string::npos);
  EXPECT_NE(error_of({{"Q", -1}}).find("controller.Q must be"), std::string::npos);
  EXPECT_NE(error_of({{"flux_weight", std::nan("")}}).find("controller.flux_weight must be"),
            std::string::npos);
  EXPECT_NE(error_of({{"R", 0}}).find("controller.R must be"), std::string::npos);
  EXPECT_NE(error_of({{"polygon_sides", 8}}).find("controller.polygon_sides must be"),
            std::string::npos);
  const auto params_error = [](auto change) {
    LmpcParams<double> p = sim::lmpc_settings(test::lmpc_experiment(2.0, 0.1)).params;
    change(p);
    return std::string(describe(p.validate()));
  };
  EXPECT_NE(params_error([](auto& p) { p.prediction_steps = 0; }).find("prediction horizon N"),
            std::string::npos);
  EXPECT_NE(params_error([](auto& p) { p.Q = -1; }).find("weights"), std::string::npos);
  EXPECT_NE(params_error([](auto& p) { p.flux_weight = std::nan(""); }).find("weights"),
            std::string::npos);
  EXPECT_NE(params_error([](auto& p) { p.R = 0; }).find("R"), std::string::npos);
  EXPECT_NE(params_error([](auto& p) { p.polygon_sides = 8; }).find("polygon"), std::string::npos);
}

}  // namespace
}  // namespace enmpc
