#include "scenario_runner.hpp"

#include <system_error>

#include "sim/metrics.hpp"
#include "sim/simulation.hpp"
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

FileOutcome run_file(const sim::ScenarioFile& file, const std::filesystem::path& out,
                     bool folders) {
  FileOutcome outcome;
  std::error_code made;
  for (const sim::Scenario& run : file.runs) {
    RunOutcome r;
    r.scenario = run;
    r.dir = folders ? out / sim::folder_name(run.label) : out;
    std::filesystem::create_directories(r.dir, made);
    const sim::SimulationResult result = sim::simulate(run);
    r.metrics = sim::compute_metrics(run, result);
    r.failed = result.failed;
    r.failure = result.failure;
    outcome.any_failed = outcome.any_failed || r.failed;
    if (std::string e = sim::write_run(r.dir, run, result, r.metrics); !e.empty()) {
      outcome.error = e;
      return outcome;
    }
    outcome.runs.push_back(std::move(r));
  }
  if (folders) outcome.error = sim::write_comparison(out, file, outcome.comparison());
  return outcome;
}

}  // namespace enmpc::app
