#pragma once
// `enmpc pareto DIR`: the non-dominated points of each controller family of a sweep
// (pareto.csv, pareto.png/.svg) and, for Monte-Carlo sweeps, histograms and percentiles.

#include <string>

#include <CLI/CLI.hpp>

namespace enmpc::app {

struct ParetoOptions {
  std::string dir;
  std::string x = "transitions_per_s";
  std::string y = "rms_speed_error";
  bool quiet = false;
};

void add_pareto_options(CLI::App& command, ParetoOptions& options);
int pareto_command(const ParetoOptions& options);

}  // namespace enmpc::app
