#include "reproduce_command.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "messages.hpp"
#include "reproduction.hpp"
#include "sim/simulation.hpp"
#include "sim/writers.hpp"

namespace enmpc::app {
namespace {

namespace fs = std::filesystem;

// The paper's experiments, in the order of its figures.
const char* const kPaperScenarios[] = {"fig3_high_speed",       "fig4_low_speed",
                                       "fig5_rs_plus50",        "fig5_rs_minus50",
                                       "fig6_switching_weight", "fig7_constraints"};

sim::Scenario experiment(double speed) {
  sim::Scenario s;
  s.controller.objective = PaperObjective<double>{};  // the paper's objective (13)
  set_default_schedule(s.controller);
  // The baselines as the paper-era tuning had them (docs/REPRODUCTION.md); the tuned defaults
  // are compared in docs/TRADEOFF.md.
  s.dtc.speed_kp = 700;
  s.dtc.speed_ki = 50000;
  s.dtc.force_limit = DtcForceLimit::kReference;  // F* <= force_max, as then (docs/baselines.md)
  s.foc.speed_kp = 1076;
  s.foc.speed_ki = 111200;
  s.reference = sim::ramp_then_hold(speed, 0.2);
  return s;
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
    s.controller.P.fill(value);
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
    nu2.controller.control_horizon = 2;
    set_default_schedule(nu2.controller);
    variants.push_back(probe(at + ", Nu = 2", nu2, q));
    sim::Scenario single_rate = experiment(speed);
    single_rate.controller.step_multiples = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
    single_rate.controller.prediction_steps = 10;
    variants.push_back(probe(at + ", one model: 10 steps of Ts", single_rate, q));
    sim::Scenario load = experiment(speed);
    load.controller.load_knowledge = LoadKnowledge::kMeasured;
    variants.push_back(probe(at + ", predictor knows F_L", load, q));
    sim::Scenario true_flux = experiment(speed);
    true_flux.flux_source = sim::FluxSource::kTrue;
    variants.push_back(probe(at + ", true flux", true_flux, q));
    sim::Scenario delay = experiment(speed);
    delay.controller.computation_delay = 1;
    variants.push_back(probe(at + ", one-period computation delay", delay, q));
  }
  auto& dtc = r.probes["dtc"];
  for (double speed : {2.0, 0.1})
    for (double period : {100e-6, 50e-6, 25e-6, 10e-6})
      for (bool narrow : {false, true}) {
        sim::Scenario s = experiment(speed);
        s.controller_kind = sim::ControllerKind::kDtc;
        s.dtc.Ts = period;
        if (narrow) {
          s.dtc.force_band = 20;
          s.dtc.flux_band = 0.002;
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
      s.controller_kind = sim::ControllerKind::kFoc;
      s.foc.carrier_frequency = carrier;
      foc.push_back(probe(fmt::format("{:g} m/s, carrier {:g} kHz", speed, carrier / 1000), s, q));
    }
  auto& crossover = r.probes["crossover"];
  for (double scale : {0.5, 1.5})
    for (double wc : {300.0, 1000.0, 3000.0, 10000.0}) {
      sim::Scenario s = experiment(0.1);
      s.plant.Rs *= scale;
      s.flux_estimator = sim::FluxEstimatorKind::kCurrentModelBlend;
      s.flux_crossover = wc;
      crossover.push_back(
          probe(fmt::format("Rs {:+.0f} %, crossover {:g} rad/s", 100 * (scale - 1), wc), s, q));
    }
  for (double wc : {300.0, 3000.0}) {
    sim::Scenario s = experiment(2.0);
    s.flux_estimator = sim::FluxEstimatorKind::kCurrentModelBlend;
    s.flux_crossover = wc;
    crossover.push_back(probe(fmt::format("2 m/s, nominal Rs, crossover {:g} rad/s", wc), s, q));
  }
  auto& lockout = r.probes["lockout"];
  sim::Scenario tight = experiment(2.0);
  tight.controller.current_max = 38;
  lockout.push_back(probe("current limit 38 A", tight, q));
  sim::Scenario high = experiment(2.0);
  high.vdc = 550;
  lockout.push_back(probe("Vdc = 550 V", high, q));
}

}  // namespace

void add_reproduce_options(CLI::App& cmd, ReproduceOptions& o) {
  cmd.add_option("--scenarios", o.scenarios, "Folder of the paper's scenario files")
      ->capture_default_str();
  cmd.add_option("--docs", o.docs, "Folder for REPRODUCTION.md and figures/")
      ->capture_default_str();
  cmd.add_option("--out", o.out, "Folder for the traces and summaries of every run")
      ->capture_default_str();
  cmd.add_flag("--quick", o.quick,
               "Shorten every run to 50 ms (checks the command, not the paper's figures)");
}

int reproduce_command(const ReproduceOptions& o) {
  Reproduction r;
  r.quick = o.quick;
  // Read every file first: a bad one stops the command before anything is written.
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
  if (!gnuplot_available()) {
    print_error(
        "reproduce draws figures with gnuplot, which is not on PATH (Debian package "
        "gnuplot-nox)");
    return 2;
  }
  const fs::path docs = o.docs, out = o.out;
  bool figures_failed = false;
  for (const auto& [name, file] : r.files) {
    fmt::print("running {} ({} controllers)\n", name, file.runs.size());
    // Two output sets a scenario: its runs under --out, its figures under --docs/figures;
    // each is swapped in whole (sim/output_set.hpp).
    sim::OutputSet runs, figures;
    if (std::string e = runs.open(out / name, "--out " + o.out); !e.empty()) {
      print_error(e);
      return 2;
    }
    if (std::string e = figures.open(docs / "figures" / name, "--docs " + o.docs); !e.empty()) {
      print_error(e);
      return 2;
    }
    FileOutcome outcome = run_file(file, runs, true);
    if (!outcome.error.empty()) {
      print_error(outcome.error);
      return 1;
    }
    const PlotOutcome plots = make_plots(runs.staging(), file.title, outcome.plot_runs());
    if (plots.ok) {
      std::error_code copied;
      for (const std::string& figure : sim::plot_files()) {
        fs::copy_file(runs.staging() / "figures" / figure, figures.staging() / figure, copied);
        if (copied) break;
      }
      if (copied) {
        print_error(fmt::format("cannot copy the figures of {} into {}: {}", name,
                                figures.folder().string(), copied.message()));
        return 1;
      }
    } else {
      // The old figures go too (an empty set): none may stand beside new results.
      print_error(fmt::format("{}: figures not drawn: {}", name, plots.message));
      figures_failed = true;
    }
    for (sim::OutputSet* set : {&runs, &figures})
      if (std::string e = set->commit(); !e.empty()) {
        print_error(e);
        return 1;
      }
    r.plotted[name] = plots.ok;
    r.outcomes[name] = std::move(outcome);
  }
  fmt::print("running the measurements behind the differences\n");
  run_probes(r);
  const fs::path report = docs / "REPRODUCTION.md";
  std::error_code made;
  fs::create_directories(docs, made);
  if (std::string e = sim::write_file_atomically(report, reproduction_report(r)); !e.empty()) {
    print_error(e);
    return 1;
  }
  fmt::print("Report: {} (figures in {}, runs in {})\n", report.string(),
             (docs / "figures").string(), out.string());
  return figures_failed ? 1 : 0;
}

}  // namespace enmpc::app
