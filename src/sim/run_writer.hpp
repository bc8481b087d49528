#pragma once
// One run simulated straight into a folder: trace.csv and switching.csv stream as the rows
// come, summary.json follows the last step. Memory does not grow with the duration.

#include <filesystem>
#include <map>
#include <string>

#include "file_digest.hpp"
#include "metrics.hpp"
#include "scenario.hpp"
#include "simulation.hpp"

namespace enmpc::sim {

// What of the trace goes to disk: trace.csv holds every `every`-th control step; without
// `enabled` neither trace.csv nor switching.csv is written (summary.json always is).
struct TraceOptions {
  bool enabled = true;
  long every = 1;
  // kMat: the trace (and a copy of the summary) goes to results.mat instead of trace.csv.
  enum class Format { kCsv, kMat } format = Format::kCsv;
};

struct RunRecord {
  SimulationResult result;
  Metrics metrics;
  std::string error;  // writing failed (one line naming the file and the OS reason)
  std::map<std::string, FileDigest> digests;  // of trace.csv and switching.csv, as written
};

// Simulates `run` into `dir` (which must exist). A failed run (result.failed) leaves no trace,
// only a summary marked "failed".
// `observer`, if given, also sees every row (progress reports); it writes nothing.
RunRecord simulate_into(const Scenario& run, const std::filesystem::path& dir,
                        const TraceOptions& trace = {}, TraceSink* observer = nullptr);

}  // namespace enmpc::sim
