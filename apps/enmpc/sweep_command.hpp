#pragma once
// `enmpc sweep SPEC.toml`: run every point of a sweep spec into DIR/results.sqlite and
// DIR/results.csv, on threads and, under mpirun / srun, MPI ranks (docs/SWEEPS.md).

#include <string>

#include <CLI/CLI.hpp>

namespace enmpc::app {

struct SweepOptions {
  std::string spec;
  std::string out;  // default out/<spec name>
  int threads = 0;  // 0: every core (1 per rank under MPI)
  bool resume = false;
  long trace_every = 1000;
  bool no_trace = false;
  bool quiet = false;
  bool yes = false;
  std::string export_dir;
};

void add_sweep_options(CLI::App& command, SweepOptions& options);
int sweep_command(const SweepOptions& options);

}  // namespace enmpc::app
