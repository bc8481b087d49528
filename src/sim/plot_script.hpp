#pragma once
// The gnuplot script behind the figures of `enmpc run --plot` and `enmpc reproduce` (speed,
// force or torque, currents, flux and current against the limits, switching). Pure text, no
// I/O. Colours, font and line styles are the shared ones of figure_style.hpp; names and units
// on the axes are the machine's.
//
// Scales: the speed axis spans every row of every trace (gnuplot's stats, not the thinned
// curves), so reverse travel at start is always in the frame, and is then labelled; the
// force (torque) axis is scaled to the runs after their first kStartupSpan, the start-up
// peaks beyond it clipped and their extremes labelled; the current panels share one scale;
// a limit line always lies inside its frame (y from 0 to at least 1.12 x the larger of the
// limit and the runs' peak), one line per distinct limit of the runs, none for a limit the
// machine does not have (the flux of a PMSM).
//
// User text (labels, titles, folder names) reaches the script only inside single-quoted
// gnuplot strings (gnuplot_string), in which gnuplot expands nothing: no backquote command,
// no @macro, no backslash escape; ' is doubled and control characters become spaces, so a
// string can neither end early nor start a new command line. Such strings are drawn
// `noenhanced`, so their _ ^ { } @ & ~ are shown as typed.

#include <filesystem>
#include <limits>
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
  // The run's peaks (metrics max_flux, max_current), to scale the limit panels; NaN: unknown.
  double peak_flux = std::numeric_limits<double>::quiet_NaN();     // [Wb]
  double peak_current = std::numeric_limits<double>::quiet_NaN();  // [A]
};

// A switching rate the paper prints for one of the runs (the run labelled `run_label`),
// drawn on the switching figure as a horizontal line in that run's colour.
struct PaperRate {
  std::string run_label;
  std::string text;  // the legend: "paper, ENMPC: 1542 /s"
  double transitions_per_s = 0;
};

// What a figure set may draw beside the runs.
struct PlotNotes {
  std::vector<PaperRate> paper_rates;
};

// The span at the start left out of the force (torque) axis's scale [s] (the flux build-up's
// peaks; the curves are still drawn, clipped at the frame).
inline constexpr double kStartupSpan = 0.02;

// `text` as a gnuplot single-quoted string, quotes included.
std::string gnuplot_string(const std::string& text);

// The figures, each as PNG and SVG, into `figures` (relative to the folder gnuplot runs in,
// which is the set's folder). Zooms follow the run: the speed zoom and the currents are drawn
// around the first load step inside the run, or over the run's last 50 ms if it has none.
std::string plot_script(const std::filesystem::path& figures, const std::string& title,
                        const std::vector<PlotRun>& runs, const PlotNotes& notes = {});

// The file names plot_script draws (speed.png, speed.svg, ...), to check they were drawn.
std::vector<std::string> plot_files();

}  // namespace enmpc::sim
