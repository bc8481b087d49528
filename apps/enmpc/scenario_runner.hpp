#pragma once
// Runs every controller of a scenario file and writes its results; shared by `enmpc run` and
// `enmpc reproduce`.

#include <filesystem>
#include <string>
#include <vector>

#include "plots.hpp"
#include "sim/comparison.hpp"
#include "sim/run_writer.hpp"
#include "sim/scenario_file.hpp"

namespace enmpc::app {

struct RunOutcome {
  sim::Scenario scenario;
  sim::Metrics metrics;
  bool failed = false;
  std::string failure;
  std::filesystem::path dir;  // where its trace.csv and summary.json are
};

struct FileOutcome {
  std::vector<RunOutcome> runs;
  std::string error;  // a write failed
  bool any_failed = false;
  std::vector<sim::ComparisonRow> comparison() const;
  std::vector<PlotRun> plot_runs() const;
};

// Simulates each run; with `folders` each writes into out/<label>/ and a comparison table
// goes to out/, else the single run writes into out/.
// Rows stream to trace.csv and switching.csv as they are produced (memory does not grow with
// the duration).
FileOutcome run_file(const sim::ScenarioFile& file, const std::filesystem::path& out, bool folders,
                     const sim::TraceOptions& trace = {});

}  // namespace enmpc::app
