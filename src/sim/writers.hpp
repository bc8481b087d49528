#pragma once
// Result files: summary.json (trace.csv and switching.csv stream from trace_writers.hpp).

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "metrics.hpp"
#include "scenario.hpp"
#include "simulation.hpp"
#include "trace_writers.hpp"

namespace enmpc::sim {

// All settings of a scenario, as written into summary.json.
nlohmann::json scenario_json(const Scenario& scenario);
nlohmann::json summary_json(const Scenario& scenario, const SimulationResult& result,
                            const Metrics& metrics);

// Writes `text` to `path` through a temporary file of this process's own in the same folder
// (.NAME.PID-N.partial, created with O_EXCL | O_NOFOLLOW) and a rename, so a reader never sees
// a partial file and no link at `path` is followed. Returns an error message, or empty.
std::string write_file_atomically(const std::filesystem::path& path, const std::string& text);

// summary.json of one run into `dir`.
std::string write_summary(const std::filesystem::path& dir, const Scenario& run,
                          const SimulationResult& result, const Metrics& metrics);

// A label as a folder name: lower case, [a-z0-9-] only.
std::string folder_name(const std::string& label);

}  // namespace enmpc::sim
