#pragma once
// The gnuplot script behind the figures of `enmpc run --plot` and `enmpc reproduce` (speed,
// force, currents, flux and current against the limits, switching). Pure text, no I/O.
//
// User text (labels, titles, folder names) reaches the script only inside single-quoted
// gnuplot strings (gnuplot_string), in which gnuplot expands nothing: no backquote command,
// no @macro, no backslash escape; ' is doubled and control characters become spaces, so a
// string can neither end early nor start a new command line. Such strings are drawn
// `noenhanced`, so their _ ^ { } @ & ~ are shown as typed.

#include <filesystem>
#include <string>
#include <vector>

#include "scenario.hpp"

namespace enmpc::sim {

struct PlotRun {
  std::string label;
  std::filesystem::path dir;  // of trace.csv and switching.csv, relative to the set's folder
  Scenario scenario;
  long trace_every = 1;          // trace.csv holds every n-th control step
  double transitions_per_s = 0;  // 0: the run never switched (no log scale then)
};

// `text` as a gnuplot single-quoted string, quotes included.
std::string gnuplot_string(const std::string& text);

// The figures, each as PNG and SVG, into `figures` (relative to the folder gnuplot runs in,
// which is the set's folder). Zooms follow the run: the speed zoom and the currents are drawn
// around the first load step inside the run, or over the run's last 50 ms if it has none.
std::string plot_script(const std::filesystem::path& figures, const std::string& title,
                        const std::vector<PlotRun>& runs);

// The file names plot_script draws (speed.png, speed.svg, ...), to check they were drawn.
std::vector<std::string> plot_files();

}  // namespace enmpc::sim
