#include "run_command.hpp"

#include <filesystem>
#include <system_error>

#include <fmt/format.h>

#include "plots.hpp"
#include "scenario_runner.hpp"
#include "sim/comparison.hpp"
#include "sim/metrics.hpp"
#include "sim/one_line.hpp"
#include "sim/simulation.hpp"
#include "sim/writers.hpp"

namespace enmpc::app {
namespace {

namespace fs = std::filesystem;

void print_figures(const sim::Scenario& run, const sim::Metrics& m) {
  fmt::print("{}: Vdc = {} V, {:.3f} s simulated\n", run.label, run.vdc, m.simulated_time);
  fmt::print("  transitions              {:10.0f} /s  (all 3 legs; device {:.0f} Hz)\n",
             m.transitions_per_s, m.device_switching_hz);
  fmt::print("  speed error after ramp   {:10.5f} m/s rms, {:.5f} m/s max\n", m.rms_speed_error,
             m.max_speed_error);
  fmt::print("  settling (+-{} m/s)   {:10.4f} s from start, {:.4f} s after load step\n",
             m.settle_band, m.settling_time_start, m.settling_time_load);
  fmt::print("  peak flux / current      {:10.4f} Wb (limit {}), {:.2f} A (limit {})\n", m.max_flux,
             run.controller.flux_max, m.max_current, run.controller.current_max);
  fmt::print("  constraint violations    {:10d}   infeasible steps {}   fault steps {}\n",
             m.constraint_violations, m.infeasible_steps, m.fault_steps);
  if (run.controller.node_budget)
    fmt::print("  node budget {} ran out in {} steps\n", *run.controller.node_budget,
               m.budget_exhausted_steps);
  fmt::print("  controller step          {:10.0f} ns mean, {:.0f} ns p99, {:.0f} ns max\n",
             m.controller_ns.mean_ns, m.controller_ns.p99_ns, m.controller_ns.max_ns);
}

}  // namespace

int run_command(const RunOptions& options) {
  sim::ScenarioFile file;
  if (std::string error = runs_from(options, file); !error.empty()) {
    fmt::print(stderr, "enmpc: error: {}\n", sim::one_line(error));
    return 2;
  }
  const fs::path out = options.out;
  std::error_code made;
  fs::create_directories(out, made);
  if (made) {
    fmt::print(stderr, "enmpc: error: --out {}: cannot create folder: {}\n", out.string(),
               made.message());
    return 2;
  }

  // Without a scenario file the single run writes straight into --out (trace.csv,
  // summary.json); with one, every controller gets its own folder and a comparison table.
  const bool folders = !options.scenario_file.empty();
  const FileOutcome outcome = run_file(file, out, folders,
                                       {!options.no_trace, options.trace_every,
                                        options.format == "mat" ? sim::TraceOptions::Format::kMat
                                                                : sim::TraceOptions::Format::kCsv});
  if (!outcome.error.empty()) {
    fmt::print(stderr, "enmpc: error: {}\n", outcome.error);
    return 1;
  }
  for (const RunOutcome& r : outcome.runs) {
    if (r.failed) {
      fmt::print(stderr, "enmpc: error: {}: {}; {} marks the run as failed\n", r.scenario.label,
                 r.failure, (r.dir / "summary.json").string());
      continue;
    }
    if (options.quiet) continue;
    print_figures(r.scenario, r.metrics);
    if (options.no_trace)
      fmt::print("  results: {}\n", (r.dir / "summary.json").string());
    else if (options.format == "mat")
      fmt::print("  results: {}, {}, {}\n", (r.dir / "results.mat").string(),
                 (r.dir / "summary.json").string(), (r.dir / "switching.csv").string());
    else
      fmt::print("  results: {}, {}, {}\n", (r.dir / "trace.csv").string(),
                 (r.dir / "summary.json").string(), (r.dir / "switching.csv").string());
  }
  if (folders && !options.quiet) {
    fmt::print("\n{}", sim::comparison_markdown(file, outcome.comparison()));
    fmt::print("Comparison: {}\n", (out / "comparison.md").string());
  }
  const std::vector<PlotRun> plotted = outcome.plot_runs();
  if (options.plot && !plotted.empty()) {
    const PlotOutcome plots = make_plots(out / "figures", out / "figures",
                                         file.title.empty() ? file.name : file.title, plotted);
    if (!options.quiet || !plots.ok) fmt::print("{}\n", plots.message);
  }
  return outcome.any_failed ? 1 : 0;
}

}  // namespace enmpc::app
