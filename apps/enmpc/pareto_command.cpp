#include "pareto_command.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "gnuplot_run.hpp"
#include "sim/figure_style.hpp"
#include "sim/metric_table.hpp"
#include "sim/one_line.hpp"
#include "sim/opp/opp_bound.hpp"
#include "sim/plot_script.hpp"
#include "sim/result_folder.hpp"
#include "sim/sweep_folder.hpp"
#include "sim/sweep_pareto.hpp"
#include "sim/sweep_spec.hpp"
#include "sim/sweep_store.hpp"
#include "sim/table_text.hpp"
#include "sim/writers.hpp"

namespace enmpc::app {
namespace {

namespace fs = std::filesystem;
using sim::Cell;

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
  std::string title;  // the spec's, or the folder's name
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    return -1;
  }
  std::string text(const std::vector<Cell>& row, const std::string& name) const {
    const int i = col(name);
    return i < 0 ? std::string() : sim::cell_text(row[i]);
  }
  // The colour key of a row: its controller type and formulation (sim/figure_style.hpp).
  sim::ControllerKind kind(const std::vector<Cell>& row) const {
    std::string formulation = text(row, "controller.formulation");
    if (formulation == "paper") formulation.clear();  // ENMPC's default
    return {text(row, "controller.type"), formulation};
  }
  // The machine's words and units: those of the machine every row has (the LIM's if mixed).
  sim::MachineAxes machine() const {
    std::string type;
    for (const auto& row : rows) {
      const std::string t = text(row, "machine.type");
      if (!type.empty() && t != type) return sim::machine_axes("lim");
      type = t;
    }
    return sim::machine_axes(type.empty() ? "lim" : type);
  }
};

// The head of a Pareto figure: the spec's title over the figure's own, a grid, and room on
// the right for the last tick's label.
std::string figure_head(const Table& t, const std::string& subtitle) {
  return fmt::format(
      "set datafile separator '\\t'\nset grid\nset rmargin 8\n"
      "set multiplot layout 1,1 title {} noenhanced\nset title {} noenhanced\n",
      sim::gnuplot_string(t.title), sim::gnuplot_string(subtitle));
}

// The axes: the metric columns (between `failure` and `wall_s`) that the metric table says
// are figures to minimise.
std::vector<std::string> metric_names(const Table& t) {
  std::vector<std::string> out;
  const int from = t.col("failure"), to = t.col("wall_s");
  for (int i = from + 1; from >= 0 && i < (to < 0 ? static_cast<int>(t.names.size()) : to); ++i)
    if (const sim::MetricRow* row = sim::find_metric(t.names[i]); row && row->lower_is_better)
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

// Everything pareto writes goes into a fresh folder inside DIR, made by this process (nothing
// planted there can be followed); gnuplot runs in it; each finished file is then renamed into
// DIR (a rename replaces a link, never follows it). The staging folder goes whatever happens,
// so no *.partial figure is ever left.
class Outputs {
 public:
  Outputs(const Outputs&) = delete;
  Outputs& operator=(const Outputs&) = delete;
  explicit Outputs(fs::path dir) : dir_(std::move(dir)) {}
  ~Outputs() {
    std::error_code ignored;
    if (!staging_.empty()) fs::remove_all(staging_, ignored);
  }
  std::string open() { return sim::make_fresh_folder(dir_, ".pareto-staging", staging_); }
  const fs::path& staging() const { return staging_; }
  const fs::path& dir() const { return dir_; }

  void write(const std::string& name, const std::string& text) {
    if (error_.empty()) error_ = sim::write_file_atomically(staging_ / name, text);
    written_.insert(name);
  }
  const std::string& error() const { return error_; }

  // Renames the figures drawn as NAME.partial to NAME, then every written file and figure into
  // DIR; files of this kind (`stale_prefix`*.dat) that an earlier pareto wrote and this one did
  // not are removed, as is an earlier gnuplot.log. "" or why not.
  std::string publish(const std::vector<std::string>& figures, const std::string& stale_prefix) {
    std::set<std::string> names = written_;
    for (const std::string& f : figures) {
      if (::rename((staging_ / (f + ".partial")).c_str(), (staging_ / f).c_str()) != 0)
        return fmt::format("gnuplot did not draw {}", (dir_ / f).string());
      names.insert(f);
    }
    for (const std::string& n : names)
      if (::rename((staging_ / n).c_str(), (dir_ / n).c_str()) != 0)
        return fmt::format("cannot rename {} to {}: {}", (staging_ / n).string(),
                           (dir_ / n).string(), sim::os_reason(errno));
    std::error_code error;
    for (auto it = fs::directory_iterator(dir_, error); !error && it != fs::directory_iterator();
         it.increment(error)) {
      const std::string n = it->path().filename().string();
      if (n.starts_with(stale_prefix) && n.ends_with(".dat") && !names.count(n))
        ::unlink(it->path().c_str());
    }
    ::unlink((dir_ / "gnuplot.log").c_str());
    return {};
  }
  // After a gnuplot failure: its log into DIR.
  void keep_log() { ::rename((staging_ / "gnuplot.log").c_str(), (dir_ / "gnuplot.log").c_str()); }

 private:
  fs::path dir_, staging_;
  std::string error_;
  std::set<std::string> written_;
};

// Runs gnuplot on `script` in the staging folder and publishes the outputs (the data files
// also when gnuplot is missing or fails). The exit code.
int draw(const ParetoOptions& o, Outputs& out, const std::string& script,
         const std::vector<std::string>& figures, const std::string& stale_prefix) {
  if (!out.error().empty()) {
    fmt::print(stderr, "enmpc pareto: error: {}\n", sim::one_line(out.error()));
    return 1;
  }
  const GnuplotRun g = run_gnuplot(out.staging(), script);
  const bool drawn = g.found && g.ok;
  if (std::string e = out.publish(drawn ? figures : std::vector<std::string>{}, stale_prefix);
      !e.empty()) {
    fmt::print(stderr, "enmpc pareto: error: {}\n", sim::one_line(e));
    return 1;
  }
  // No figure of an earlier pareto stays beside these data.
  if (!drawn)
    for (const std::string& f : figures) ::unlink((out.dir() / f).c_str());
  if (!g.found) {
    fmt::print(stderr, "enmpc pareto: gnuplot is not installed: figures skipped\n");
    return 0;
  }
  if (!g.ok) {
    out.keep_log();
    fmt::print(stderr, "enmpc pareto: error: gnuplot failed: {} (see {})\n",
               sim::one_line(g.error_line()), (out.dir() / "gnuplot.log").string());
    return 1;
  }
  if (!o.quiet) {
    std::string list;
    for (const std::string& f : figures)
      list += (list.empty() ? "" : ", ") + (out.dir() / f).string();
    fmt::print("{}\n", list);
  }
  return 0;
}

// A metric name reaches the gnuplot script as an axis label: letters, digits, _ and . only
// (checked by a loop: no regular expression, whose recursion grows with the text).
bool is_metric_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
  });
}

std::string terminal_lines(const std::string& stem, const std::string& plots) {
  return fmt::format(
      "{}set output '{}.png.partial'\n{}{}set output '{}.svg.partial'\n{}set output\n",
      sim::terminal_line("png", 1100, 750), stem, plots, sim::terminal_line("svg", 1100, 750), stem,
      plots);
}

struct MetricPointRow {
  double x, y;
};

// The physical floor drawn beside a harmonic-current figure (docs/DRIVE_QUALITY.md): with the
// device switching frequency on x and the harmonic current (or its TDD) on y, the optimal
// pulse pattern's and ideal SVPWM's harmonic current at the sweep's operating point, over the
// figure's range of f_sw. Each point's own bound I_h / harmonic_current_vs_opp =
// K sigma_OPP(m, N) gives K = (Vdc/2)(4/pi) / (sqrt 2 omega1 L_sigma) (sim/opp/opp_bound.hpp);
// the curves take the median K, m and f1 of the points, and y's unit from the median of
// y / harmonic_current. Empty when the sweep lacks those figures.
struct ReferenceCurves {
  std::string opp, svpwm;  // "x\ty" rows
  double m = 0, f1 = 0;    // the operating point drawn [-], [Hz]
};

ReferenceCurves reference_curves(const ParetoOptions& o, const Table& t, double x_min,
                                 double x_max) {
  ReferenceCurves c;
  const bool harmonic_y = o.y == "harmonic_current" || o.y == "current_tdd";
  const bool switching_x = o.x == "steady_switching_hz" || o.x == "device_switching_hz";
  const int mi = t.col("modulation_index"), ni = t.col("pulse_number"),
            fi = t.col("fundamental_frequency"), hi = t.col("harmonic_current"),
            ri = t.col("harmonic_current_vs_opp"), yi = t.col(o.y), si = t.col("status");
  if (!harmonic_y || !switching_x || mi < 0 || ni < 0 || fi < 0 || hi < 0 || ri < 0 ||
      !(x_min > 0) || !(x_max > x_min))
    return c;
  std::vector<double> ks, ms, f1s, scales;
  for (const auto& row : t.rows) {
    if (sim::cell_text(row[si]) != "ok") continue;
    const auto m = number(row[mi]), n = number(row[ni]), f1 = number(row[fi]), h = number(row[hi]),
               r = number(row[ri]), y = number(row[yi]);
    if (!m || !n || !f1 || !h || !r || !y) continue;
    const double sigma = sim::opp::opp_harmonic_flux(*m, *n);
    if (!std::isfinite(sigma) || !(sigma > 0) || !(*r > 0) || !std::isfinite(*h) || !(*h > 0))
      continue;
    ks.push_back(*h / *r / sigma);
    ms.push_back(*m);
    f1s.push_back(*f1);
    scales.push_back(*y / *h);
  }
  if (ks.empty()) return c;
  const double k = sim::percentile(ks, 0.5), scale = sim::percentile(scales, 0.5);
  c.m = sim::percentile(ms, 0.5);
  c.f1 = sim::percentile(f1s, 0.5);
  c.opp = c.svpwm = "x\ty\n";
  constexpr int kSamples = 80;
  for (int i = 0; i <= kSamples; ++i) {
    const double f = x_min * std::pow(x_max / x_min, static_cast<double>(i) / kSamples);
    const double n = f / c.f1;
    if (const double s = sim::opp::opp_harmonic_flux(c.m, n); std::isfinite(s))
      c.opp += fmt::format("{}\t{}\n", f, scale * k * s);
    if (const double s = sim::opp::svpwm_harmonic_flux(c.m, n); std::isfinite(s))
      c.svpwm += fmt::format("{}\t{}\n", f, scale * k * s);
  }
  return c;
}

int pareto_fronts(const ParetoOptions& o, const Table& t, Outputs& out) {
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
  // Log axes when nothing is negative and something can be drawn on them; points at zero (a run
  // that never switched) stay in pareto.csv but cannot be drawn there.
  bool positive = false;
  for (const Family& f : families)
    for (const sim::MetricPoint& p : f.points) positive = positive || (p.x > 0 && p.y > 0);
  const bool log = nonnegative && positive;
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
    return refuse(
        fmt::format("{}: no point ran ok with finite {} and {}", out.dir().string(), o.x, o.y));

  std::vector<std::string> setting_columns = {"controller.type"};
  for (const std::string& n : t.names)
    if (n.starts_with("axis.")) setting_columns.push_back(n);
  std::string csv = "family,id,";
  csv += sim::csv_text(o.x) + "," + sim::csv_text(o.y);
  for (const std::string& n : setting_columns) {
    csv += ',';
    csv += sim::csv_text(n);
  }
  csv += "\r\n";
  const sim::MachineAxes machine = t.machine();
  const std::string x_label = sim::metric_axis_label(o.x, machine),
                    y_label = sim::metric_axis_label(o.y, machine);
  std::string plots = figure_head(t, fmt::format("Pareto front of each controller: {} against {}",
                                                 sim::metric_title(o.y, machine),
                                                 sim::metric_title(o.x, machine))) +
                      fmt::format(
                          "set key outside bottom center horizontal\nset xlabel {} noenhanced\n"
                          "set ylabel {} noenhanced\n{}",
                          sim::gnuplot_string(x_label), sim::gnuplot_string(y_label),
                          log ? "set logscale xy\n" : "");
  std::string plot_cmd =
      "plot 'pareto_all.dat' using 1:2 with points pt 7 ps 0.5 lc rgb '#c8c8c8' "
      "title 'all points'";
  // Each family's colour is its controller's (sim/figure_style.hpp), whatever their order.
  std::vector<sim::ControllerKind> kinds;
  for (const Family& f : families) kinds.push_back(t.kind(t.rows[f.rows.front()]));
  const std::vector<int> repeats = sim::kind_repeats(kinds);
  for (std::size_t f = 0; f < families.size(); ++f) {
    const std::vector<std::size_t> front = sim::pareto_front(families[f].points);
    std::string data = data_field(families[f].label) + "\t-\n";
    for (std::size_t k : front) {
      const auto& row = t.rows[families[f].rows[k]];
      if (drawable(families[f].points[k].x, families[f].points[k].y))
        data += fmt::format("{}\t{}\n", families[f].points[k].x, families[f].points[k].y);
      csv += sim::csv_text(families[f].label) + "," + sim::cell_text(row[0]) + "," +
             fmt::format("{},{}", families[f].points[k].x, families[f].points[k].y);
      for (const std::string& n : setting_columns) {
        csv += ',';
        const int c = t.col(n);
        if (c >= 0) csv += sim::cell_field(row[c]);
      }
      csv += "\r\n";
    }
    out.write(fmt::format("pareto_front_{}.dat", f), data);
    // The family's name is the column header of its data file: data, never script text.
    plot_cmd += fmt::format(
        ", 'pareto_front_{}.dat' using 1:2 with linespoints {} pt 7 ps 0.8 "
        "title columnheader(1) noenhanced",
        f, sim::series_style(kinds[f], repeats[f], sim::kFrontWidth));
  }
  double x_min = 0, x_max = 0;
  for (const Family& f : families)
    for (const sim::MetricPoint& p : f.points)
      if (drawable(p.x, p.y) && p.x > 0) {
        x_min = x_min > 0 ? std::min(x_min, p.x) : p.x;
        x_max = std::max(x_max, p.x);
      }
  const ReferenceCurves curves = reference_curves(o, t, x_min, x_max);
  if (!curves.opp.empty()) {
    out.write("pareto_opp.dat", curves.opp);
    out.write("pareto_svpwm.dat", curves.svpwm);
    plot_cmd += fmt::format(
        ", 'pareto_opp.dat' using 1:2 with lines lw 2 dt 1 lc rgb 'black' "
        "title 'optimal pulse pattern (floor), m = {0:.3f}, f1 = {1:.1f} Hz'"
        ", 'pareto_svpwm.dat' using 1:2 with lines lw 2 dt 2 lc rgb 'black' "
        "title 'ideal SVPWM, m = {0:.3f}, f1 = {1:.1f} Hz'",
        curves.m, curves.f1);
  }
  if (ops > 0)
    plot_cmd +=
        ", 'pareto_op.dat' using 1:2 with points pt 3 ps 3 lw 2 lc rgb 'black' "
        "title \"paper's operating point (ENMPC defaults)\"";
  out.write("pareto.csv", csv);
  out.write("pareto_all.dat", all);
  out.write("pareto_op.dat", op);
  out.write("pareto.gp", terminal_lines("pareto", plots + plot_cmd + "\nunset multiplot\n"));
  if (!o.quiet) {
    // Labels come from the store: no control character of theirs reaches the terminal.
    for (const Family& f : families)
      fmt::print("{}: {} points, {} on the front\n", sim::one_line(f.label), f.points.size(),
                 sim::pareto_front(f.points).size());
    if (hidden > 0)
      fmt::print("{} points with a zero {} or {} are in pareto.csv but not on the log axes\n",
                 hidden, o.x, o.y);
    if (nonnegative && !log) fmt::print("every point has a zero {} or {}: linear axes\n", o.x, o.y);
    if (ops == 0) fmt::print("the paper's operating point (ENMPC defaults) is not in this sweep\n");
    fmt::print("{}\n", (out.dir() / "pareto.csv").string());
  }
  return draw(o, out, "pareto.gp", {"pareto.png", "pareto.svg"}, "pareto_front_");
}

// Monte-Carlo sweeps: distributions over the perturbed plants.
int montecarlo(const ParetoOptions& o, const Table& t, Outputs& out) {
  // The metric table's Monte-Carlo rows, in their rank.
  std::vector<const sim::MetricRow*> wanted;
  for (const sim::MetricRow& row : sim::metric_table())
    if (row.montecarlo_rank > 0) wanted.push_back(&row);
  std::sort(wanted.begin(), wanted.end(), [](const sim::MetricRow* a, const sim::MetricRow* b) {
    return a->montecarlo_rank < b->montecarlo_rank;
  });
  const int status = t.col("status"), label = t.col("label");
  std::map<std::string, long> states;
  for (const auto& row : t.rows) states[sim::cell_text(row[status])]++;
  if (states["ok"] == 0) return refuse(fmt::format("{}: no point ran ok", out.dir().string()));
  std::vector<std::string> labels;
  for (const auto& row : t.rows)
    if (std::find(labels.begin(), labels.end(), sim::cell_text(row[label])) == labels.end())
      labels.push_back(sim::cell_text(row[label]));
  std::string csv = "family,metric,n,p5,p50,p95,max\r\n";
  std::string md = fmt::format(
      "| controller | metric | n | p5 | p50 | p95 | max |\n|---|---|---|---|---|---|---|\n");
  const sim::MachineAxes machine = t.machine();
  // Each family's colour is its controller's (sim/figure_style.hpp); the legend below each
  // panel, never over its bars.
  std::vector<sim::ControllerKind> kinds;
  for (const std::string& l : labels)
    for (const auto& row : t.rows)
      if (sim::cell_text(row[label]) == l) {
        kinds.push_back(t.kind(row));
        break;
      }
  const std::vector<int> repeats = sim::kind_repeats(kinds);
  std::string plots =
      "set datafile separator '\\t'\nset grid\nset rmargin 6\nset key outside below horizontal\n" +
      fmt::format("set multiplot layout 2,2 title {} noenhanced\n",
                  sim::gnuplot_string(t.title + ": distributions over the plants"));
  int panel = 0;
  for (const sim::MetricRow* row : wanted) {
    const std::string metric(row->key);
    const int m = t.col(metric);
    if (m < 0) continue;
    for (std::size_t l = 0; l < labels.size(); ++l) {
      std::vector<double> v;
      for (const auto& point : t.rows)
        if (sim::cell_text(point[status]) == "ok" && sim::cell_text(point[label]) == labels[l])
          if (auto x = number(point[m]); x && std::isfinite(*x)) v.push_back(*x);
      // Only the values there are: a time that never came (null) is no percentile's input.
      const auto p = [&](double q, const char* none) {
        return v.empty() ? std::string(none) : fmt::format("{:.6g}", sim::percentile(v, q));
      };
      csv += fmt::format("{},{},{},{},{},{},{}\r\n", sim::csv_text(labels[l]), metric, v.size(),
                         p(0.05, ""), p(0.5, ""), p(0.95, ""), p(1.0, ""));
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", sim::markdown_cell(labels[l]),
                        metric, v.size(), p(0.05, "–"), p(0.5, "–"), p(0.95, "–"), p(1.0, "–"));
      if (panel < 4 && row->montecarlo_histogram) {
        const sim::Histogram h = sim::histogram(v, 30);
        std::string data = data_field(labels[l]) + "\t-\n";
        for (std::size_t b = 0; b < h.counts.size(); ++b)
          data += fmt::format("{}\t{}\n", h.low + (static_cast<double>(b) + 0.5) * h.width,
                              h.counts[b]);
        out.write(fmt::format("mc_{}_{}.dat", metric, l), data);
      }
    }
    if (panel < 4 && row->montecarlo_histogram) {
      plots += fmt::format(
          "set title {} noenhanced\nset xlabel {} noenhanced\nset ylabel 'plants'\nplot ",
          sim::gnuplot_string(sim::metric_title(metric, machine)),
          sim::gnuplot_string(sim::metric_axis_label(metric, machine)));
      for (std::size_t l = 0; l < labels.size(); ++l)
        plots +=
            fmt::format("{}'mc_{}_{}.dat' using 1:2 with boxes {} title columnheader(1) noenhanced",
                        l ? ", " : "", metric, l, sim::box_style(kinds[l], repeats[l]));
      plots += "\n";
      ++panel;
    }
  }
  plots += "unset multiplot\n";
  std::string counts;
  for (const auto& [s, n] : states)
    counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n, s);
  md = fmt::format("Points: {} ({}).\n\n", t.rows.size(), counts) + md;
  out.write("montecarlo.csv", csv);
  out.write("montecarlo.md", md);
  out.write("montecarlo.gp", terminal_lines("montecarlo", plots));
  if (!o.quiet) fmt::print("{}{}\n", md, (out.dir() / "montecarlo.md").string());
  return draw(o, out, "montecarlo.gp", {"montecarlo.png", "montecarlo.svg"}, "mc_");
}

}  // namespace

void add_pareto_options(CLI::App& command, ParetoOptions& o) {
  command.add_option("dir", o.dir, "Folder of a sweep (holds results.sqlite)")->required();
  command.add_option("--x", o.x, "Metric on the x axis (minimised)")->capture_default_str();
  command.add_option("--y", o.y, "Metric on the y axis (minimised)")->capture_default_str();
  command.add_flag("--quiet", o.quiet, "Print nothing but errors");
}

int pareto_command(const ParetoOptions& o) {
  for (const std::string* m : {&o.x, &o.y})
    if (!is_metric_name(*m))
      return refuse(fmt::format("--{}: a metric name is letters, digits, _ and . only",
                                m == &o.x ? "x" : "y"));
  // The folder is held like a sweep holds it: not beside a running sweep.
  sim::SweepFolder folder;
  if (std::string e = folder.open(o.dir, o.dir, sim::SweepFolder::Use::kRead); !e.empty())
    return refuse(e);
  folder.remove_leftovers();
  std::string error;
  std::unique_ptr<sim::SweepStore> store = sim::SweepStore::open_read(folder.store(), error);
  if (!store) return refuse(error);
  Table t{store->column_names(), {}, fs::path(o.dir).lexically_normal().filename().string()};
  if (t.title.empty()) t.title = o.dir;
  {
    // The figures' title: the spec's (its scenario file, if it names one, need not be found).
    sim::SweepSpec spec;
    std::string ignored;
    if (sim::parse_sweep_spec(store->spec_text(), "results.sqlite", spec, ignored,
                              sim::kMaxSweep) &&
        !spec.title.empty())
      t.title = spec.title;
  }
  if (!store->rows(t.rows, error)) return refuse(error);
  store.reset();
  const std::vector<std::string> metrics = metric_names(t);
  for (const std::string* m : {&o.x, &o.y})
    if (std::find(metrics.begin(), metrics.end(), *m) == metrics.end()) {
      std::string list;
      for (const std::string& n : metrics) list += (list.empty() ? "" : ", ") + n;
      return refuse(fmt::format("--{} {}: not a metric of this sweep (allowed: {})",
                                m == &o.x ? "x" : "y", *m, list));
    }
  // Written nowhere but in a fresh folder of ours inside the sweep's (refused here, before
  // anything, if the folder cannot be written).
  Outputs out(folder.path());
  if (std::string e = out.open(); !e.empty()) return refuse(fmt::format("{}: {}", o.dir, e));
  bool mc = false;
  for (const std::string& n : t.names) mc = mc || n.starts_with("mc.");
  if (mc) return montecarlo(o, t, out);
  return pareto_fronts(o, t, out);
}

}  // namespace enmpc::app
