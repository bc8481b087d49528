#pragma once
// The sim library's TOML entry points: TOML text to a table, and a scenario given as an already
// parsed table (a sweep spec's inline [base] table) with the same keys and checks as a scenario
// file and messages with the table's own line numbers. Only the sim library includes this
// (toml++ is its private dependency, cmake/toml_patched.cmake).

#include <string>

#include <toml++/toml.h>

#include "scenario_file.hpp"

namespace enmpc::sim {

// toml::parse; a syntax error becomes one line "source:line: TOML syntax: ..." in `error`.
bool parse_toml(const std::string& text, const std::string& source, toml::table& root,
                std::string& error);

bool parse_scenario_table(const toml::table& root, const std::string& source, ScenarioFile& file,
                          std::string& error);

}  // namespace enmpc::sim
