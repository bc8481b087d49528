#pragma once
// results.mat for MATLAB users (`enmpc run --format mat`): MAT-file version 5 (MATLAB, Octave,
// scipy.io.loadmat) written with matio, holding
//   trace    a struct of column vectors: the columns of trace.csv and `transitions`;
//   summary  a struct with the keys of summary.json (objects nest, lists of numbers become
//            row vectors, lists of equal-length lists matrices, strings char arrays).
// A version-5 file cannot be appended to, so the trace is kept in memory until the run ends
// (15 doubles per kept step, column_trace.hpp; --trace-every thins it).

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "column_trace.hpp"

namespace enmpc::sim {

// Writes `trace` and `summary` to `path` through a temporary sibling and a rename. Returns an
// error message, or empty on success.
std::string write_mat(const std::filesystem::path& path, const ColumnTraceSink& trace,
                      const nlohmann::json& summary);

}  // namespace enmpc::sim
