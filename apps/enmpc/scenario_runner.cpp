#include "scenario_runner.hpp"

#include <cmath>
#include <system_error>

#include <fmt/format.h>

#include "sim/writers.hpp"

namespace enmpc::app {

namespace fs = std::filesystem;

std::vector<sim::ComparisonRow> FileOutcome::comparison() const {
  std::vector<sim::ComparisonRow> rows;
  for (const RunOutcome& r : runs) rows.push_back({r.scenario.label, r.metrics, r.failed});
  return rows;
}

std::vector<PlotRun> FileOutcome::plot_runs() const {
  std::vector<PlotRun> plotted;
  for (const RunOutcome& r : runs)
    if (!r.failed)
      plotted.push_back({r.scenario.label, r.relative, r.scenario, r.trace_every,
                         r.metrics.transitions_per_s, r.metrics.max_flux, r.metrics.max_current});
  return plotted;
}

FileOutcome run_file(const sim::ScenarioFile& file, sim::OutputSet& set, bool folders,
                     const sim::TraceOptions& trace, RunProgress* progress) {
  FileOutcome outcome;
  double simulated_s = 0;  // by the runs before this one
  for (const sim::Scenario& run : file.runs) {
    RunOutcome r;
    r.scenario = run;
    r.relative = folders ? fs::path(sim::folder_name(run.label)) : fs::path();
    r.dir = set.folder() / r.relative;
    r.trace_every = trace.every;
    const fs::path dir = set.staging() / r.relative;
    std::error_code made;
    fs::create_directories(dir, made);
    if (made) {
      outcome.error = fmt::format("cannot create {}: {}", dir.string(), made.message());
      return outcome;
    }
    if (progress) progress->start_run(simulated_s);
    simulated_s += run.duration;
    const sim::RunRecord record = sim::simulate_into(run, dir, trace, progress);
    if (!record.error.empty()) {
      outcome.error = record.error;
      return outcome;
    }
    for (const auto& [name, digest] : record.digests)
      set.add_digest((r.relative / name).string(), digest);
    r.metrics = record.metrics;
    r.failed = record.result.failed;
    r.failure = record.result.failure;
    outcome.any_failed = outcome.any_failed || r.failed;
    outcome.runs.push_back(std::move(r));
  }
  if (folders) outcome.error = sim::write_comparison(set.staging(), file, outcome.comparison());
  return outcome;
}

FileOutcome run_file(const sim::ScenarioFile& file, const fs::path& out, bool folders,
                     const sim::TraceOptions& trace) {
  sim::OutputSet set;
  if (std::string e = set.open(out, out.string()); !e.empty()) return {{}, e, false};
  FileOutcome outcome = run_file(file, set, folders, trace);
  if (outcome.error.empty()) outcome.error = set.commit();
  return outcome;
}

std::uint64_t estimated_bytes(const sim::ScenarioFile& file, const sim::TraceOptions& trace,
                              bool plots) {
  // A trace row takes 120-140 bytes in the paper's runs; 160 leaves room for longer numbers.
  constexpr double kTraceRow = 160, kSwitchingRow = 28, kSummary = 8192;
  constexpr double kFigures = 8e6;  // ten PNG/SVG files of <= 5000 points a curve
  double bytes = 65536;             // manifest, comparison tables
  for (const sim::Scenario& run : file.runs) {
    const double steps = static_cast<double>(sim::step_count(run));
    bytes += kSummary;
    if (trace.enabled)
      bytes += kTraceRow * (std::ceil(steps / static_cast<double>(trace.every)) + 1) +
               kSwitchingRow * (run.duration / 1e-3 + 2);
  }
  if (plots) bytes += kFigures;
  return static_cast<std::uint64_t>(bytes);
}

std::string check_room(const sim::OutputSet& set, std::uint64_t bytes, const std::string& what) {
  const long double free = sim::free_bytes(set.staging());
  if (free < 0 || static_cast<long double>(bytes) <= free) return {};
  return fmt::format(
      "{}: the results need about {:.1f} MB but the file system of {} has {:.1f} MB free: free "
      "space, choose another folder, or write less with --trace-every N or --no-trace",
      what, static_cast<double>(bytes) / 1e6, set.folder().parent_path().string(),
      static_cast<double>(free) / 1e6);
}

std::string not_tracking_warning(const RunOutcome& r) {
  return fmt::format("{}: {}: the run did not track (\"tracking\": false in {})", r.scenario.label,
                     r.metrics.tracking_reason, (r.dir / "summary.json").string());
}

}  // namespace enmpc::app
