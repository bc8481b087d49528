#include "plot_script.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "figure_style.hpp"

namespace enmpc::sim {
namespace {

namespace fs = std::filesystem;

const char* const kFigures[] = {"speed", "force", "currents", "limits", "switching"};

// Headroom above the larger of a limit and the runs' peak: the limit line never lies on the
// frame.
constexpr double kLimitHeadroom = 1.12;

std::string quoted(const fs::path& path) {
  return gnuplot_string(path.generic_string());
}

std::string capitalised(std::string text) {
  if (!text.empty() && text[0] >= 'a' && text[0] <= 'z') text[0] = static_cast<char>(text[0] - 32);
  return text;
}

long trace_rows(const PlotRun& run) {
  return step_count(run.scenario) / std::max(1L, run.trace_every);
}

// Each run's line style, the same in every figure of the set.
std::vector<std::string> run_styles(const std::vector<PlotRun>& runs) {
  std::vector<ControllerKind> kinds;
  for (const PlotRun& run : runs) kinds.push_back(controller_kind(run.scenario));
  const std::vector<int> repeats = kind_repeats(kinds);
  std::vector<std::string> styles;
  for (std::size_t i = 0; i < runs.size(); ++i)
    styles.push_back(series_style(kinds[i], repeats[i]));
  return styles;
}

// One curve per run: `using` expression over trace.csv columns
// (1 t, 2 w, 3 v, 4 i_alpha, 5 i_beta, 6 lambda_alpha, 7 lambda_beta, 10-12 u, 13 F_e, 14 F_L).
// `full_range`: the curve spans the whole run, so every n-th row is enough for a readable
// figure (at most ~5000 points a curve keeps SVG files small); zooms use every row.
std::string curves(const std::vector<PlotRun>& runs, const std::vector<std::string>& styles,
                   const std::string& file, const std::string& using_expr,
                   const std::string& suffix = "", bool full_range = true) {
  std::string text;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (i) text += ", \\\n     ";
    const long stride =
        full_range && file == "trace.csv" ? std::max(1L, trace_rows(runs[i]) / 5000) : 1;
    text += fmt::format("{} every {}::1 using {} with lines {} title {} noenhanced",
                        quoted(runs[i].dir / file), stride, using_expr, styles[i],
                        gnuplot_string(runs[i].label + suffix));
  }
  return text;
}

// gnuplot lines that set `low` and `high` to the least and greatest of `using_expr` over
// every row of every run's trace (rows where it is 1/0 left out), starting from `low0` and
// `high0`; a run with no such row adds nothing (stats then only warns).
std::string data_extremes(const std::vector<PlotRun>& runs, const std::string& using_expr,
                          const std::string& low, const std::string& high, const std::string& low0,
                          const std::string& high0) {
  std::string text = fmt::format("{} = {}; {} = {}\n", low, low0, high, high0);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (trace_rows(runs[i]) < 1) continue;
    const std::string name = fmt::format("{}_{}", low, i);
    text += fmt::format(
        "stats {} every ::1 using {} nooutput name '{}'\n"
        "if (exists('{}_min')) {{ if ({}_min < {}) {{ {} = {}_min }}; if ({}_max > {}) {{ {} = "
        "{}_max }} }}\n",
        quoted(runs[i].dir / "trace.csv"), using_expr, name, name, name, low, low, name, name, high,
        high, name);
  }
  return text;
}

// Draws the same figure to PNG and SVG.
std::string both_formats(const fs::path& figures, const std::string& name, int width, int height,
                         const std::string& body) {
  std::string text;
  for (const char* format : {"png", "svg"}) {
    text += terminal_line(format, width, height);
    text += fmt::format("set output {}\n{}unset multiplot\nset output\n",
                        quoted(figures / (name + "." + format)), body);
  }
  return text;
}

// The distinct values of `limit` over the runs, each with the labels of the runs it is
// theirs, in the order they first appear.
struct LimitGroup {
  double value;
  std::vector<std::string> labels;
};
std::vector<LimitGroup> limit_groups(const std::vector<PlotRun>& runs, double DriveLimits::*limit) {
  std::vector<LimitGroup> groups;
  for (const PlotRun& run : runs) {
    const double value = effective_limits(run.scenario).*limit;
    auto g = std::find_if(groups.begin(), groups.end(),
                          [&](const LimitGroup& x) { return x.value == value; });
    if (g == groups.end()) g = groups.insert(groups.end(), LimitGroup{value, {}});
    g->labels.push_back(run.label);
  }
  return groups;
}

// A panel of a magnitude against the runs' limits: y from 0 to at least kLimitHeadroom x the
// larger of the limits and the peaks, so that no limit line is on the frame.
std::string limit_panel(const std::vector<PlotRun>& runs, const std::vector<std::string>& styles,
                        const std::string& using_expr, const std::vector<LimitGroup>& limits,
                        double PlotRun::*peak, const std::string& unit) {
  double top = 0;
  for (const LimitGroup& g : limits) top = std::max(top, g.value);
  for (const PlotRun& run : runs)
    if (std::isfinite(run.*peak)) top = std::max(top, run.*peak);
  std::string text = top > 0 ? fmt::format("set yrange [0:{:.6g}<*]\n", kLimitHeadroom * top)
                             : std::string("set yrange [0:*]\n");
  text += "plot " + curves(runs, styles, "trace.csv", using_expr);
  for (std::size_t i = 0; i < limits.size(); ++i) {
    std::string title = fmt::format("limit {:g} {}", limits[i].value, unit);
    if (limits.size() > 1) {
      title += ":";
      for (std::size_t k = 0; k < limits[i].labels.size(); ++k)
        title += (k ? ", " : " ") + limits[i].labels[k];
    }
    text += fmt::format(", \\\n     {:g} with lines {} title {} noenhanced", limits[i].value,
                        limit_style(static_cast<int>(i)), gnuplot_string(title));
  }
  return text + "\nset autoscale y\n";
}

}  // namespace

std::string gnuplot_string(const std::string& text) {
  std::string s = "'";
  for (char c : text) {
    if (c == '\'')
      s += "''";
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      s += ' ';
    else
      s += c;
  }
  return s + "'";
}

std::vector<std::string> plot_files() {
  std::vector<std::string> files;
  for (const char* name : kFigures)
    for (const char* format : {".png", ".svg"}) files.push_back(std::string(name) + format);
  return files;
}

std::string plot_script(const fs::path& figures, const std::string& title,
                        const std::vector<PlotRun>& runs, const PlotNotes& notes) {
  const Scenario& first = runs.front().scenario;
  const MachineAxes machine = machine_axes(first.machine.type);
  const std::vector<std::string> styles = run_styles(runs);
  const double end = static_cast<double>(step_count(first)) * control_period(first);
  // The first load step strictly inside the run, if any: zooms go there.
  const Breakpoint* step = nullptr;
  for (const Breakpoint& b : first.load.steps())
    if (b.t > 0 && b.t < end) {
      step = &b;
      break;
    }
  const double zoom_from = step ? std::max(0.0, step->t - 0.01) : std::max(0.0, end - 0.05);
  const double zoom_to = step ? std::min(end, step->t + 0.04) : end;
  const double amps_from = step ? std::max(0.0, step->t - 0.02) : zoom_from;
  const double amps_to = step ? std::min(end, step->t + 0.03) : end;
  const std::string where =
      step ? fmt::format("around the load step at {:g} s", step->t) : "the last 50 ms";
  const std::string heading = gnuplot_string(title);
  const fs::path reference_file = runs.front().dir / "trace.csv";
  const std::string speed_label = gnuplot_string(fmt::format("speed [{}]", machine.speed_unit));
  const std::string load_symbol = machine.linear ? "F" : "T";
  std::ostringstream s;
  s << "# Generated by enmpc; redraw from the folder of the results with: gnuplot "
    << (figures / "plots.gp").generic_string()
    // Fixed margins: the panels of a figure share one frame width whatever their legends.
    << "\nset datafile separator ','\nset grid\nset key outside right top\n"
       "set lmargin 10\nset rmargin at screen 0.74\n"
       "s3 = sqrt(3.0)\n";
  const std::string reference =
      fmt::format("{} every ::1 using 1:2 with lines {} title 'reference w'",
                  quoted(reference_file), reference_style());

  // Speed: the range from every row of every trace and the reference, 0 always in it, so
  // that reverse travel at start is never thinned or scaled away. The data's extremes are
  // taken once, before the figure is drawn in both formats.
  s << data_extremes(runs, "3", "speed_low", "speed_high", "0", "0")
    << data_extremes({runs.front()}, "2", "reference_low", "reference_high", "0", "0")
    << "if (reference_low < speed_low) { speed_low = reference_low }\n"
       "if (reference_high > speed_high) { speed_high = reference_high }\n"
       "speed_pad = 0.06 * (speed_high - speed_low) + 1e-9\n";
  std::string speed = fmt::format(
      "set multiplot layout {},1 title {} noenhanced\n"
      "set xlabel 't [s]'\nset ylabel {}\nset xrange [0:{}]\n"
      "set yrange [speed_low - speed_pad:speed_high + speed_pad]\nset xzeroaxis lt -1 lw 1\n"
      "if (speed_low < 0) {{ set label 1 sprintf({}, speed_low) at graph 0.02, graph 0.06 "
      "front }}\n"
      "set title 'Speed'\nplot {}, \\\n     {}\nunset label 1\nset autoscale y\n",
      step ? 2 : 1, heading, speed_label, end,
      gnuplot_string(fmt::format("reverse travel: lowest speed %.3g {}", machine.speed_unit)),
      reference, curves(runs, styles, "trace.csv", "1:3"));
  if (step)
    speed += fmt::format(
        "set xrange [{}:{}]\nset title {}\n"
        "plot {}, \\\n     {}\n",
        zoom_from, zoom_to, gnuplot_string("Zoom " + where), reference,
        curves(runs, styles, "trace.csv", "1:3", "", false));
  speed += "unset xzeroaxis\nset autoscale x\n";
  s << both_formats(figures, "speed", 1100, 800, speed);

  // Force (torque): scaled to the runs after the start-up span and to the load; start-up
  // peaks beyond that are clipped by the frame and their extremes named.
  {
    const double startup = std::min(kStartupSpan, 0.25 * end);
    const std::string after = fmt::format("($1 >= {} ? $13 : 1/0)", startup);
    // 0 is always in the frame: a force (torque) is read against it.
    s << data_extremes({runs.front()}, "14", "load_low", "load_high", "1e300", "-1e300")
      << "if (load_low > 0) { load_low = 0 }\nif (load_high < 0) { load_high = 0 }\n"
      << data_extremes(runs, after, "force_low", "force_high", "load_low", "load_high")
      << data_extremes(runs, "13", "force_min", "force_max", "force_low", "force_high")
      << "if (force_low > force_high) { force_low = -1; force_high = 1 }\n"
         "force_pad = 0.08 * (force_high - force_low) + 1e-9\n";
    const std::string unit = machine.load_unit;
    const std::string body = fmt::format(
        "set multiplot layout 1,1 title {} noenhanced\nset xlabel 't [s]'\nset ylabel {}\n"
        "set xrange [0:{}]\nset yrange [force_low - force_pad:force_high + force_pad]\n"
        "if (force_max > force_high + force_pad) {{ set label 1 sprintf({}, force_max) at graph "
        "0.02, graph 0.94 front }}\n"
        "if (force_min < force_low - force_pad) {{ set label 2 sprintf({}, force_min) at graph "
        "0.02, graph 0.06 front }}\n"
        "set title {}\n"
        "plot {}, \\\n     {} every ::1 using 1:14 with lines {} title {} noenhanced\n"
        "unset label 1\nunset label 2\nset autoscale xy\n",
        heading, gnuplot_string(fmt::format("{} [{}]", machine.load_name, unit)), end,
        gnuplot_string(
            fmt::format("start-up peak %.4g {} clipped (scale from t = {:g} s)", unit, startup)),
        gnuplot_string(
            fmt::format("start-up low %.4g {} clipped (scale from t = {:g} s)", unit, startup)),
        gnuplot_string(machine.linear ? "Electromagnetic force F_e (eq 6) and load F_L"
                                      : "Electromagnetic torque T_e and load T_L"),
        curves(runs, styles, "trace.csv", "1:13", " " + load_symbol + "_e"), quoted(reference_file),
        reference_style(), gnuplot_string("load " + load_symbol + "_L"));
    s << both_formats(figures, "force", 1100, 500, body);
  }

  // Currents: one panel per run, all on the scale of the largest |i_s| in the window.
  {
    const std::string window =
        fmt::format("($1 >= {} && $1 <= {} ? sqrt($4**2 + $5**2) : 1/0)", amps_from, amps_to);
    s << data_extremes(runs, window, "amps_low", "amps_high", "0", "0")
      << "amps_top = 1.08 * amps_high + 1e-9\n";
    std::string body = fmt::format(
        "set multiplot layout {},1 title {} noenhanced\nset xlabel 't [s]'\n"
        "set ylabel {}\nset xrange [{}:{}]\nset yrange [-amps_top:amps_top]\n",
        runs.size(), heading, gnuplot_string(machine.current_name + " [A]"), amps_from, amps_to);
    const char* const phases[] = {"i_a", "i_b", "i_c"};
    const char* const phase_expr[] = {"1:4", "1:(-$4/2 - s3/2*$5)", "1:(-$4/2 + s3/2*$5)"};
    for (const PlotRun& run : runs) {
      const std::string file = quoted(run.dir / "trace.csv");
      body += fmt::format("set title {} noenhanced\nplot ",
                          gnuplot_string("Three-phase " + machine.current_name + "s, " + run.label +
                                         " (" + where + ")"));
      for (int p = 0; p < 3; ++p)
        body += fmt::format("{}{} every 1::1 using {} with lines {} title '{}'",
                            p ? ", \\\n     " : "", file, phase_expr[p], phase_style(p), phases[p]);
      body += "\n";
    }
    body += "set autoscale xy\n";
    s << both_formats(figures, "currents", 1100, 300 + 250 * static_cast<int>(runs.size()), body);
  }

  // Flux and current against the limits each run has.
  {
    const std::string flux_name = capitalised(machine.flux_name);
    const std::string current_name = capitalised(machine.current_name);
    std::string body = fmt::format(
        "set multiplot layout 2,1 title {} noenhanced\nset xlabel 't [s]'\nset xrange [0:{}]\n"
        "set ylabel {}\n",
        heading, end, gnuplot_string(machine.flux_name + " magnitude [Wb]"));
    if (machine.flux_limited) {
      const std::vector<LimitGroup> flux = limit_groups(runs, &DriveLimits::flux_max);
      body += fmt::format("set title {}\n",
                          gnuplot_string(fmt::format("{} magnitude and its limit{}", flux_name,
                                                     flux.size() > 1 ? "s" : "")));
      body += limit_panel(runs, styles, "1:(sqrt($6**2+$7**2))", flux, &PlotRun::peak_flux, "Wb");
    } else {
      body += fmt::format("set title {}\n",
                          gnuplot_string(flux_name + " magnitude (the machine has no flux limit)"));
      body += limit_panel(runs, styles, "1:(sqrt($6**2+$7**2))", {}, &PlotRun::peak_flux, "Wb");
    }
    const std::vector<LimitGroup> amps = limit_groups(runs, &DriveLimits::current_max);
    body += fmt::format("set ylabel {}\nset title {}\n",
                        gnuplot_string(machine.current_name + " magnitude [A]"),
                        gnuplot_string(fmt::format("{} magnitude and its limit{}", current_name,
                                                   amps.size() > 1 ? "s" : "")));
    body += limit_panel(runs, styles, "1:(sqrt($4**2+$5**2))", amps, &PlotRun::peak_current, "A");
    body += "set autoscale x\n";
    s << both_formats(figures, "limits", 1100, 800, body);
  }

  // A log scale needs a positive rate somewhere in every curve: not for a run that never
  // switched.
  bool log_scale = true;
  for (const PlotRun& run : runs) log_scale = log_scale && run.transitions_per_s > 0;
  std::string paper;
  for (const PaperRate& rate : notes.paper_rates) {
    if (!(rate.transitions_per_s > 0)) continue;
    std::string colour = "#000000";
    std::vector<ControllerKind> kinds;
    for (const PlotRun& run : runs) kinds.push_back(controller_kind(run.scenario));
    const std::vector<int> repeats = kind_repeats(kinds);
    for (std::size_t i = 0; i < runs.size(); ++i)
      if (runs[i].label == rate.run_label) {
        colour = controller_colour(kinds[i], repeats[i]);
        break;
      }
    paper +=
        fmt::format(", \\\n     {:g} with lines {} title {} noenhanced", rate.transitions_per_s,
                    paper_value_style(colour), gnuplot_string(rate.text));
  }
  s << both_formats(
      figures, "switching", 1100, 500,
      fmt::format(
          "set multiplot layout 1,1 title {} noenhanced\nset xlabel 't [s]'\n"
          "set ylabel 'transitions / s (1 ms windows, 3 legs)'\nset xrange [0:{}]\n"
          "set title {}\n{}"
          "plot {}{}\n{}set autoscale x\n",
          heading, end,
          gnuplot_string(notes.paper_rates.empty()
                             ? "Switching events over time"
                             : "Switching events over time, and the paper's rates"),
          log_scale ? "set logscale y\n" : "",
          curves(runs, styles, "switching.csv", log_scale ? "1:($2 > 0 ? $2 : 1/0)" : "1:2"), paper,
          log_scale ? "unset logscale y\n" : ""));
  return s.str();
}

}  // namespace enmpc::sim
