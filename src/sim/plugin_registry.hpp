#pragma once
// The machines and converters a run chooses among, as runtime entries made from the plug-in
// lists (plugins/machine_list.hpp, plugins/converter_list.hpp: one line per plug-in), and the
// checks of a run's plug-in tables against them. The controllers' table is
// controller_table.hpp; which pairs a controller runs on is its own.

#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenario.hpp"
#include "setting.hpp"

namespace enmpc::sim {

struct MachineEntry {
  const char* type;           // machine.type value: "lim", "pmsm", ...
  const char* description;    // one line for --help and docs
  const char* speed_unit;     // "m/s" or "rad/s"
  double speed_max;           // |reference| allowed, in speed_unit
  const char* load_unit;      // "N" or "N m"
  double load_max;            // |load| allowed, in load_unit
  const char* load_name;      // "force" or "torque"
  const char* position_unit;  // "m" or "rad"
  const char* flux_name;      // "secondary flux", "rotor flux", "stator flux"
  bool flux_limited;          // the drive's flux limit applies (Machine::kFluxLimited)
  bool has_rs_scale;          // [plant] takes rs_scale
  // Its [machine] keys; [plant] takes the same keys (and rs_scale).
  std::span<const Setting> settings;
  // "" if the nominal machine and the plant of a run are physical, else one line.
  std::string (*check)(const Scenario&);
  // The parameters of the simulated plant, and of the nominal machine, for summary.json.
  nlohmann::json (*plant_json)(const Scenario&);
  nlohmann::json (*nominal_json)(const Scenario&);
  // The machine's own experiment (reference, load, limits), applied when a run selects it.
  void (*experiment)(Scenario&);
  // The nominal machine's rated current, phase rms [A]: the base of current_tdd.
  double (*rated_current)(const Scenario&);
  // The nominal machine's leakage that the harmonic voltages drive current through [H]: the
  // inductance of the optimal-pulse-pattern floor (sim/opp/opp_bound.hpp).
  double (*harmonic_inductance)(const Scenario&);
};

struct ConverterEntry {
  const char* type;
  const char* description;
  bool neutral_point;  // it has a dc-link neutral point (the trace and summary show v_np)
  std::span<const Setting> settings;  // its [converter] keys
  std::string (*check)(const Scenario&);
  nlohmann::json (*parameters_json)(const Scenario&);
};

std::span<const MachineEntry> machine_entries();
std::span<const ConverterEntry> converter_entries();
const MachineEntry* find_machine(const std::string& type);
const ConverterEntry* find_converter(const std::string& type);
std::vector<std::string> machine_types();    // in table order, "lim" first
std::vector<std::string> converter_types();  // "2l" first

// Sets the run's machine to `type` (known), with the machine's own experiment; keys given
// after it override that (the file reader and the flags set the machine first).
void select_machine(Scenario& run, const std::string& type);

// Whether the run's converter has a dc-link neutral point.
bool has_neutral_point(const Scenario& scenario);

// A key of a run's plug-in table ("machine", "plant", "converter", "controller"): nullptr if
// the run's plug-in of that table has none of that name.
const Setting* find_plugin_setting(const Scenario& run, const std::string& table,
                                   const std::string& key);

// "" if the plug-in types of the run are known and each key given in their tables is theirs
// and within range, else one sentence (what a scenario file checks key by key).
std::string check_plugin_tables(const Scenario& scenario);

// "" if the run's machine, converter, controller and their parameters go together, else one
// sentence naming what is wrong and what is allowed.
std::string check_plugins(const Scenario& scenario);

// {"type": ..., "parameters": {...}} of the run's machine and converter (summary.json); and the
// parameters of the simulated plant.
nlohmann::json machine_json(const Scenario& scenario);
nlohmann::json converter_json(const Scenario& scenario);
nlohmann::json plant_json(const Scenario& scenario);

// The nominal value of a number key of the run's machine (Monte-Carlo plants scale it).
std::optional<double> nominal_machine_number(const Scenario& scenario, const std::string& key);

}  // namespace enmpc::sim
