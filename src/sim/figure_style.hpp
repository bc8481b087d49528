#pragma once
// The one look of every figure enmpc draws (`enmpc run --plot`, enmpc-reproduce and
// `enmpc pareto`): the colour of each controller, the font, line widths, the style of limit,
// reference and paper-value lines, and the machine's names and units on the axes. Text for
// gnuplot scripts, no I/O.
//
// Colours follow the controller, never the order of runs or families: a run's colour is a
// function of its controller type and formulation alone, from the table in figure_style.cpp;
// a type or formulation the table does not list gets one of the spare colours by a hash of
// "type/formulation", so a new controller also keeps its colour in every figure. A second
// run of the same type and formulation in one figure keeps the hue in another shade and dash
// type (its `repeat`: the runs of its kind before it in that figure).

#include <string>
#include <string_view>
#include <vector>

#include "scenario.hpp"

namespace enmpc::sim {

// The font and line width of every figure.
inline constexpr const char* kFigureFont = "Sans,10";
inline constexpr double kSeriesWidth = 1.2;
inline constexpr double kFrontWidth = 2;  // a Pareto front: points joined by a line

// What picks a run's colour: its controller type and formulation ("" when it has none or
// the controller's default).
struct ControllerKind {
  std::string type, formulation;
  bool operator==(const ControllerKind&) const = default;
};
ControllerKind controller_kind(const Scenario& run);

// "#rrggbb" of the kind's `repeat`-th run in one figure (0: the first).
std::string controller_colour(const ControllerKind& kind, int repeat = 0);

// For series in figure order, each one's repeat (how many of its kind come before it).
std::vector<int> kind_repeats(const std::vector<ControllerKind>& kinds);

// A series' gnuplot line style: "lw 1.2 dt 1 lc rgb '#0072b2'".
std::string series_style(const ControllerKind& kind, int repeat, double width = kSeriesWidth);
// The same for filled boxes (histograms): "lc rgb '#0072b2' fs transparent solid 0.45 border";
// a repeat is hatched.
std::string box_style(const ControllerKind& kind, int repeat);

// The speed reference, the load: black, dashed.
std::string reference_style();
// A limit of the drive (flux, current): dark red, dashed, heavy; `which` (0, 1, ...) gives
// several limits of one panel distinct dash types.
std::string limit_style(int which = 0);
// A value the paper prints, drawn as a horizontal line in the colour of the run it belongs to.
std::string paper_value_style(const std::string& colour);
// Phase currents a, b, c.
std::string phase_style(int phase);

// `set terminal` for "png" or "svg" of the given size with the figures' font.
std::string terminal_line(std::string_view format, int width, int height);

// The machine's words and units for axes, from its plug-in (plugin_registry.hpp).
struct MachineAxes {
  std::string speed_unit = "m/s";                // "m/s" or "rad/s"
  std::string load_unit = "N";                   // "N" or "N m"
  std::string load_name = "force";               // "force" or "torque"
  std::string flux_name = "secondary flux";      // "secondary flux", "rotor flux", "stator flux"
  std::string current_name = "primary current";  // "primary current" (LIM), "stator current"
  bool linear = true;                            // a linear machine (speeds in m/s)
  bool flux_limited = true;  // the drive's flux limit applies to it (not to a PMSM)
};
MachineAxes machine_axes(const std::string& machine_type);

// A metric of the metric table as an axis label: its name in words and its unit, in the
// machine's units ("rms speed error [rad/s]"); an unknown key as it is.
std::string metric_axis_label(std::string_view key, const MachineAxes& machine);
// The name alone ("rms speed error"), for a panel title.
std::string metric_title(std::string_view key, const MachineAxes& machine);

}  // namespace enmpc::sim
