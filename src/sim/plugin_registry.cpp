#include "plugin_registry.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "one_line.hpp"
#include "settings.hpp"
#include "writers.hpp"

namespace enmpc::sim {

// The reference pair's run (simulation.cpp).
SimulationResult simulate_lim_on_two_level(const Scenario& scenario, TraceSink* sink);

// The plug-ins of src/sim/plugins/ (each defines its entries there).
extern const PluginEntry kLimEndEffectsMachine;
extern const PairEntry kLimEndEffectsOnTwoLevel;
extern const PluginEntry kNpc3Converter;
extern const PairEntry kLimOnNpc3;
extern const PluginEntry kInductionMachine;
extern const PairEntry kInductionOnTwoLevel;
extern const PluginEntry kPmsmMachine;
extern const PairEntry kPmsmOnTwoLevel;
extern const PairEntry kPmsmOnNpc3;

namespace {

std::string no_check(const Scenario&) {
  return {};
}

// The paper's LIM: its parameters are the [plant] table (settings.cpp), Table 2 by default.
constinit const PluginEntry kLimMachine = {
    "lim",
    "the paper's linear induction motor (eqs 1-7), Table 2 unless [plant] says otherwise",
    {},
    {},
    [](const Scenario& s) { return parameters_json(s.plant); },
    no_check,
    10,
    "m/s",
    5000,
    "N",
    nullptr};

// The paper's two-level inverter: its one parameter is the top-level vdc.
constinit const PluginEntry kTwoLevelConverter = {
    "2l",
    "the paper's two-level three-phase inverter (eqs 8-10, Table 1), 8 switch states",
    {},
    {},
    [](const Scenario& s) {
      return nlohmann::json{{"vdc", s.vdc}};
    },
    no_check,
    0,
    nullptr,
    0,
    nullptr,
    nullptr};

using K = ControllerKind;
constexpr K kLimControllers[] = {K::kEnmpc, K::kDtc, K::kFoc, K::kLmpc};
constinit const PairEntry kLimOnTwoLevel = {"lim", "2l", kLimControllers,
                                            simulate_lim_on_two_level};

// The tables: a plug-in is one line in each that concerns it.
constinit const PluginEntry* const kMachines[] = {&kLimMachine, &kLimEndEffectsMachine,
                                                  &kInductionMachine, &kPmsmMachine};
constinit const PluginEntry* const kConverters[] = {&kTwoLevelConverter, &kNpc3Converter};
constinit const PairEntry* const kPairs[] = {&kLimOnTwoLevel,  &kLimEndEffectsOnTwoLevel,
                                             &kLimOnNpc3,      &kInductionOnTwoLevel,
                                             &kPmsmOnTwoLevel, &kPmsmOnNpc3};

const PluginEntry* find_in(std::span<const PluginEntry* const> table, const std::string& type) {
  for (const PluginEntry* e : table)
    if (type == e->type) return e;
  return nullptr;
}

std::vector<std::string> types_of(std::span<const PluginEntry* const> table) {
  std::vector<std::string> types;
  for (const PluginEntry* e : table) types.emplace_back(e->type);
  return types;
}

std::vector<std::string> keys_of(const PluginEntry& e) {
  std::vector<std::string> keys;
  for (const PluginNumber& n : e.numbers) keys.emplace_back(n.key);
  for (const PluginChoice& c : e.choices) keys.emplace_back(c.key);
  return keys;
}

// The keys of the run's [machine] or [converter] table against its entry.
std::string check_table(const char* table, const PluginEntry& entry, const PluginSettings& given,
                        const char* own_table) {
  const auto unknown = [&](const std::string& key) {
    const std::vector<std::string> keys = keys_of(entry);
    return fmt::format("{}.{} is not a parameter of {} {} ({})", table, one_line(key), table,
                       entry.type,
                       keys.empty() ? fmt::format("its parameters are the {}", own_table)
                                    : fmt::format("its parameters: {}", fmt::join(keys, ", ")));
  };
  for (const auto& [key, value] : given.numbers) {
    const PluginNumber* n = find_plugin_number(entry, key);
    if (!n) return unknown(key);
    const std::string file_key = fmt::format("{}.{}", table, n->key);
    const NumberSetting as_setting{file_key.c_str(), nullptr, SettingScope::kRun,
                                   n->low,           n->high, n->low_open,
                                   n->integer,       n->unit, n->help,
                                   nullptr,          nullptr};
    if (std::string e = check_number(as_setting, value); !e.empty())
      return fmt::format("{} {}", file_key, e);
  }
  for (const auto& [key, given_value] : given.choices) {
    // Clang before 16 cannot capture a structured binding in a lambda (the fuzz build).
    const std::string& value = given_value;
    const PluginChoice* c = find_plugin_choice(entry, key);
    if (!c) return unknown(key);
    if (std::find_if(c->allowed.begin(), c->allowed.end(),
                     [&](const char* a) { return value == a; }) == c->allowed.end())
      return fmt::format("{}.{} must be {} (got {})", table, c->key, fmt::join(c->allowed, ", "),
                         one_line(value));
  }
  return {};
}

}  // namespace

std::span<const PluginEntry* const> machine_entries() {
  return kMachines;
}
std::span<const PluginEntry* const> converter_entries() {
  return kConverters;
}
std::span<const PairEntry* const> pair_entries() {
  return kPairs;
}
std::vector<std::string> machine_types() {
  return types_of(kMachines);
}
std::vector<std::string> converter_types() {
  return types_of(kConverters);
}
const PluginEntry* find_machine(const std::string& type) {
  return find_in(kMachines, type);
}
const PluginEntry* find_converter(const std::string& type) {
  return find_in(kConverters, type);
}

const PairEntry* find_pair(const std::string& machine, const std::string& converter) {
  for (const PairEntry* p : kPairs)
    if (machine == p->machine && converter == p->converter) return p;
  return nullptr;
}

const PluginNumber* find_plugin_number(const PluginEntry& entry, const std::string& key) {
  for (const PluginNumber& n : entry.numbers)
    if (key == n.key) return &n;
  return nullptr;
}

const PluginChoice* find_plugin_choice(const PluginEntry& entry, const std::string& key) {
  for (const PluginChoice& c : entry.choices)
    if (key == c.key) return &c;
  return nullptr;
}

bool has_machine_range(const NumberSetting& setting) {
  const std::string key = setting.key;
  return key == "reference.speed" || key == "load.initial" || key == "load.step";
}

NumberSetting range_for_machine(const NumberSetting& setting, const std::string& machine_type) {
  const PluginEntry* machine = find_machine(machine_type);
  const bool speed = std::string(setting.key) == "reference.speed";
  if (!machine || !machine->speed_unit || !has_machine_range(setting)) return setting;
  NumberSetting own = setting;
  own.high = speed ? machine->speed_max : machine->load_max;
  own.low = -own.high;
  own.unit = speed ? machine->speed_unit : machine->load_unit;
  return own;
}

std::string check_plugin_parameters(const Scenario& s) {
  const PluginEntry* machine = find_machine(s.machine.type);
  if (!machine)
    return fmt::format("machine.type must be {} (got {})", fmt::join(machine_types(), ", "),
                       one_line(s.machine.type));
  const PluginEntry* converter = find_converter(s.converter.type);
  if (!converter)
    return fmt::format("converter.type must be {} (got {})", fmt::join(converter_types(), ", "),
                       one_line(s.converter.type));
  if (std::string e = check_table("machine", *machine, s.machine, "[plant] table"); !e.empty())
    return e;
  return check_table("converter", *converter, s.converter, "top-level vdc");
}

std::string check_plugins(const Scenario& s) {
  if (std::string e = check_plugin_parameters(s); !e.empty()) return e;
  const PluginEntry* machine = find_machine(s.machine.type);
  const PluginEntry* converter = find_converter(s.converter.type);
  const PairEntry* pair = find_pair(s.machine.type, s.converter.type);
  if (!pair) {
    std::vector<std::string> supported;
    for (const PairEntry* p : kPairs)
      supported.push_back(fmt::format("{} on {}", p->machine, p->converter));
    return fmt::format("machine {} on converter {} is not supported (supported: {})",
                       s.machine.type, s.converter.type, fmt::join(supported, ", "));
  }
  if (std::find(pair->controllers.begin(), pair->controllers.end(), s.controller_kind) ==
      pair->controllers.end()) {
    std::vector<std::string> defined;
    for (ControllerKind k : pair->controllers) defined.emplace_back(controller_kind_name(k));
    return fmt::format("controller {} is not defined for machine {} on converter {} (defined: {})",
                       controller_kind_name(s.controller_kind), s.machine.type, s.converter.type,
                       fmt::join(defined, ", "));
  }
  if (std::string e = machine->validate(s); !e.empty()) return e;
  return converter->validate(s);
}

nlohmann::json machine_json(const Scenario& s) {
  const PluginEntry* e = find_machine(s.machine.type);
  return {{"type", s.machine.type}, {"parameters", e ? e->parameters_json(s) : nlohmann::json{}}};
}

nlohmann::json converter_json(const Scenario& s) {
  const PluginEntry* e = find_converter(s.converter.type);
  return {{"type", s.converter.type}, {"parameters", e ? e->parameters_json(s) : nlohmann::json{}}};
}

SimulationResult simulate_pair(const Scenario& scenario, TraceSink* sink) {
  const PairEntry* pair = find_pair(scenario.machine.type, scenario.converter.type);
  if (!pair) {
    SimulationResult refused;
    refused.failed = true;
    refused.failure = check_plugins(scenario);
    return refused;
  }
  return pair->simulate(scenario, sink);
}

}  // namespace enmpc::sim
