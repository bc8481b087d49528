#pragma once
// Draws the figures of a result set with gnuplot (script: sim/plot_script.hpp). gnuplot is
// started with an argument vector (posix_spawnp), never through a shell, in the set's folder,
// and its script is a file: no text of the user's is ever a command.

#include <filesystem>
#include <string>
#include <vector>

#include "sim/plot_script.hpp"

namespace enmpc::app {

using sim::PlotNotes;
using sim::PlotRun;

struct PlotOutcome {
  bool ok = false;
  std::string message;  // what was drawn and where, or why not (one line)
};

// Whether an executable gnuplot is on PATH.
bool gnuplot_available();

// Writes `set_dir`/figures/plots.gp and runs gnuplot on it in `set_dir`, drawing into
// `set_dir`/figures. A failure (gnuplot's exit status, or a figure it did not draw) is not ok,
// names gnuplot's first error line, and leaves no figures folder behind.
PlotOutcome make_plots(const std::filesystem::path& set_dir, const std::string& title,
                       const std::vector<PlotRun>& runs, const PlotNotes& notes = {});

}  // namespace enmpc::app
