#include "run_command.hpp"

#include <cmath>
#include <filesystem>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include "messages.hpp"
#include "plots.hpp"
#include "scenario_runner.hpp"
#include "sim/comparison.hpp"
#include "sim/metric_table.hpp"
#include "sim/metrics.hpp"
#include "sim/one_line.hpp"
#include "sim/output_set.hpp"
#include "sim/plugin_registry.hpp"

namespace enmpc::app {
namespace {

namespace fs = std::filesystem;

// The drive-quality figures over the steady window (docs/metrics.md), or why there are none.
void print_drive_quality(const sim::Metrics& m) {
  const auto reason = [&](std::string_view key) {
    for (const auto& [k, why] : m.null_reasons)
      if (k == key && why) return sim::one_line(*why);
    return std::string("null");
  };
  fmt::print("  steady window            {:.3f}-{:.3f} s", m.steady_from, m.steady_until);
  if (!std::isfinite(m.harmonic_current)) {
    fmt::print(": {}\n", reason("harmonic_current"));
    return;
  }
  fmt::print(", f1 {:.1f} Hz, m {:.3f}, N {:.1f}\n", m.fundamental_frequency, m.modulation_index,
             m.pulse_number);
  fmt::print("  harmonic current         {:10.3f} A  (TDD {:.1f} %, ", m.harmonic_current,
             m.current_tdd);
  if (std::isfinite(m.harmonic_current_vs_opp)) {
    fmt::print("{:.2f} x the OPP floor)\n", m.harmonic_current_vs_opp);
  } else {
    fmt::print("OPP floor: {})\n", reason("harmonic_current_vs_opp"));
  }
  if (std::isfinite(m.total_loss))
    fmt::print(
        "  losses                   {:10.0f} W total ({:.0f} W harmonic copper, {:.0f} W "
        "inverter), efficiency {:.1f} %\n",
        m.total_loss, m.harmonic_copper_loss, m.inverter_loss, m.efficiency);
}

// A figure of the report, or why it has none: "never" for a time that never came, "n/a (why)"
// for a window that held nothing (docs/metrics.md "Null, with the reason").
std::string figure(const sim::Metrics& m, std::string_view key, double x, std::string_view spec) {
  const sim::MetricRow* row = sim::find_metric(key);
  if (row == nullptr || !sim::is_null(*row, m)) return fmt::format(fmt::runtime(spec), x);
  if (sim::is_never(*row, m)) return "never";
  return fmt::format("n/a ({})", sim::one_line(sim::null_reason(*row, m)));
}

// One line of the report: its label in a column of 26.
template <class... A>
void line(std::string_view label, fmt::format_string<A...> text, A&&... args) {
  fmt::print("  {:<25}{}\n", label, fmt::format(text, std::forward<A>(args)...));
}

void print_figures(const sim::Scenario& run, const sim::Metrics& m) {
  const sim::MachineEntry* machine = sim::find_machine(run.machine.type);
  const std::string speed = machine ? machine->speed_unit : "m/s";
  const std::string position = machine ? machine->position_unit : "m";
  const std::string flux_name = machine ? machine->flux_name : "flux";
  fmt::print("{}: Vdc = {} V, {:.3f} s simulated\n", sim::one_line(run.label), run.vdc,
             m.simulated_time);
  const sim::MetricRow* tracking = sim::find_metric("tracking");
  if (tracking != nullptr && sim::is_null(*tracking, m))
    line("tracking", "n/a ({})", sim::one_line(sim::null_reason(*tracking, m)));
  else if (!m.tracking)
    fmt::print("  NOT TRACKING: {}; these figures are no tracking result\n",
               sim::one_line(m.tracking_reason));
  line("transitions", "{:10.0f} /s  (all 3 legs; device {:.0f} Hz)", m.transitions_per_s,
       m.device_switching_hz);
  if (std::isnan(m.rms_speed_error))
    line("speed error after ramp", "{}", figure(m, "rms_speed_error", m.rms_speed_error, ""));
  else
    line("speed error after ramp", "{:10.5f} {} rms, {:.5f} {} max (tracking band +-{:.4g} {})",
         m.rms_speed_error, speed, m.max_speed_error, speed, m.tracking_band, speed);
  line(fmt::format("settling (+-{} {})", m.settle_band, speed),
       "{:>10} from start, {} after load step",
       figure(m, "settling_time_start", m.settling_time_start, "{:.4f} s"),
       figure(m, "settling_time_load", m.settling_time_load, "{:.4f} s"));
  line("travel", "{:10.4f} {} lowest speed, {} {} behind the start (limit {:.4g} {})", m.min_speed,
       speed, figure(m, "max_reverse_excursion", m.max_reverse_excursion, "{:.4f}"), position,
       m.reverse_travel_max, position);
  const sim::DriveLimits limits = sim::effective_limits(run);
  const std::string flux_limit = machine == nullptr || machine->flux_limited
                                     ? fmt::format("limit {}", limits.flux_max)
                                     : std::string("no flux limit applies");
  line(fmt::format("peak {}", flux_name), "{:10.4f} Wb ({})", m.max_flux, flux_limit);
  line("peak current", "{:10.2f} A  (limit {})", m.max_current, limits.current_max);
  line("constraint violations", "{:10d}   infeasible steps {}   fault steps {}",
       m.constraint_violations, m.infeasible_steps, m.fault_steps);
  if (const std::optional<double> budget = run.controller.number("node_budget");
      budget && *budget > 0)
    fmt::print("  node budget {} ran out in {} steps\n", *budget, m.budget_exhausted_steps);
  line("energy balance residual", "{}",
       figure(m, "energy_balance_residual", m.energy_balance_residual, "{:10.2e}"));
  line("controller step", "{:10.0f} ns mean, {:.0f} ns p99, {:.0f} ns max", m.controller_ns.mean_ns,
       m.controller_ns.p99_ns, m.controller_ns.max_ns);
  print_drive_quality(m);
}

}  // namespace

int run_command(const RunOptions& options) {
  sim::ScenarioFile file;
  if (std::string error = runs_from(options, file); !error.empty()) {
    print_error(error);
    return 2;
  }
  if (options.plot && !gnuplot_available()) {
    print_error("--plot needs gnuplot on PATH (Debian package gnuplot-nox)");
    return 2;
  }
  // Everything of the run goes into a staging folder beside --out and is swapped in whole at
  // the end (sim/output_set.hpp): the lock, the folder's writability and the free space are
  // checked before simulating.
  const std::string what = "--out " + options.out;
  sim::OutputSet set;
  if (std::string error = set.open(options.out, what); !error.empty()) {
    print_error(error);
    return 2;
  }
  const sim::TraceOptions trace{
      !options.no_trace, options.trace_every,
      options.format == "mat" ? sim::TraceOptions::Format::kMat : sim::TraceOptions::Format::kCsv};
  if (std::string error = check_room(set, estimated_bytes(file, trace, options.plot), what);
      !error.empty()) {
    print_error(error);
    return 2;
  }

  // Without a scenario file the single run writes straight into --out (trace.csv,
  // summary.json); with one, every controller gets its own folder and a comparison table.
  const bool folders = !options.scenario_file.empty();
  double total_s = 0;
  for (const sim::Scenario& run : file.runs) total_s += run.duration;
  RunProgress progress(total_s, options.quiet);
  const FileOutcome outcome = run_file(file, set, folders, trace, &progress);
  progress.finish();
  if (!outcome.error.empty()) {
    print_error(outcome.error + "; " + set.folder().string() + " is left as it was");
    return 1;
  }
  std::string plot_error;
  const std::vector<PlotRun> plotted = outcome.plot_runs();
  if (options.plot && !plotted.empty()) {
    const PlotOutcome plots =
        make_plots(set.staging(), file.title.empty() ? file.name : file.title, plotted);
    if (!plots.ok) plot_error = plots.message;
  }
  if (std::string error = set.commit(); !error.empty()) {
    print_error(error);
    return 1;
  }

  for (const RunOutcome& r : outcome.runs) {
    if (r.failed) {
      print_error(fmt::format("{}: {}; {} marks the run as failed", r.scenario.label, r.failure,
                              (r.dir / "summary.json").string()));
      continue;
    }
    if (!r.metrics.tracking && !r.metrics.tracking_reason.empty())
      print_warning(not_tracking_warning(r));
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
    fmt::print("Comparison: {}\n", (set.folder() / "comparison.md").string());
  }
  if (options.plot && plotted.empty()) plot_error = "no run to draw: every run failed";
  if (!plot_error.empty()) {
    print_error(fmt::format("--plot: {}; the results in {} are complete but have no figures",
                            plot_error, set.folder().string()));
    return 1;
  }
  if (options.plot && !options.quiet)
    fmt::print("Figures (PNG and SVG): {}\n", (set.folder() / "figures").string());
  return outcome.any_failed ? 1 : 0;
}

}  // namespace enmpc::app
