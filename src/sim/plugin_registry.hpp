#pragma once
// The plug-ins a run chooses among (issue 12), in one constant table each (no heap: simulate()
// looks its pair up in them): machines (machine.type,
// --machine) and converters (converter.type, --converter) with their parameter tables, and
// the machine x converter pairs the closed loop can run, with the controllers defined on
// each. Adding a machine: its model (include/enmpc/model/), its entry and loop adapters
// (src/sim/plugins/<name>.cpp, its own: a constinit PluginEntry and a PairEntry per
// converter), then its lines in the tables of plugin_registry.cpp (declaration and entry),
// one in src/sim/CMakeLists.txt and its keys in docs/scenarios.md: 3 files outside its own.

#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenario.hpp"
#include "settings.hpp"
#include "simulation.hpp"
#include "trace_sink.hpp"

namespace enmpc::sim {

// One number of a plug-in's table ([machine] or [converter]): key, range, unit.
struct PluginNumber {
  const char* key;  // "primary_length": the file key is machine.primary_length
  double low, high;
  bool low_open;  // (low, high] rather than [low, high]
  bool integer;
  const char* unit;
  const char* help;
};

// One choice of a plug-in's table ("variant" = "surface" | "interior").
struct PluginChoice {
  const char* key;
  std::span<const char* const> allowed;
  const char* help;
};

struct PluginEntry {
  const char* type;         // machine.type / converter.type value: "lim", "2l", ...
  const char* description;  // one line for --help and docs
  std::span<const PluginNumber> numbers;
  std::span<const PluginChoice> choices;
  // Every parameter of the run's machine (or converter), defaults filled in, for summary.json.
  nlohmann::json (*parameters_json)(const Scenario&);
  // "" if the run's parameters make a valid model, else one sentence.
  std::string (*validate)(const Scenario&);
  // Machines only: the range of reference speeds and load values, in the machine's units
  // (the LIM: 10 m/s, 5000 N; rotary machines: rad/s, N m), and the controller settings the
  // machine starts from when machine.type selects it (nullptr: the LIM's defaults). Converters:
  // 0, nullptr.
  double speed_max;
  const char* speed_unit;
  double load_max;
  const char* load_unit;
  void (*defaults)(Scenario&);
};

// A machine x converter pair the loop runs, the controllers defined on it, and the run.
struct PairEntry {
  const char* machine;
  const char* converter;
  std::span<const ControllerKind> controllers;
  SimulationResult (*simulate)(const Scenario&, TraceSink*);
};

std::span<const PluginEntry* const> machine_entries();
std::span<const PluginEntry* const> converter_entries();
std::span<const PairEntry* const> pair_entries();

std::vector<std::string> machine_types();    // in table order, "lim" first
std::vector<std::string> converter_types();  // "2l" first
const PluginEntry* find_machine(const std::string& type);
const PluginEntry* find_converter(const std::string& type);
const PairEntry* find_pair(const std::string& machine, const std::string& converter);

// A key of the [machine] or [converter] table of `entry`: nullptr if it has none of that name.
const PluginNumber* find_plugin_number(const PluginEntry& entry, const std::string& key);
const PluginChoice* find_plugin_choice(const PluginEntry& entry, const std::string& key);

// `setting` (reference.speed, load.initial, load.step; any other is returned unchanged) with
// the range and unit of machine `machine_type`'s entry.
NumberSetting range_for_machine(const NumberSetting& setting, const std::string& machine_type);
// True for the settings whose range is the machine's (those three).
bool has_machine_range(const NumberSetting& setting);

// "" if the run's machine and converter types are known and the keys of their tables are
// theirs and within range, else one sentence (what a scenario file checks key by key).
std::string check_plugin_parameters(const Scenario& scenario);

// "" if the run's machine, converter, their parameters and its controller go together, else
// one sentence naming what is wrong and what is allowed.
std::string check_plugins(const Scenario& scenario);

// {"type": ..., "parameters": {...}} of the run's machine and converter (summary.json).
nlohmann::json machine_json(const Scenario& scenario);
nlohmann::json converter_json(const Scenario& scenario);

// The run of a validated scenario on its pair (simulate() calls it).
SimulationResult simulate_pair(const Scenario& scenario, TraceSink* sink);

}  // namespace enmpc::sim
