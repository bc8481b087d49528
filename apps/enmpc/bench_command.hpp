#pragma once
// `enmpc bench`: times the exact ENMPC search per step for Nu = 1..5 on states recorded from
// the paper's 2 m/s and 0.1 m/s experiments, against Algorithm 1 transcribed directly.

#include <CLI/CLI.hpp>

namespace enmpc::app {

struct BenchOptions {
  bool json = false;     // print {"rows": [...]} instead of a table
  int max_nu = 5;        // horizons 1..max_nu
  int repeats = 3;       // replays of each recording, to gather samples [-]
  bool anytime = false;  // instead: the node-budget study at Nu = anytime_nu
  int anytime_nu = 5;
  long lmpc_ipopt_steps = 200;  // steps per experiment timed with Ipopt (docs/lmpc.md)
  bool no_lmpc = false;         // skip the linearised MPC's rows
  std::string formulation =
      "paper";                   // objective timed: paper or tradeoff (studies/tradeoff/README.md)
  double pj = 1;                 // switching weight P_j of the timed runs
  std::string converter = "2l";  // npc3: the generic search on the three-level inverter
};

void add_bench_options(CLI::App& command, BenchOptions& options);

// Empty if the flags are usable, else one line naming the flag and its allowed range.
std::string check_bench_options(const BenchOptions& options);

// Returns the process exit code (0).
int bench_command(const BenchOptions& options);

}  // namespace enmpc::app
