#pragma once
// The table that sets the runs of one scenario side by side.

#include <filesystem>
#include <string>
#include <vector>

#include "metrics.hpp"
#include "scenario_file.hpp"

namespace enmpc::sim {

struct ComparisonRow {
  std::string label;
  Metrics metrics;
  bool failed = false;
};

std::string comparison_markdown(const ScenarioFile& file, const std::vector<ComparisonRow>& rows);
std::string comparison_csv(const std::vector<ComparisonRow>& rows);

// comparison.md and comparison.csv into `dir`.
std::string write_comparison(const std::filesystem::path& dir, const ScenarioFile& file,
                             const std::vector<ComparisonRow>& rows);

}  // namespace enmpc::sim
