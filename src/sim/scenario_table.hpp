#pragma once
// A scenario given as an already parsed TOML table (a sweep spec's inline [base] table): the
// same keys and checks as a scenario file, messages with the table's own line numbers.
// Only the sim library includes this (toml++ is its private dependency).

#include <string>

#include <toml++/toml.h>

#include "scenario_file.hpp"

namespace enmpc::sim {

bool parse_scenario_table(const toml::table& root, const std::string& source, ScenarioFile& file,
                          std::string& error);

}  // namespace enmpc::sim
