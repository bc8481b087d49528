#pragma once
// Scenario files (TOML, scenarios/*.toml): one experiment, one or more controllers run on the
// same plant, reference and load. The keys are those of settings.hpp (docs/scenarios.md).

#include <filesystem>
#include <string>
#include <vector>

#include "scenario.hpp"

namespace enmpc::sim {

struct ScenarioFile {
  std::string name;            // from `name`, else the file's stem
  std::string title;           // one line for reports and plots
  std::vector<Scenario> runs;  // one per [[controller]], in file order
};

// Reads and checks a scenario file. On failure returns false and sets `error` to one line
// "FILE:LINE: KEY: what is wrong and what is allowed".
bool load_scenario_file(const std::filesystem::path& path, ScenarioFile& file, std::string& error);

// The same from TOML text; `source` names it in messages.
bool parse_scenario(const std::string& text, const std::string& source, ScenarioFile& file,
                    std::string& error);

}  // namespace enmpc::sim
