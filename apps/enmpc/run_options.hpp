#pragma once
// The flags of `enmpc run`, generated from the settings tables (src/sim/settings.hpp: the run's
// own and every plug-in's), and how they override a scenario file.

#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sim/scenario_file.hpp"

namespace enmpc::app {

struct RunOptions {
  std::string scenario_file;    // optional positional argument
  std::string out = "out/run";  // a folder of its own: the set replaces it whole
  bool quiet = false;
  bool plot = false;
  bool true_flux = false;
  bool no_trace = false;                        // write summary.json only
  long trace_every = 1;                         // trace.csv keeps every N-th control step
  std::string format = "csv";                   // csv: trace.csv; mat: results.mat
  std::string controller = "enmpc";             // --controller: the default experiment's
  std::vector<std::string> sets;                // --set KEY=VALUE, in order
  std::map<std::string, std::string> values;    // by flag, the text given
  std::map<std::string, CLI::Option*> options;  // by flag, to tell which were given
};

// Declares the flags on `command` bound to `options`; defaults shown are the default scenario's.
void add_run_options(CLI::App& command, RunOptions& options);

// The runs the command line describes: the scenario file's (or the default experiment), with
// every flag that was given applied. Returns "" or one line naming the flag or key.
std::string runs_from(const RunOptions& options, sim::ScenarioFile& file);

}  // namespace enmpc::app
