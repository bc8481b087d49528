#pragma once
// The controllers a run can choose (a [[controller]] table's type, --controller): one entry
// each in controller_table.cpp, defined in its own file under src/sim/controllers/. An entry
// knows its keys, resolves and checks its settings for a run, says which machines and
// converters it runs on (from the concepts its core controller requires) and runs the closed
// loop of each pair it allows.

#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenario.hpp"
#include "setting.hpp"
#include "simulation.hpp"
#include "trace_sink.hpp"

namespace enmpc::sim {

struct ControllerEntry {
  const char* type;         // "enmpc": the [[controller]] type and --controller value
  const char* label;        // the default label of its runs: "ENMPC"
  const char* description;  // one line for --help and docs
  std::span<const Setting> settings;  // its keys (file keys controller.<key>)
  // "" if the run's settings for it resolve to a valid controller on the run's machine and
  // converter, else one line naming the key and what is allowed.
  std::string (*check)(const Scenario&);
  // Its resolved settings, as summary.json's controller block.
  nlohmann::json (*settings_json)(const Scenario&);
  // The resolved value of one of its keys in a run (for --help defaults and sweeps).
  SettingValue (*value)(const Scenario&, const std::string& key);
  double (*period)(const Scenario&);  // its sampling period in a run [s]
  bool (*runs_on)(const std::string& machine, const std::string& converter);
  SimulationResult (*simulate)(const Scenario&, TraceSink*);
};

std::span<const ControllerEntry* const> controller_entries();
const ControllerEntry* find_controller(const std::string& type);
std::vector<std::string> controller_types();  // in table order, "enmpc" first

}  // namespace enmpc::sim
