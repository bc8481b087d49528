#pragma once
// `enmpc settings`: every key a scenario file, a flag or --set can give, from the settings
// tables themselves (the run's and every plug-in's), with flag, range, unit, default and help;
// --markdown writes the tables of docs/scenarios.md.

#include <CLI/CLI.hpp>

namespace enmpc::app {

struct SettingsOptions {
  bool markdown = false;
};

void add_settings_options(CLI::App& command, SettingsOptions& options);
int settings_command(const SettingsOptions& options);

}  // namespace enmpc::app
