#include "scenario_runner.hpp"

#include <system_error>

#include "sim/run_writer.hpp"
#include "sim/writers.hpp"

namespace enmpc::app {
std::vector<sim::ComparisonRow> FileOutcome::comparison() const {
  std::vector<sim::ComparisonRow> rows;
  for (const RunOutcome& r : runs) rows.push_back({r.scenario.label, r.metrics, r.failed});
  return rows;
}

std::vector<PlotRun> FileOutcome::plot_runs() const {
  std::vector<PlotRun> plotted;
  for (const RunOutcome& r : runs)
    if (!r.failed) plotted.push_back({r.scenario.label, r.dir, r.scenario});
  return plotted;
}

namespace fs = std::filesystem;

FileOutcome run_file(const sim::ScenarioFile& file, const fs::path& out, bool folders,
                     const sim::TraceOptions& trace) {
  FileOutcome outcome;
  std::error_code made;
  for (const sim::Scenario& run : file.runs) {
    RunOutcome r;
    r.scenario = run;
    r.dir = folders ? out / sim::folder_name(run.label) : out;
    fs::create_directories(r.dir, made);
    const sim::RunRecord record = sim::simulate_into(run, r.dir, trace);
    if (!record.error.empty()) {
      outcome.error = record.error;
      return outcome;
    }
    r.metrics = record.metrics;
    r.failed = record.result.failed;
    r.failure = record.result.failure;
    outcome.any_failed = outcome.any_failed || r.failed;
    outcome.runs.push_back(std::move(r));
  }
  if (folders) outcome.error = sim::write_comparison(out, file, outcome.comparison());
  return outcome;
}

}  // namespace enmpc::app
