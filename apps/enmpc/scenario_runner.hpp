#pragma once
// Runs every controller of a scenario file and writes its results into the staging folder of
// an output set; shared by `enmpc run` and `enmpc reproduce`.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "plots.hpp"
#include "run_progress.hpp"
#include "sim/comparison.hpp"
#include "sim/output_set.hpp"
#include "sim/run_writer.hpp"
#include "sim/scenario_file.hpp"

namespace enmpc::app {

struct RunOutcome {
  sim::Scenario scenario;
  sim::Metrics metrics;
  bool failed = false;
  std::string failure;
  std::filesystem::path relative;  // its folder within the set ("" when the set is the run)
  std::filesystem::path dir;       // where its trace.csv and summary.json are once committed
  long trace_every = 1;
};

struct FileOutcome {
  std::vector<RunOutcome> runs;
  std::string error;  // a write failed
  bool any_failed = false;
  std::vector<sim::ComparisonRow> comparison() const;
  std::vector<PlotRun> plot_runs() const;
};

// Simulates each run into set.staging(): with `folders` each into <label folder>/ and a
// comparison table beside them, else the single run at the set's root. Rows stream to
// trace.csv and switching.csv as they are produced (memory does not grow with the duration).
// `progress`, if given, sees every row of every run (the progress line of `enmpc run`).
FileOutcome run_file(const sim::ScenarioFile& file, sim::OutputSet& set, bool folders,
                     const sim::TraceOptions& trace = {}, RunProgress* progress = nullptr);

// The same into the folder `out` as an output set of its own: opened (lock, checks), written
// and committed here; outcome.error says why not (the folder is then left as it was).
FileOutcome run_file(const sim::ScenarioFile& file, const std::filesystem::path& out, bool folders,
                     const sim::TraceOptions& trace = {});

// Bytes the set will take on disk, estimated before simulating (docs/HARDENING.md).
std::uint64_t estimated_bytes(const sim::ScenarioFile& file, const sim::TraceOptions& trace,
                              bool plots);

// "" if the file system of `set` has room for `bytes`, else one line saying how much is free.
std::string check_room(const sim::OutputSet& set, std::uint64_t bytes, const std::string& what);

// One line per run that never tracked (tracking: false), for stderr.
std::string not_tracking_warning(const RunOutcome& run);

}  // namespace enmpc::app
