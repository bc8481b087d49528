#include "bench_lmpc.hpp"

#include "sim/lmpc_loop.hpp"
#include "sim/metrics.hpp"
#include "sim/simulation.hpp"

namespace enmpc::app {

std::vector<LmpcBenchRow> measure_lmpc(int max_nu, long ipopt_steps) {
  std::vector<LmpcBenchRow> rows;
  for (LmpcSolver solver : {LmpcSolver::kActiveSet, LmpcSolver::kIpopt}) {
    if (solver == LmpcSolver::kIpopt && ipopt_steps <= 0) continue;
    for (int nu = 1; nu <= max_nu; ++nu) {
      for (double speed : {2.0, 0.1}) {
        sim::Scenario s;  // the paper's experiment: ramp in 0.2 s, 350 -> 500 N at 0.5 s
        s.controller = {"lmpc", {}};
        s.label = "LMPC";
        s.reference = sim::ramp_then_hold(speed, 0.2);
        s.controller.set("solver", solver == LmpcSolver::kIpopt ? "ipopt" : "active-set");
        s.controller.set("nu", static_cast<double>(nu));
        const LmpcParams<double> p = sim::lmpc_settings(s).params;
        s.duration =
            solver == LmpcSolver::kIpopt ? static_cast<double>(ipopt_steps) * p.period() : 1.0;
        const sim::SimulationResult result = sim::simulate(s);
        const sim::Metrics m = sim::compute_metrics(s, result);
        rows.push_back({solver == LmpcSolver::kIpopt ? "ipopt" : "active-set", nu,
                        p.prediction_steps, speed, sim::step_count(s), m.controller_ns.p50_ns,
                        m.controller_ns.p99_ns, m.controller_ns.max_ns, m.solver_failures,
                        s.duration > 0.2 ? m.rms_speed_error : 0.0});
      }
    }
  }
  return rows;
}

}  // namespace enmpc::app
