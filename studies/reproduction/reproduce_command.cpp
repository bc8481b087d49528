#include "reproduce_command.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "plots.hpp"
#include "reproduction.hpp"
#include "sim/one_line.hpp"
#include "sim/simulation.hpp"
#include "sim/writers.hpp"

namespace enmpc::study {
namespace {

namespace fs = std::filesystem;

// The paper's experiments, in the order of its figures.
const char* const kPaperScenarios[] = {"fig3_high_speed",       "fig4_low_speed",
                                       "fig5_rs_plus50",        "fig5_rs_minus50",
                                       "fig6_switching_weight", "fig7_constraints"};

// The switching rates the paper prints (Section V), drawn on the switching figure of the
// scenario beside the run they belong to: Fig. 3's ENMPC 1542/s and DTC 51014/s, Fig. 4's
// ENMPC 1890/s, Fig. 6's Pj = 10000 919/s (and Pj = 1, the Fig. 3 run). The paper does not
// say which sampling period its DTC had: its rate is drawn in the colour of our DTC 100 us.
sim::PlotNotes paper_notes(const std::string& scenario) {
  const auto rate = [](const char* label, const char* who, double value) {
    return sim::PaperRate{label, fmt::format("paper, {}: {:g} /s", who, value), value};
  };
  sim::PlotNotes notes;
  if (scenario == "fig3_high_speed")
    notes.paper_rates = {rate("ENMPC", "ENMPC", 1542), rate("DTC 100 us", "DTC", 51014)};
  else if (scenario == "fig4_low_speed")
    notes.paper_rates = {rate("ENMPC", "ENMPC", 1890)};
  else if (scenario == "fig6_switching_weight")
    notes.paper_rates = {rate("ENMPC Pj=1", "Pj = 1", 1542),
                         rate("ENMPC Pj=10000", "Pj = 10000", 919)};
  return notes;
}

sim::Scenario experiment(double speed) {
  sim::Scenario s;
  s.controller.set("formulation", "paper");  // the paper's objective (13)
  s.reference = sim::ramp_then_hold(speed, 0.2);
  return s;
}

// The baselines as the paper-era tuning had them (README.md here); the tuned defaults are
// compared in studies/tradeoff/README.md.
sim::PluginSettings dtc_of_then() {
  sim::PluginSettings dtc{"dtc", {}};
  dtc.set("speed_kp", 700.0);
  dtc.set("speed_ki", 50000.0);
  dtc.set("force_limit", "reference");  // F* <= force_max, as then (studies/baselines)
  return dtc;
}
sim::PluginSettings foc_of_then() {
  sim::PluginSettings foc{"foc", {}};
  foc.set("speed_kp", 1076.0);
  foc.set("speed_ki", 111200.0);
  return foc;
}

Probe probe(std::string label, sim::Scenario s, bool quick) {
  if (quick) s.duration = 0.05;
  const sim::SimulationResult r = sim::simulate(s);
  return {std::move(label), s, sim::compute_metrics(s, r), r.failed};
}

// The extra runs behind each explanation in the report.
void run_probes(Reproduction& r) {
  const bool q = r.quick;
  auto& pj = r.probes["pj"];
  for (double value : {1.0, 1e2, 1e3, 1e4, 3e4, 1e5, 1e6}) {
    sim::Scenario s = experiment(2.0);
    s.controller.set("pj", value);
    pj.push_back(probe(fmt::format("Pj = {:g}", value), s, q));
  }
  auto& vdc = r.probes["vdc"];
  for (double speed : {2.0, 0.1})
    for (double value : {250.0, 300.0, 400.0, 500.0, 550.0}) {
      sim::Scenario s = experiment(speed);
      s.vdc = value;
      vdc.push_back(probe(fmt::format("{:g} m/s, Vdc = {:g} V", speed, value), s, q));
    }
  auto& variants = r.probes["variants"];
  for (double speed : {2.0, 0.1}) {
    const std::string at = fmt::format("{:g} m/s", speed);
    variants.push_back(probe(at + ", paper's settings (Nu = 1)", experiment(speed), q));
    sim::Scenario nu2 = experiment(speed);
    nu2.controller.set("nu", 2.0);
    variants.push_back(probe(at + ", Nu = 2", nu2, q));
    sim::Scenario single_rate = experiment(speed);
    single_rate.controller.set("schedule", std::vector<double>(10, 1.0));
    variants.push_back(probe(at + ", one model: 10 steps of Ts", single_rate, q));
    sim::Scenario load = experiment(speed);
    load.controller.set("load_knowledge", "measured");
    variants.push_back(probe(at + ", predictor knows F_L", load, q));
    sim::Scenario true_flux = experiment(speed);
    true_flux.controller.set("flux_source", "true");
    variants.push_back(probe(at + ", true flux", true_flux, q));
    sim::Scenario delay = experiment(speed);
    delay.controller.set("delay", 1.0);
    variants.push_back(probe(at + ", one-period computation delay", delay, q));
  }
  auto& dtc = r.probes["dtc"];
  for (double speed : {2.0, 0.1})
    for (double period : {100e-6, 50e-6, 25e-6, 10e-6})
      for (bool narrow : {false, true}) {
        sim::Scenario s = experiment(speed);
        s.controller = dtc_of_then();
        s.controller.set("period", period);
        if (narrow) {
          s.controller.set("force_band", 20.0);
          s.controller.set("flux_band", 0.002);
        }
        s.settle_band = 0.02;  // DTC's ripple never fits the 3 mm/s band (see report)
        dtc.push_back(probe(fmt::format("{:g} m/s, Ts = {:g} us, {} bands", speed, period * 1e6,
                                        narrow ? "20 N / 0.002 Wb" : "150 N / 0.01 Wb"),
                            s, q));
      }
  auto& foc = r.probes["foc"];
  for (double speed : {2.0, 0.1})
    for (double carrier : {2000.0, 5000.0, 10000.0}) {
      sim::Scenario s = experiment(speed);
      s.controller = sim::PluginSettings{"foc", {}};  // the product's tuned speed loop
      s.controller.set("carrier_frequency", carrier);
      foc.push_back(probe(fmt::format("{:g} m/s, carrier {:g} kHz", speed, carrier / 1000), s, q));
    }
  // The speed loop the comparisons once used, for the difference the tuning makes.
  sim::Scenario foc_then = experiment(2.0);
  foc_then.controller = foc_of_then();
  foc_then.controller.set("carrier_frequency", 5000.0);
  foc.push_back(probe("2 m/s, carrier 5 kHz, Kp = 1076, Ki = 111,200", foc_then, q));
  auto& crossover = r.probes["crossover"];
  for (double scale : {0.5, 1.5})
    for (double wc : {300.0, 1000.0, 3000.0, 10000.0}) {
      sim::Scenario s = experiment(0.1);
      s.plant.set("rs_scale", scale);
      s.controller.set("flux_estimator", "current-model-blend");
      s.controller.set("flux_crossover", wc);
      crossover.push_back(
          probe(fmt::format("Rs {:+.0f} %, crossover {:g} rad/s", 100 * (scale - 1), wc), s, q));
    }
  for (double wc : {300.0, 3000.0}) {
    sim::Scenario s = experiment(2.0);
    s.controller.set("flux_estimator", "current-model-blend");
    s.controller.set("flux_crossover", wc);
    crossover.push_back(probe(fmt::format("2 m/s, nominal Rs, crossover {:g} rad/s", wc), s, q));
  }
  auto& lockout = r.probes["lockout"];
  sim::Scenario tight = experiment(2.0);
  tight.limits.current_max = 38;
  lockout.push_back(probe("current limit 38 A", tight, q));
  sim::Scenario high = experiment(2.0);
  high.vdc = 550;
  lockout.push_back(probe("Vdc = 550 V", high, q));
}

}  // namespace

void print_error(const std::string& text) {
  fmt::print(stderr, "enmpc-reproduce: error: {}\n", sim::one_line(text));
}

void add_reproduce_options(CLI::App& cmd, ReproduceOptions& o) {
  cmd.add_option("--scenarios", o.scenarios, "Folder of the paper's scenario files")
      ->capture_default_str();
  cmd.add_option("--template", o.page_template,
                 "The page's Markdown text, its numbers as {name} fields (fmt syntax)")
      ->capture_default_str();
  cmd.add_option("--out", o.out,
                 "Folder for runs/<scenario>/ (traces, summaries) and page/ (README.md, figures/)")
      ->capture_default_str();
  cmd.add_option("--study", o.study,
                 "Also copy the page and its figures into this folder: --study "
                 "studies/reproduction regenerates the committed study (only if every figure "
                 "was drawn)");
  cmd.add_flag("--quick", o.quick,
               "Shorten every run to 50 ms (checks the tool, not the paper's figures)");
}

namespace {

// "" or why `path` cannot be read whole into `text`.
std::string read_file(const fs::path& path, std::string& text) {
  std::error_code status;
  if (!fs::is_regular_file(path, status))
    return fmt::format("cannot read {}: {}", path.string(),
                       fs::exists(path, status) ? "not a file" : "no such file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in || in.bad()) return fmt::format("cannot read {}", path.string());
  text = bytes.str();
  return {};
}

// The page set's files (its manifest apart) over their namesakes in `study`, each replaced by
// one rename; the rest of the study folder (the tool's own sources) is left alone.
std::string copy_page(const fs::path& page, const fs::path& study) {
  std::error_code walked;
  for (fs::recursive_directory_iterator it(page, walked), end; !walked && it != end;
       it.increment(walked)) {
    const fs::path relative = fs::relative(it->path(), page);
    if (!it->is_regular_file() || relative == sim::kManifestName) continue;
    std::error_code made;
    fs::create_directories((study / relative).parent_path(), made);
    if (made)
      return fmt::format("cannot create {}: {}", (study / relative).parent_path().string(),
                         made.message());
    std::string bytes;
    if (std::string e = read_file(it->path(), bytes); !e.empty()) return e;
    if (std::string e = sim::write_file_atomically(study / relative, bytes); !e.empty()) return e;
  }
  return walked ? fmt::format("cannot list {}: {}", page.string(), walked.message())
                : std::string();
}

}  // namespace

int reproduce_command(const ReproduceOptions& o) {
  Reproduction r;
  r.quick = o.quick;
  // Read every input first: a bad one stops the tool before anything is written.
  for (const char* name : kPaperScenarios) {
    sim::ScenarioFile file;
    std::string error;
    if (!sim::load_scenario_file(fs::path(o.scenarios) / (std::string(name) + ".toml"), file,
                                 error)) {
      print_error(error);
      return 2;
    }
    if (o.quick)
      for (sim::Scenario& run : file.runs) run.duration = 0.05;
    r.files[name] = file;
  }
  std::string page_template;
  if (std::string e = read_file(o.page_template, page_template); !e.empty()) {
    print_error(
        fmt::format("--template: {} (run from the repository root, or give the path of "
                    "studies/reproduction/README.template.md)",
                    e));
    return 2;
  }
  if (!o.study.empty() && !fs::is_directory(o.study)) {
    print_error(
        fmt::format("--study {}: not a folder (the committed study is "
                    "studies/reproduction, from the repository root)",
                    o.study));
    return 2;
  }
  if (!app::gnuplot_available()) {
    print_error(
        "enmpc-reproduce draws figures with gnuplot, which is not on PATH (Debian package "
        "gnuplot-nox)");
    return 2;
  }
  // Output sets (sim/output_set.hpp), each swapped in whole: one per scenario for its runs,
  // and the page with every figure. All of them, and their lock files, are under --out.
  const fs::path out = o.out;
  sim::OutputSet page;
  if (std::string e = page.open(out / "page", "--out " + o.out); !e.empty()) {
    print_error(e);
    return 2;
  }
  bool figures_failed = false;
  for (const auto& [name, file] : r.files) {
    fmt::print("running {} ({} controllers)\n", name, file.runs.size());
    sim::OutputSet runs;
    if (std::string e = runs.open(out / "runs" / name, "--out " + o.out); !e.empty()) {
      print_error(e);
      return 2;
    }
    app::FileOutcome outcome = app::run_file(file, runs, true);
    if (!outcome.error.empty()) {
      print_error(outcome.error);
      return 1;
    }
    const app::PlotOutcome plots =
        app::make_plots(runs.staging(), file.title, outcome.plot_runs(), paper_notes(name));
    if (plots.ok) {
      const fs::path figures = page.staging() / "figures" / name;
      std::error_code copied;
      fs::create_directories(figures, copied);
      for (const std::string& figure : sim::plot_files()) {
        if (copied) break;
        fs::copy_file(runs.staging() / "figures" / figure, figures / figure, copied);
      }
      if (copied) {
        print_error(fmt::format("cannot copy the figures of {} into {}: {}", name, figures.string(),
                                copied.message()));
        return 1;
      }
    } else {
      // The page then holds no figures of this scenario: none may stand beside new results.
      print_error(fmt::format("{}: figures not drawn: {}", name, plots.message));
      figures_failed = true;
    }
    if (std::string e = runs.commit(); !e.empty()) {
      print_error(e);
      return 1;
    }
    r.plotted[name] = plots.ok;
    r.outcomes[name] = std::move(outcome);
  }
  fmt::print("running the measurements behind the differences\n");
  run_probes(r);
  std::string error;
  const std::string text = reproduction_page(r, page_template, error);
  if (!error.empty()) {
    print_error(fmt::format("--template {}: {}", o.page_template, error));
    return 2;
  }
  if (std::string e = sim::write_file_atomically(page.staging() / "README.md", text); !e.empty()) {
    print_error(e);
    return 1;
  }
  if (std::string e = page.commit(); !e.empty()) {
    print_error(e);
    return 1;
  }
  fmt::print("Page: {} (figures in {}, runs in {})\n", (out / "page" / "README.md").string(),
             (out / "page" / "figures").string(), (out / "runs").string());
  if (o.study.empty()) return figures_failed ? 1 : 0;
  if (figures_failed) {
    print_error(fmt::format("figures not drawn: --study {} is left as it was", o.study));
    return 1;
  }
  if (std::string e = copy_page(out / "page", o.study); !e.empty()) {
    print_error(e);
    return 1;
  }
  fmt::print("Study page: {}\n", (fs::path(o.study) / "README.md").string());
  return 0;
}

}  // namespace enmpc::study
