#include "plugin_registry.hpp"

#include <array>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "controller_table.hpp"
#include "one_line.hpp"
#include "plugins/converter_list.hpp"
#include "plugins/machine_list.hpp"
#include "suggest.hpp"

namespace enmpc::sim {
namespace {

template <MachinePlugin P>
constexpr MachineEntry machine_entry() {
  return {P::kType,
          P::kDescription,
          P::kUnits.speed,
          P::kUnits.speed_max,
          P::kUnits.load,
          P::kUnits.load_max,
          P::kUnits.load_name,
          P::kUnits.position,
          P::kFluxName,
          P::Model::kFluxLimited,
          true,
          P::settings(),
          [](const Scenario& s) -> std::string {
            if (std::string e = P::check(nominal_parameters<P>(s)); !e.empty())
              return fmt::format("machine {}: {}", P::kType, e);
            if (std::string e = P::check(plant_parameters<P>(s)); !e.empty())
              return fmt::format("plant parameters: {}", e);
            return {};
          },
          [](const Scenario& s) { return P::parameters_json(s.machine, plant_parameters<P>(s)); },
          [](const Scenario& s) { return P::parameters_json(s.machine, nominal_parameters<P>(s)); },
          P::experiment,
          [](const Scenario& s) { return P::rated_current(nominal_parameters<P>(s)); },
          [](const Scenario& s) { return P::harmonic_inductance(nominal_parameters<P>(s)); }};
}

template <ConverterPlugin P>
constexpr ConverterEntry converter_entry() {
  return {P::kType,
          P::kDescription,
          HasNeutralPoint<typename P::Model>,
          P::settings(),
          [](const Scenario& s) -> std::string {
            if (std::string e = P::check(P::parameters(s)); !e.empty())
              return fmt::format("converter {}: {}", P::kType, e);
            return {};
          },
          [](const Scenario& s) { return P::parameters_json(P::parameters(s)); }};
}

constexpr std::array<MachineEntry, MachinePlugins::kSize> kMachines = [] {
  std::array<MachineEntry, MachinePlugins::kSize> all{};
  std::size_t i = 0;
  MachinePlugins::for_each([&]<class P>() { all[i++] = machine_entry<P>(); });
  return all;
}();

constexpr std::array<ConverterEntry, ConverterPlugins::kSize> kConverters = [] {
  std::array<ConverterEntry, ConverterPlugins::kSize> all{};
  std::size_t i = 0;
  ConverterPlugins::for_each([&]<class P>() { all[i++] = converter_entry<P>(); });
  return all;
}();

std::string key_list(std::span<const Setting> settings, bool with_rs_scale) {
  std::vector<std::string> keys;
  for (const Setting& s : settings) keys.emplace_back(s.key);
  if (with_rs_scale) keys.emplace_back(kRsScale.key);
  return fmt::format("{}", fmt::join(keys, ", "));
}

// The keys given in one of the run's plug-in tables against that plug-in's rows.
std::string check_table(const char* table, const char* type, std::span<const Setting> settings,
                        const PluginSettings& given, bool with_rs_scale) {
  for (const auto& [key, value] : given.values) {
    const Setting* s = find_setting(settings, key);
    if (s && with_rs_scale && s->kind == SettingKind::kChoice) s = nullptr;  // [plant]: numbers
    if (!s && with_rs_scale && key == kRsScale.key) s = &kRsScale;
    if (!s) {
      const std::string keys = key_list(settings, with_rs_scale);
      std::vector<std::string> names;
      for (const Setting& row : settings) names.emplace_back(row.key);
      if (with_rs_scale) names.emplace_back(kRsScale.key);
      return fmt::format("{}.{} is not a parameter of {} {}{} ({})", table, one_line(key),
                         std::string(table) == "plant" ? "machine" : table, type,
                         did_you_mean(key, names),
                         keys.empty() ? "it has none" : fmt::format("its parameters: {}", keys));
    }
    if (std::string e = check_value(*s, value); !e.empty())
      return fmt::format("{}.{} {}", table, key, e);
  }
  return {};
}

}  // namespace

std::span<const MachineEntry> machine_entries() {
  return kMachines;
}
std::span<const ConverterEntry> converter_entries() {
  return kConverters;
}

const MachineEntry* find_machine(const std::string& type) {
  for (const MachineEntry& e : kMachines)
    if (type == e.type) return &e;
  return nullptr;
}
const ConverterEntry* find_converter(const std::string& type) {
  for (const ConverterEntry& e : kConverters)
    if (type == e.type) return &e;
  return nullptr;
}

std::vector<std::string> machine_types() {
  std::vector<std::string> types;
  for (const MachineEntry& e : kMachines) types.emplace_back(e.type);
  return types;
}
std::vector<std::string> converter_types() {
  std::vector<std::string> types;
  for (const ConverterEntry& e : kConverters) types.emplace_back(e.type);
  return types;
}

void select_machine(Scenario& run, const std::string& type) {
  if (type == run.machine.type) return;
  run.machine = {type, {}};
  run.plant = {"", {}};
  if (const MachineEntry* e = find_machine(type)) e->experiment(run);
}

bool has_neutral_point(const Scenario& s) {
  const ConverterEntry* e = find_converter(s.converter.type);
  return e && e->neutral_point;
}

const Setting* find_plugin_setting(const Scenario& run, const std::string& table,
                                   const std::string& key) {
  if (table == "machine" || table == "plant") {
    const MachineEntry* e = find_machine(run.machine.type);
    if (!e) return nullptr;
    if (table == "plant" && key == kRsScale.key) return &kRsScale;
    const Setting* s = find_setting(e->settings, key);
    // The plant deviates in numbers; a choice (the PMSM's variant) picks the machine itself.
    if (s && table == "plant" && s->kind == SettingKind::kChoice) return nullptr;
    return s;
  }
  if (table == "converter") {
    const ConverterEntry* e = find_converter(run.converter.type);
    return e ? find_setting(e->settings, key) : nullptr;
  }
  if (table == "controller") {
    const ControllerEntry* e = find_controller(run.controller.type);
    return e ? find_setting(e->settings, key) : nullptr;
  }
  return nullptr;
}

std::string check_plugin_tables(const Scenario& s) {
  const MachineEntry* machine = find_machine(s.machine.type);
  if (!machine)
    return fmt::format("machine.type must be {} (got {})", fmt::join(machine_types(), ", "),
                       one_line(s.machine.type));
  const ConverterEntry* converter = find_converter(s.converter.type);
  if (!converter)
    return fmt::format("converter.type must be {} (got {})", fmt::join(converter_types(), ", "),
                       one_line(s.converter.type));
  const ControllerEntry* controller = find_controller(s.controller.type);
  if (!controller)
    return fmt::format("controller type must be {} (got {})", fmt::join(controller_types(), ", "),
                       one_line(s.controller.type));
  if (std::string e = check_table("machine", machine->type, machine->settings, s.machine, false);
      !e.empty())
    return e;
  if (std::string e = check_table("plant", machine->type, machine->settings, s.plant, true);
      !e.empty())
    return e;
  if (std::string e =
          check_table("converter", converter->type, converter->settings, s.converter, false);
      !e.empty())
    return e;
  return check_table("controller", controller->type, controller->settings, s.controller, false);
}

std::string check_plugins(const Scenario& s) {
  if (std::string e = check_plugin_tables(s); !e.empty()) return e;
  if (std::string e = find_machine(s.machine.type)->check(s); !e.empty()) return e;
  if (std::string e = find_converter(s.converter.type)->check(s); !e.empty()) return e;
  return find_controller(s.controller.type)->check(s);
}

nlohmann::json machine_json(const Scenario& s) {
  const MachineEntry* e = find_machine(s.machine.type);
  return {{"type", s.machine.type}, {"parameters", e ? e->plant_json(s) : nlohmann::json{}}};
}

nlohmann::json converter_json(const Scenario& s) {
  const ConverterEntry* e = find_converter(s.converter.type);
  return {{"type", s.converter.type}, {"parameters", e ? e->parameters_json(s) : nlohmann::json{}}};
}

nlohmann::json plant_json(const Scenario& s) {
  const MachineEntry* e = find_machine(s.machine.type);
  return e ? e->plant_json(s) : nlohmann::json{};
}

std::optional<double> nominal_machine_number(const Scenario& s, const std::string& key) {
  const MachineEntry* e = find_machine(s.machine.type);
  if (!e) return std::nullopt;
  const nlohmann::json j = e->nominal_json(s);
  if (!j.contains(key) || !j[key].is_number()) return std::nullopt;
  return j[key].get<double>();
}

}  // namespace enmpc::sim
