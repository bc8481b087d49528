// The tailored active-set solver against Ipopt on QPs rebuilt from recorded closed-loop states
// (four runs of 0.25 s at 10 kHz, 10,000 instants): objective to 1e-6 relative and solution to
// 1e-6 (z is V/Vdc and slack fractions of a limit). Ipopt takes ~25 ms a QP here, so per commit
// a fixed sample is checked, every 25th instant (400 QPs, 100 of each run, from its start to its
// end); all 10,000 only with ENMPC_LONG=1 (bash tools/test.sh --long), label "soak".

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "enmpc/control/lmpc_active_set.hpp"
#include "lmpc_recorded.hpp"
#include "sim/lmpc_solver.hpp"

namespace enmpc {
namespace {

// Every stride-th recorded instant, from the first.
void expect_agreement(std::size_t stride) {
  std::vector<test::RecordedInstant> all;
  LmpcParams<double> p;
  const struct { double speed, rs; } runs[] = {{2.0, 1.0}, {0.1, 1.0}, {0.1, 1.5}, {0.1, 0.5}};
  for (const auto& r : runs) {
    sim::Scenario s = test::lmpc_experiment(r.speed, 0.25, r.rs);
    if (r.rs != 1.0) {
      s.controller.set("flux_estimator", "current-model-blend");
      s.controller.set("flux_crossover", 3000.0);
    }
    sim::TraceRecorder recorder;
    ASSERT_FALSE(sim::simulate(s, &recorder).failed);
    const auto instants = test::record_instants(s, recorder.rows);
    all.insert(all.end(), instants.begin(), instants.end());
    p = test::lmpc_params_of(s);
  }
  ASSERT_GE(all.size(), 10000u);
  std::size_t checked = 0;
  auto qp = std::make_unique<LmpcQp<double>>();
  auto pred = std::make_unique<LmpcPrediction<double>>();
  auto ipopt = sim::make_ipopt_qp_solver(p.max_iterations, p.tolerance);
  auto active = sim::make_active_set_qp_solver(p.max_iterations);
  auto a = std::make_unique<sim::LmpcQpSolution>();
  auto b = std::make_unique<sim::LmpcQpSolution>();
  double worst_z = 0, worst_f = 0;
  long constrained = 0, iterations = 0;
  for (std::size_t k = 0; k < all.size(); k += stride) {
    ++checked;
    test::build_recorded(p, all[k], *qp, *pred);
    active->solve(*qp, nullptr, nullptr, *a);
    ipopt->solve(*qp, nullptr, nullptr, *b);
    ASSERT_TRUE(a->converged) << k;
    ASSERT_TRUE(b->converged) << k;
    iterations += b->iterations;
    double dz = 0;
    for (int i = 0; i < qp->n; ++i) dz = std::fmax(dz, std::fabs(a->z[i] - b->z[i]));
    const double df =
        std::fabs(a->objective - b->objective) / std::fmax(1.0, std::fabs(b->objective));
    EXPECT_LE(dz, 1e-6) << "QP " << k;
    EXPECT_LE(df, 1e-6) << "QP " << k;
    worst_z = std::fmax(worst_z, dz);
    worst_f = std::fmax(worst_f, df);
    bool any = false;
    for (int r = 0; r < qp->m - 2; ++r) any = any || a->mu[r] > 0;  // not the slack bounds
    constrained += any;
  }
  std::printf(
      "%zu QPs (%ld with an active hexagon or polygon row): max |dz| %.3g, max relative |df| %.3g, "
      "Ipopt %.1f iterations per QP\n",
      checked, constrained, worst_z, worst_f,
      static_cast<double>(iterations) / static_cast<double>(checked));
}

TEST(LmpcAgreement, ActiveSetAgreesWithIpoptOnEvery25thRecordedQp) {
  expect_agreement(25);
}

TEST(LmpcAgreement, ActiveSetAgreesWithIpoptOnAllTenThousandRecordedQps) {
  const char* long_mode = std::getenv("ENMPC_LONG");
  if (!long_mode || std::string(long_mode) != "1")
    GTEST_SKIP() << "the long mode: ENMPC_LONG=1 (bash tools/test.sh --long)";
  expect_agreement(1);
}

}  // namespace
}  // namespace enmpc
