#pragma once
// Result files: trace.csv (one row per control step) and summary.json, written atomically.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "metrics.hpp"
#include "scenario.hpp"
#include "simulation.hpp"

namespace enmpc::sim {

// The header of trace.csv, in column order.
inline constexpr const char* kTraceHeader =
    "t,w,v,i_alpha,i_beta,lambda_alpha,lambda_beta,lambda_alpha_est,lambda_beta_est,u1,u2,u3,F_e,F_"
    "L";

std::string trace_csv(const SimulationResult& result);

// All settings of a scenario, as written into summary.json.
nlohmann::json scenario_json(const Scenario& scenario);
nlohmann::json summary_json(const Scenario& scenario, const SimulationResult& result,
                            const Metrics& metrics);

// Writes `text` to `path` through a temporary file in the same folder and a rename, so a
// reader never sees a partial file. Returns an error message, or empty on success.
std::string write_file_atomically(const std::filesystem::path& path, const std::string& text);

// Leg transitions per second in consecutive windows of `window` [s]: "t,transitions_per_s".
std::string switching_csv(const SimulationResult& result, double window);

// trace.csv, switching.csv and summary.json of one run into `dir`. A failed run leaves no
// trace, only a summary marked "failed".
std::string write_run(const std::filesystem::path& dir, const Scenario& run,
                      const SimulationResult& result, const Metrics& metrics);

// A label as a folder name: lower case, [a-z0-9-] only.
std::string folder_name(const std::string& label);

}  // namespace enmpc::sim
