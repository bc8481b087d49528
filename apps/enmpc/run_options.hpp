#pragma once
// The flags of `enmpc run`: their definitions, defaults, ranges and their effect on a Scenario.

#include <string>

#include <CLI/CLI.hpp>

#include "sim/scenario.hpp"

namespace enmpc::app {

struct RunOptions {
  std::string out = "out";
  bool quiet = false;
  double speed = 2.0;           // [m/s]
  double ramp_time = 0.2;       // [s]
  double duration = 1.0;        // [s]
  double load_initial = 350;    // [N]
  double load_step = 500;       // [N]
  double load_step_time = 0.5;  // [s]
  double vdc = 0;               // [V], set from the controller default in add_run_options
  int nu = 1;
  std::string schedule;  // comma-separated step lengths in Ts; empty = default for Nu
  double q = 0, pi = 0, k = 0, pj = 0, integral_limit = 0;
  double flux_max = 0, current_max = 0;
  double rs_scale = 1.0;
  int substeps = 10;
  bool true_flux = false;
  std::string load_knowledge = "none";
  std::string integral_prediction = "scaled";
  bool no_preview = false;
  int delay = 0;
  double settle_band = 0.003;   // [m/s]
  double settle_window = 5e-3;  // [s]
};

// Declares the flags on `command` bound to `options` (which holds the defaults shown in --help).
void add_run_options(CLI::App& command, RunOptions& options);

// Checks every flag's range; empty if all are allowed, else one line naming the flag.
std::string check_run_options(const RunOptions& options);

// The scenario the flags describe (call only after check_run_options passed).
sim::Scenario scenario_from(const RunOptions& options);

}  // namespace enmpc::app
