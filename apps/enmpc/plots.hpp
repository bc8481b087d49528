#pragma once
// Figures like the paper's (speed, force, currents, flux and current against the limits,
// switching), PNG and SVG, drawn by gnuplot from the runs' CSV files.

#include <filesystem>
#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace enmpc::app {

struct PlotRun {
  std::string label;
  std::filesystem::path dir;  // holds trace.csv and switching.csv
  sim::Scenario scenario;
};

struct PlotOutcome {
  bool ok = false;
  std::string message;  // what was drawn and where, or why not
};

// The gnuplot script that draws every figure into `figures` (no I/O: testable).
std::string plot_script(const std::filesystem::path& figures, const std::string& title,
                        const std::vector<PlotRun>& runs);

// Writes the script into `script_dir`/plots.gp and runs gnuplot on it, if gnuplot is
// installed, drawing into `figures`.
PlotOutcome make_plots(const std::filesystem::path& script_dir,
                       const std::filesystem::path& figures, const std::string& title,
                       const std::vector<PlotRun>& runs);

}  // namespace enmpc::app
