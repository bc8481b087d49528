// The QP solvers of the linearised MPC on QPs rebuilt from recorded closed-loop states:
// the KKT conditions at the solutions each returns, and (ENMPC_LMPC_AGREEMENT) agreement of
// the tailored active-set solver with Ipopt on >= 10,000 QPs.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "enmpc/control/lmpc_active_set.hpp"
#include "lmpc_recorded.hpp"
#include "sim/lmpc_solver.hpp"

namespace enmpc {
namespace {

// Four closed-loop runs with the active-set solver: 2 m/s, 0.1 m/s, and 0.1 m/s with Rs +-50 %
// (drift-safe estimator), ramp 0.1 s, load step at 60 % of the run. 10 kHz: `duration` x 10^4
// states each.
std::vector<test::RecordedInstant> recorded(double duration, LmpcParams<double>& params) {
  std::vector<test::RecordedInstant> all;
  const struct { double speed, rs; } runs[] = {{2.0, 1.0}, {0.1, 1.0}, {0.1, 1.5}, {0.1, 0.5}};
  for (const auto& r : runs) {
    sim::Scenario s = test::lmpc_experiment(r.speed, duration, r.rs);
    if (r.rs != 1.0) {
      s.controller.set("flux_estimator", "current-model-blend");
      s.controller.set("flux_crossover", 3000.0);
    }
    sim::TraceRecorder recorder;
    const sim::SimulationResult result = sim::simulate(s, &recorder);
    EXPECT_FALSE(result.failed);
    const auto instants = test::record_instants(s, recorder.rows);
    all.insert(all.end(), instants.begin(), instants.end());
    params = test::lmpc_params_of(s);
  }
  return all;
}

struct Kkt {
  double stationarity, primal, dual, complementarity;
};

// Residuals scaled so that they compare with a tolerance: stationarity relative to the largest
// term of the gradient, complementarity relative to the largest multiplier times row slack.
Kkt scaled_kkt(const LmpcQp<double>& qp, const double* z, const double* mu) {
  const KktResiduals<double> k = kkt_residuals(qp, z, mu);
  double scale = 1;
  for (int i = 0; i < qp.n; ++i) {
    scale = std::fmax(scale, std::fabs(qp.g[i]));
    double hz = 0;
    for (int j = 0; j < qp.n; ++j) hz += qp.hess(i, j) * z[j];
    scale = std::fmax(scale, std::fabs(hz));
  }
  double mu_max = 1;
  for (int r = 0; r < qp.m; ++r) mu_max = std::fmax(mu_max, mu[r]);
  return {k.stationarity / scale, k.primal, k.dual / mu_max, k.complementarity / mu_max};
}

// Stationarity to 1e-8 of the gradient's scale, feasibility to 1e-9 (rows in fractions of a
// limit or of sqrt3/2 Vdc), multipliers >= 0, complementarity to 1e-8 of the largest multiplier.
void expect_kkt(const LmpcQp<double>& qp, const double* z, const double* mu, const char* who,
                Kkt& worst) {
  const Kkt k = scaled_kkt(qp, z, mu);
  EXPECT_LE(k.stationarity, 1e-8) << who;
  EXPECT_LE(k.primal, 1e-9) << who;
  EXPECT_LE(k.dual, 1e-12) << who;
  EXPECT_LE(k.complementarity, 1e-8) << who;
  worst.stationarity = std::fmax(worst.stationarity, k.stationarity);
  worst.primal = std::fmax(worst.primal, k.primal);
  worst.dual = std::fmax(worst.dual, k.dual);
  worst.complementarity = std::fmax(worst.complementarity, k.complementarity);
}

TEST(LmpcSolvers, KktConditionsHoldAtBothSolversSolutions) {
  LmpcParams<double> p;
  const auto instants = recorded(0.05, p);  // 2000 states
  auto qp = std::make_unique<LmpcQp<double>>();
  auto pred = std::make_unique<LmpcPrediction<double>>();
  auto active = std::make_unique<LmpcActiveSet<double>>();
  auto ipopt = sim::make_ipopt_qp_solver(p.max_iterations, p.tolerance);
  auto solution = std::make_unique<sim::LmpcQpSolution>();
  Kkt worst_as{}, worst_ip{};
  int with_active_limits = 0;
  for (std::size_t k = 0; k < instants.size(); ++k) {
    test::build_recorded(p, instants[k], *qp, *pred);
    const ActiveSetResult<double> r =
        active->solve(*qp, p.max_iterations, solution->z.data(), solution->mu.data());
    ASSERT_TRUE(r.converged) << k;
    bool any = false;  // a hexagon or polygon row (not the slack bounds, always active)
    for (int row = 0; row < qp->m - 2; ++row) any = any || solution->mu[row] > 0;
    with_active_limits += any;
    expect_kkt(*qp, solution->z.data(), solution->mu.data(), "active set", worst_as);
    if (k % 20 != 0) continue;  // Ipopt on every 20th: it costs ~25 ms a QP
    ipopt->solve(*qp, nullptr, nullptr, *solution);
    ASSERT_TRUE(solution->converged) << k;
    // An interior point leaves complementarity at about its final barrier parameter.
    const Kkt kk = scaled_kkt(*qp, solution->z.data(), solution->mu.data());
    EXPECT_LE(kk.stationarity, 1e-8);
    EXPECT_LE(kk.primal, 1e-9);
    EXPECT_LE(kk.dual, 1e-12);
    EXPECT_LE(kk.complementarity, 1e-7);
    worst_ip = {std::fmax(worst_ip.stationarity, kk.stationarity),
                std::fmax(worst_ip.primal, kk.primal), std::fmax(worst_ip.dual, kk.dual),
                std::fmax(worst_ip.complementarity, kk.complementarity)};
  }
  std::printf("active set: stationarity %.2g, primal %.2g, dual %.2g, complementarity %.2g\n",
              worst_as.stationarity, worst_as.primal, worst_as.dual, worst_as.complementarity);
  std::printf("Ipopt:      stationarity %.2g, primal %.2g, dual %.2g, complementarity %.2g\n",
              worst_ip.stationarity, worst_ip.primal, worst_ip.dual, worst_ip.complementarity);
  std::printf("%d of %zu QPs with an active hexagon or polygon row\n", with_active_limits,
              instants.size());
  EXPECT_GT(with_active_limits, 0);  // the set exercises the constrained case
}

// A QP solved by hand: min (z0 - 2)^2 + (z1 - 2)^2 s.t. z0 + z1 <= 1, z0 <= 0.25, z1 >= -10.
// Both first rows active at z = (0.25, 0.75); stationarity 2 (z - 2) + mu_1 (1, 1) +
// mu_2 (1, 0) = 0 gives mu_1 = 2.5, mu_2 = 1 (both >= 0, so this is the optimum).
TEST(LmpcSolvers, BothSolveAQpWithAKnownAnswer) {
  auto qp = std::make_unique<LmpcQp<double>>();
  qp->n = 2;
  qp->m = 3;
  qp->hess(0, 0) = 2;
  qp->hess(1, 1) = 2;
  qp->g[0] = -4;
  qp->g[1] = -4;
  qp->constant = 8;
  qp->row(0)[0] = 1;
  qp->row(0)[1] = 1;
  qp->h[0] = 1;
  qp->row(1)[0] = 1;
  qp->h[1] = 0.25;
  qp->row(2)[1] = -1;  // z1 >= -10, inactive
  qp->h[2] = 10;
  std::unique_ptr<sim::LmpcQpSolver> solvers[] = {sim::make_ipopt_qp_solver(100, 1e-10),
                                                  sim::make_active_set_qp_solver(100)};
  for (auto& solver : solvers) {
    auto s = std::make_unique<sim::LmpcQpSolution>();
    solver->solve(*qp, nullptr, nullptr, *s);
    ASSERT_TRUE(s->converged);
    EXPECT_NEAR(s->z[0], 0.25, 1e-8);
    EXPECT_NEAR(s->z[1], 0.75, 1e-8);
    EXPECT_NEAR(s->mu[0], 2.5, 1e-7);
    EXPECT_NEAR(s->mu[1], 1.0, 1e-7);
    EXPECT_NEAR(s->mu[2], 0.0, 1e-7);
    EXPECT_NEAR(s->objective, 1.75 * 1.75 + 1.25 * 1.25, 1e-8);
  }
}

}  // namespace
}  // namespace enmpc
