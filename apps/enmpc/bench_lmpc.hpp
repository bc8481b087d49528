#pragma once
// The linearised MPC's per-step controller time for `enmpc bench` (docs/lmpc.md): the closed
// loop of the 2 m/s and 0.1 m/s experiments, each step timed by the simulator, for the
// active-set solver and Ipopt at N = 10 and Nu = 1..max_nu.

#include <vector>

#include "sim/scenario.hpp"

namespace enmpc::app {

struct LmpcBenchRow {
  const char* solver;  // "active-set" or "ipopt"
  int nu, n;
  double speed;  // [m/s] of the experiment
  long steps;
  double median_ns, p99_ns, max_ns;
  long solver_failures;
  double rms_speed_error;  // [m/s] after the ramp (0 when the run is shorter than the ramp)
};

// Active set: 1 s per experiment (10,000 steps); Ipopt: `ipopt_steps` steps (0 skips it).
std::vector<LmpcBenchRow> measure_lmpc(int max_nu, long ipopt_steps);

}  // namespace enmpc::app
