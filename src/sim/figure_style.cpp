#include "figure_style.hpp"

#include <algorithm>
#include <cstdint>

#include <fmt/format.h>

#include "metric_table.hpp"
#include "plugin_registry.hpp"

namespace enmpc::sim {
namespace {

// One colour per controller type and formulation (after Okabe and Ito's colour-blind-safe set);
// formulation "" is the controller's default. ENMPC's trade-off formulation keeps ENMPC's
// hue in a lighter blue.
struct KindColour {
  const char* type;
  const char* formulation;
  unsigned rgb;
};
constexpr KindColour kControllerColours[] = {
    {"enmpc", "", 0x0072b2},          // blue
    {"enmpc", "tradeoff", 0x56b4e9},  // sky blue
    {"dtc", "", 0xe69f00},            // orange
    {"foc", "", 0x2ca02c},            // green
    {"lmpc", "", 0xcc79a7},           // reddish purple
};
// For kinds the table does not list, by a hash of "type/formulation"; none is close to a
// listed colour, to the limit line's red or to black.
constexpr unsigned kSpareColours[] = {0x8c564b, 0x7f7f7f, 0xbcbd22, 0x17becf, 0x6a3d9a, 0xb15928};

constexpr unsigned kLimitColour = 0xc00000;
constexpr unsigned kPhaseColours[] = {0x000000, 0xd55e00, 0x0072b2};
// Dash types of repeated kinds: solid, long dash, dot-dash, dot.
constexpr int kRepeatDashes[] = {1, 5, 4, 3};

// FNV-1a, 32 bit: the same number on every platform and build.
std::uint32_t fnv1a(std::string_view text) {
  std::uint32_t h = 2166136261u;
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 16777619u;
  }
  return h;
}

unsigned base_colour(const ControllerKind& kind) {
  for (const KindColour& k : kControllerColours)
    if (kind.type == k.type && kind.formulation == k.formulation) return k.rgb;
  const std::string key = kind.type + "/" + kind.formulation;
  return kSpareColours[fnv1a(key) % std::size(kSpareColours)];
}

// The repeat-th shade of `rgb`: itself, then darker, lighter, darkest, and round again.
unsigned shade(unsigned rgb, int repeat) {
  static constexpr double kMix[] = {0.0, -0.45, 0.45, -0.7};
  const double mix = kMix[static_cast<std::size_t>(repeat) % std::size(kMix)];
  unsigned out = 0;
  for (int shift : {16, 8, 0}) {
    const double c = static_cast<double>((rgb >> shift) & 0xff);
    const double v = mix < 0 ? c * (1 + mix) : c + (255 - c) * mix;
    out |= static_cast<unsigned>(std::clamp(v + 0.5, 0.0, 255.0)) << shift;
  }
  return out;
}

std::string hex(unsigned rgb) {
  return fmt::format("#{:06x}", rgb);
}

struct MetricWords {
  const char* key;
  const char* words;  // {flux}, {current}, {speed}, {load} stand for the machine's words
};
// The metrics enmpc pareto offers as axes, in words; a key missing here reads as its name
// with spaces.
constexpr MetricWords kMetricWords[] = {
    {"transitions_per_s", "leg transitions"},
    {"device_switching_hz", "device switching frequency"},
    {"steady_switching_hz", "device switching frequency (steady window)"},
    {"state_changes_per_s", "switch-state changes"},
    {"rms_speed_error", "rms speed error"},
    {"max_speed_error", "peak speed error"},
    {"rms_speed_error_continuous", "rms speed error (continuous)"},
    {"settling_time_start", "settling time from start"},
    {"settling_time_load", "settling time after the load step"},
    {"load_recovery_time", "recovery time after the load step"},
    {"load_dip", "speed dip at the load step"},
    {"load_dip_continuous", "speed dip at the load step (continuous)"},
    {"ripple_rms", "rms speed ripple"},
    {"ripple_rms_continuous", "rms speed ripple (continuous)"},
    {"max_flux", "peak {flux}"},
    {"max_flux_estimate_error", "peak {flux} estimate error"},
    {"max_current", "peak {current}"},
    {"rms_current", "rms {current}"},
    {"constraint_violations", "periods over a limit"},
    {"infeasible_steps", "infeasible steps"},
    {"max_neutral_point_voltage", "peak neutral-point voltage"},
    {"pulse_number", "pulse number (switching / fundamental frequency)"},
    {"phase_current_rms", "phase current (rms)"},
    {"harmonic_current", "harmonic current (phase rms)"},
    {"current_thd", "current THD"},
    {"current_tdd", "current TDD"},
    {"harmonic_current_vs_opp", "harmonic current / optimal pulse pattern's"},
    {"max_reverse_excursion", "reverse travel"},
    {"nodes_per_step", "search nodes per step"},
};

std::string replace_all(std::string text, std::string_view from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at))
    text.replace(at, from.size(), to), at += to.size();
  return text;
}

// The unit of a metric in the machine's units.
std::string machine_unit(std::string_view unit, const MachineAxes& machine) {
  if (unit == "m/s") return machine.speed_unit;
  if (unit == "m") return machine.linear ? "m" : "rad";
  if (unit == "N") return machine.load_unit;
  return std::string(unit);
}

}  // namespace

ControllerKind controller_kind(const Scenario& run) {
  std::string formulation = run.controller.choice_or("formulation", "");
  if (formulation == "paper") formulation.clear();  // ENMPC's default
  return {run.controller.type, formulation};
}

std::string controller_colour(const ControllerKind& kind, int repeat) {
  return hex(shade(base_colour(kind), repeat));
}

std::vector<int> kind_repeats(const std::vector<ControllerKind>& kinds) {
  std::vector<int> repeats;
  for (std::size_t i = 0; i < kinds.size(); ++i)
    repeats.push_back(static_cast<int>(
        std::count(kinds.begin(), kinds.begin() + static_cast<long>(i), kinds[i])));
  return repeats;
}

std::string series_style(const ControllerKind& kind, int repeat, double width) {
  return fmt::format("lw {} dt {} lc rgb '{}'", width,
                     kRepeatDashes[static_cast<std::size_t>(repeat) % std::size(kRepeatDashes)],
                     controller_colour(kind, repeat));
}

std::string box_style(const ControllerKind& kind, int repeat) {
  // Overlaid bars of one hue tell apart by their fill: solid, then hatched each way, crossed.
  static constexpr const char* kFills[] = {"transparent solid 0.45", "transparent pattern 4",
                                           "transparent pattern 5", "transparent pattern 2"};
  return fmt::format("lc rgb '{}' fs {} border", controller_colour(kind, repeat),
                     kFills[static_cast<std::size_t>(repeat) % std::size(kFills)]);
}

std::string reference_style() {
  return "dt 2 lw 1.2 lc rgb 'black'";
}

std::string limit_style(int which) {
  static constexpr int kDashes[] = {2, 4, 5};
  return fmt::format("dt {} lw 2 lc rgb '{}'",
                     kDashes[static_cast<std::size_t>(which) % std::size(kDashes)],
                     hex(kLimitColour));
}

std::string paper_value_style(const std::string& colour) {
  return fmt::format("dt 3 lw 2.5 lc rgb '{}'", colour);
}

std::string phase_style(int phase) {
  return fmt::format(
      "lw 1 lc rgb '{}'",
      hex(kPhaseColours[static_cast<std::size_t>(phase) % std::size(kPhaseColours)]));
}

std::string terminal_line(std::string_view format, int width, int height) {
  return format == "png" ? fmt::format("set terminal pngcairo size {},{} font '{}'\n", width,
                                       height, kFigureFont)
                         : fmt::format("set terminal svg size {},{} font '{}' dynamic\n", width,
                                       height, kFigureFont);
}

MachineAxes machine_axes(const std::string& machine_type) {
  MachineAxes axes;
  const MachineEntry* m = find_machine(machine_type);
  if (!m) return axes;
  axes.speed_unit = m->speed_unit;
  axes.load_unit = m->load_unit;
  axes.load_name = m->load_name;
  axes.flux_name = m->flux_name;
  axes.linear = std::string_view(m->position_unit) == "m";
  axes.current_name = axes.linear ? "primary current" : "stator current";
  axes.flux_limited = m->flux_limited;
  return axes;
}

std::string metric_title(std::string_view key, const MachineAxes& machine) {
  std::string words = replace_all(std::string(key), "_", " ");
  for (const MetricWords& w : kMetricWords)
    if (key == w.key) words = w.words;
  words = replace_all(words, "{flux}", machine.flux_name);
  return replace_all(words, "{current}", machine.current_name);
}

std::string metric_axis_label(std::string_view key, const MachineAxes& machine) {
  const MetricRow* row = find_metric(key);
  if (!row) return std::string(key);
  const std::string unit = machine_unit(row->unit, machine);
  const std::string words = metric_title(key, machine);
  return unit.empty() || unit == "-" ? words : fmt::format("{} [{}]", words, unit);
}

}  // namespace enmpc::sim
