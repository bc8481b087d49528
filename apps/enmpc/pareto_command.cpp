#include "pareto_command.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <regex>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "gnuplot_run.hpp"
#include "sim/one_line.hpp"
#include "sim/sweep_pareto.hpp"
#include "sim/sweep_store.hpp"
#include "sim/writers.hpp"

namespace enmpc::app {
namespace {

namespace fs = std::filesystem;
using sim::Cell;

// Units of the metrics of docs/metrics.md, for axis labels (fixed text, never user text).
std::string with_unit(const std::string& metric) {
  static const std::map<std::string, std::string> units = {{"transitions_per_s", "1/s"},
                                                           {"state_changes_per_s", "1/s"},
                                                           {"device_switching_hz", "Hz"},
                                                           {"rms_speed_error", "m/s"},
                                                           {"max_speed_error", "m/s"},
                                                           {"settling_time_start", "s"},
                                                           {"settling_time_load", "s"},
                                                           {"max_flux", "Wb"},
                                                           {"max_current", "A"},
                                                           {"max_flux_estimate_error", "Wb"},
                                                           {"constraint_violations", "periods"},
                                                           {"infeasible_steps", "steps"},
                                                           {"fault_steps", "steps"},
                                                           {"nodes_per_step", "nodes"},
                                                           {"ripple_rms", "m/s"},
                                                           {"load_dip", "m/s"},
                                                           {"load_recovery_time", "s"},
                                                           {"rms_speed_error_continuous", "m/s"},
                                                           {"ripple_rms_continuous", "m/s"},
                                                           {"load_dip_continuous", "m/s"},
                                                           {"rms_current", "A"}};
  const auto it = units.find(metric);
  return it == units.end() ? metric : metric + " [" + it->second + "]";
}

int refuse(const std::string& what) {
  fmt::print(stderr, "enmpc pareto: error: {}\n", sim::one_line(what));
  return 2;
}

std::optional<double> number(const Cell& c) {
  if (const auto* i = std::get_if<std::int64_t>(&c)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(&c)) return *d;
  return std::nullopt;
}

// A label as one field of a tab-separated data file: no tabs or line breaks.
std::string data_field(const std::string& text) {
  std::string out;
  for (char c : text) out += (c == '\t' || c == '\n' || c == '\r') ? ' ' : c;
  return out.empty() ? "-" : out;
}

struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<Cell>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    return -1;
  }
  std::string text(const std::vector<Cell>& row, const std::string& name) const {
    const int i = col(name);
    return i < 0 ? std::string() : sim::cell_text(row[i]);
  }
};

// The metric columns: between `failure` and `wall_s`.
std::vector<std::string> metric_names(const Table& t) {
  std::vector<std::string> out;
  const int from = t.col("failure"), to = t.col("wall_s");
  for (int i = from + 1; from >= 0 && i < (to < 0 ? static_cast<int>(t.names.size()) : to); ++i)
    out.push_back(t.names[i]);
  return out;
}

// The paper's operating point: ENMPC with every controller setting at its default (Section V:
// Nu = 1, P_j = 1, Q = 1e6, Pi = 500, K = 150, Ts = 100 us, nominal model).
bool matches(const Table& t, const std::vector<Cell>& row, const nlohmann::json& settings,
             const std::string& prefix) {
  for (auto it = settings.begin(); it != settings.end(); ++it) {
    const std::string name = prefix + "." + it.key();
    if (it->is_object()) {
      if (!matches(t, row, *it, name)) return false;
      continue;
    }
    const int i = t.col(name);
    if (i < 0) continue;
    const Cell& cell = row[i];
    if (it->is_number()) {
      const auto v = number(cell);
      if (!v || *v != it->get<double>()) return false;
    } else if (it->is_boolean()) {
      if (sim::cell_text(cell) != (it->get<bool>() ? "true" : "false")) return false;
    } else if (it->is_string()) {
      if (sim::cell_text(cell) != it->get<std::string>()) return false;
    } else if (sim::cell_text(cell) != it->dump()) {  // lists are stored as JSON text
      return false;
    }
  }
  return true;
}

// The paper's operating point: ENMPC with every controller setting at its default (Section V:
// Nu = 1, P_j = 1, Q = 1e6, Pi = 500, K = 150, Ts = 100 us, nominal model).
bool is_operating_point(const Table& t, const std::vector<Cell>& row) {
  if (t.text(row, "controller.type") != "enmpc") return false;
  static const nlohmann::json defaults = sim::scenario_json(sim::Scenario{})["controller"];
  return matches(t, row, defaults, "controller");
}

std::string write_or(const fs::path& path, const std::string& text, std::string& error) {
  if (error.empty()) error = sim::write_file_atomically(path, text);
  return error;
}

// Figure files are drawn as *.partial and renamed once gnuplot succeeded.
std::string publish(const fs::path& dir, const std::vector<std::string>& names) {
  for (const std::string& n : names) {
    std::error_code e;
    fs::rename(dir / (n + ".partial"), dir / n, e);
    if (e)
      return fmt::format("cannot rename {}: {}", (dir / (n + ".partial")).string(), e.message());
  }
  return {};
}

std::string terminal_lines(const std::string& stem, const std::string& plots) {
  return fmt::format(
      "set terminal pngcairo size 1100,750 noenhanced\nset output '{0}.png.partial'\n{1}"
      "set terminal svg size 1100,750 noenhanced\nset output '{0}.svg.partial'\n{1}set output\n",
      stem, plots);
}

struct MetricPointRow {
  double x, y;
};

int pareto_fronts(const ParetoOptions& o, const Table& t, const fs::path& dir) {
  const int xi = t.col(o.x), yi = t.col(o.y), label = t.col("label"), status = t.col("status");
  struct Family {
    std::string label;
    std::vector<sim::MetricPoint> points;
    std::vector<std::size_t> rows;
  };
  std::vector<Family> families;
  long plotted = 0;
  bool nonnegative = true;
  std::vector<MetricPointRow> operating;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    if (sim::cell_text(row[status]) != "ok") continue;
    const auto x = number(row[xi]), y = number(row[yi]);
    if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y)) continue;
    const std::string name = sim::cell_text(row[label]);
    auto f = std::find_if(families.begin(), families.end(),
                          [&](const Family& g) { return g.label == name; });
    if (f == families.end()) f = families.insert(families.end(), Family{name, {}, {}});
    f->points.push_back({*x, *y});
    f->rows.push_back(r);
    nonnegative = nonnegative && *x >= 0 && *y >= 0;
    ++plotted;
    if (is_operating_point(t, row)) operating.push_back({*x, *y});
  }
  // Log axes when nothing is negative; points at zero (a run that never switched) stay in
  // pareto.csv but cannot be drawn there.
  const bool log = nonnegative;
  long hidden = 0;
  const auto drawable = [&](double x, double y) { return !log || (x > 0 && y > 0); };
  std::string all = "x\ty\n", op = "x\ty\n";
  for (const Family& f : families)
    for (const sim::MetricPoint& p : f.points) {
      if (drawable(p.x, p.y)) {
        all += fmt::format("{}\t{}\n", p.x, p.y);
      } else {
        ++hidden;
      }
    }
  for (const MetricPointRow& p : operating)
    if (drawable(p.x, p.y)) op += fmt::format("{}\t{}\n", p.x, p.y);
  const long ops = static_cast<long>(operating.size());
  if (plotted == 0)
    return refuse(fmt::format("{}: no point ran ok with finite {} and {}", dir.string(), o.x, o.y));

  std::vector<std::string> setting_columns = {"controller.type"};
  for (const std::string& n : t.names)
    if (n.starts_with("axis.")) setting_columns.push_back(n);
  std::string csv = "family,id,";
  csv += sim::csv_field(o.x) + "," + sim::csv_field(o.y);
  for (const std::string& n : setting_columns) {
    csv += ',';
    csv += sim::csv_field(n);
  }
  csv += "\r\n";
  std::string error;
  std::string plots = fmt::format(
      "set datafile separator '\\t'\nset key outside bottom center horizontal\nset grid\n"
      "set xlabel '{}'\nset ylabel '{}'\n{}",
      with_unit(o.x), with_unit(o.y), log ? "set logscale xy\n" : "");
  std::string plot_cmd =
      "plot 'pareto_all.dat' using 1:2 with points pt 7 ps 0.5 lc rgb '#c8c8c8' "
      "title 'all points'";
  for (std::size_t f = 0; f < families.size(); ++f) {
    const std::vector<std::size_t> front = sim::pareto_front(families[f].points);
    std::string data = data_field(families[f].label) + "\t-\n";
    for (std::size_t k : front) {
      const auto& row = t.rows[families[f].rows[k]];
      if (drawable(families[f].points[k].x, families[f].points[k].y))
        data += fmt::format("{}\t{}\n", families[f].points[k].x, families[f].points[k].y);
      csv += sim::csv_field(families[f].label) + "," + sim::cell_text(row[0]) + "," +
             fmt::format("{},{}", families[f].points[k].x, families[f].points[k].y);
      for (const std::string& n : setting_columns) {
        csv += ',';
        csv += sim::csv_field(t.text(row, n));
      }
      csv += "\r\n";
    }
    write_or(dir / fmt::format("pareto_front_{}.dat", f), data, error);
    // The family's name is the column header of its data file: data, never script text.
    plot_cmd += fmt::format(
        ", 'pareto_front_{}.dat' using 1:2 with linespoints lw 2 pt 7 ps 0.8 "
        "title columnheader(1)",
        f);
  }
  if (ops > 0)
    plot_cmd +=
        ", 'pareto_op.dat' using 1:2 with points pt 3 ps 3 lw 2 lc rgb 'black' "
        "title \"paper's operating point (ENMPC defaults)\"";
  write_or(dir / "pareto.csv", csv, error);
  write_or(dir / "pareto_all.dat", all, error);
  write_or(dir / "pareto_op.dat", op, error);
  write_or(dir / "pareto.gp", terminal_lines("pareto", plots + plot_cmd + "\n"), error);
  if (!error.empty()) {
    fmt::print(stderr, "enmpc pareto: error: {}\n", sim::one_line(error));
    return 1;
  }
  if (!o.quiet) {
    for (const Family& f : families)
      fmt::print("{}: {} points, {} on the front\n", f.label, f.points.size(),
                 sim::pareto_front(f.points).size());
    if (hidden > 0)
      fmt::print("{} points with a zero {} or {} are in pareto.csv but not on the log axes\n",
                 hidden, o.x, o.y);
    if (ops == 0) fmt::print("the paper's operating point (ENMPC defaults) is not in this sweep\n");
    fmt::print("{}\n", (dir / "pareto.csv").string());
  }
  const GnuplotRun g = run_gnuplot(dir, "pareto.gp");
  if (!g.found) {
    fmt::print(stderr, "enmpc pareto: gnuplot is not installed: figures skipped\n");
    return 0;
  }
  if (!g.ok) {
    fmt::print(stderr, "enmpc pareto: error: gnuplot failed (see {})\n",
               (dir / "gnuplot.log").string());
    return 1;
  }
  if (std::string e = publish(dir, {"pareto.png", "pareto.svg"}); !e.empty()) return refuse(e);
  if (!o.quiet)
    fmt::print("{}, {}\n", (dir / "pareto.png").string(), (dir / "pareto.svg").string());
  return 0;
}

// Monte-Carlo sweeps: distributions over the perturbed plants.
int montecarlo(const ParetoOptions& o, const Table& t, const fs::path& dir) {
  const std::vector<std::string> wanted = {
      "rms_speed_error",       "max_speed_error",   "max_current",       "max_flux",
      "constraint_violations", "transitions_per_s", "settling_time_load"};
  const int status = t.col("status"), label = t.col("label");
  std::map<std::string, long> states;
  for (const auto& row : t.rows) states[sim::cell_text(row[status])]++;
  std::vector<std::string> labels;
  for (const auto& row : t.rows)
    if (std::find(labels.begin(), labels.end(), sim::cell_text(row[label])) == labels.end())
      labels.push_back(sim::cell_text(row[label]));
  std::string csv = "family,metric,n,p5,p50,p95,max\r\n";
  std::string md = fmt::format(
      "| controller | metric | n | p5 | p50 | p95 | max |\n|---|---|---|---|---|---|---|\n");
  std::string error;
  std::string plots =
      "set datafile separator '\\t'\nset style fill transparent solid 0.45\n"
      "set multiplot layout 2,2\n";
  int panel = 0;
  for (const std::string& metric : wanted) {
    const int m = t.col(metric);
    if (m < 0) continue;
    for (std::size_t l = 0; l < labels.size(); ++l) {
      std::vector<double> v;
      for (const auto& row : t.rows)
        if (sim::cell_text(row[status]) == "ok" && sim::cell_text(row[label]) == labels[l])
          if (auto x = number(row[m]); x && std::isfinite(*x)) v.push_back(*x);
      const auto p = [&](double q) { return fmt::format("{:.6g}", sim::percentile(v, q)); };
      csv += fmt::format("{},{},{},{},{},{},{}\r\n", sim::csv_field(labels[l]), metric, v.size(),
                         p(0.05), p(0.5), p(0.95), p(1.0));
      std::string safe = labels[l];
      for (char& c : safe)
        if (c == '|' || c == '\n' || c == '\r') c = ' ';
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", safe, metric, v.size(), p(0.05),
                        p(0.5), p(0.95), p(1.0));
      if (panel < 4 && (metric == "rms_speed_error" || metric == "max_current" ||
                        metric == "max_flux" || metric == "constraint_violations")) {
        const sim::Histogram h = sim::histogram(v, 30);
        std::string data = data_field(labels[l]) + "\t-\n";
        for (std::size_t b = 0; b < h.counts.size(); ++b)
          data += fmt::format("{}\t{}\n", h.low + (static_cast<double>(b) + 0.5) * h.width,
                              h.counts[b]);
        write_or(dir / fmt::format("mc_{}_{}.dat", metric, l), data, error);
      }
    }
    if (panel < 4 && (metric == "rms_speed_error" || metric == "max_current" ||
                      metric == "max_flux" || metric == "constraint_violations")) {
      plots += fmt::format("set title '{}'\nset xlabel '{}'\nset ylabel 'plants'\nplot ", metric,
                           with_unit(metric));
      for (std::size_t l = 0; l < labels.size(); ++l)
        plots += fmt::format("{}'mc_{}_{}.dat' using 1:2 with boxes title columnheader(1)",
                             l ? ", " : "", metric, l);
      plots += "\n";
      ++panel;
    }
  }
  plots += "unset multiplot\n";
  std::string counts;
  for (const auto& [s, n] : states)
    counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n, s);
  md = fmt::format("Points: {} ({}).\n\n", t.rows.size(), counts) + md;
  write_or(dir / "montecarlo.csv", csv, error);
  write_or(dir / "montecarlo.md", md, error);
  write_or(dir / "montecarlo.gp", terminal_lines("montecarlo", plots), error);
  if (!error.empty()) {
    fmt::print(stderr, "enmpc pareto: error: {}\n", sim::one_line(error));
    return 1;
  }
  if (!o.quiet) fmt::print("{}{}\n", md, (dir / "montecarlo.md").string());
  const GnuplotRun g = run_gnuplot(dir, "montecarlo.gp");
  if (!g.found) {
    fmt::print(stderr, "enmpc pareto: gnuplot is not installed: figures skipped\n");
    return 0;
  }
  if (!g.ok) {
    fmt::print(stderr, "enmpc pareto: error: gnuplot failed (see {})\n",
               (dir / "gnuplot.log").string());
    return 1;
  }
  if (std::string e = publish(dir, {"montecarlo.png", "montecarlo.svg"}); !e.empty())
    return refuse(e);
  if (!o.quiet)
    fmt::print("{}, {}\n", (dir / "montecarlo.png").string(), (dir / "montecarlo.svg").string());
  return 0;
}

}  // namespace

void add_pareto_options(CLI::App& command, ParetoOptions& o) {
  command.add_option("dir", o.dir, "Folder of a sweep (holds results.sqlite)")->required();
  command.add_option("--x", o.x, "Metric on the x axis (minimised)")->capture_default_str();
  command.add_option("--y", o.y, "Metric on the y axis (minimised)")->capture_default_str();
  command.add_flag("--quiet", o.quiet, "Print nothing but errors");
}

int pareto_command(const ParetoOptions& o) {
  const fs::path dir = o.dir;
  std::string error;
  std::unique_ptr<sim::SweepStore> store =
      sim::SweepStore::open_read(dir / "results.sqlite", error);
  if (!store) return refuse(error);
  Table t{store->column_names(), store->rows()};
  store.reset();
  const std::vector<std::string> metrics = metric_names(t);
  // Metric names reach the gnuplot script as axis labels: identifiers only.
  for (const std::string* m : {&o.x, &o.y})
    if (!std::regex_match(*m, std::regex("[A-Za-z0-9_.]+")))
      return refuse(fmt::format("--{}: a metric name is letters, digits, _ and . only",
                                m == &o.x ? "x" : "y"));
  for (const std::string* m : {&o.x, &o.y})
    if (std::find(metrics.begin(), metrics.end(), *m) == metrics.end()) {
      std::string list;
      for (const std::string& n : metrics) list += (list.empty() ? "" : ", ") + n;
      return refuse(fmt::format("--{} {}: not a metric of this sweep (allowed: {})",
                                m == &o.x ? "x" : "y", *m, list));
    }
  if (t.col("label") < 0 || t.col("status") < 0) return refuse("not a sweep's results store");
  bool mc = false;
  for (const std::string& n : t.names) mc = mc || n.starts_with("mc.");
  if (mc) return montecarlo(o, t, dir);
  return pareto_fronts(o, t, dir);
}

}  // namespace enmpc::app
