#include "settings.hpp"

#include <cmath>
#include <cstdlib>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "controller_table.hpp"
#include "one_line.hpp"
#include "plugin_registry.hpp"
#include "plugins/machine_plugin.hpp"

namespace enmpc::sim {
namespace {

using S = Scenario;

// The run's own number settings. Lambdas without captures convert to the function pointers.
struct RunNumber {
  const char* key;
  const char* flag;
  double low, high;
  bool low_open, integer;
  const char* unit;
  const char* help;
  void (*set)(Scenario&, double);
  double (*get)(const Scenario&);
};

const RunNumber kRunNumbers[] = {
    {"duration", "--duration", 0, 3600, true, false, "s", "Simulated time",
     [](S& s, double x) { s.duration = x; }, [](const S& s) { return s.duration; }},
    {"vdc", "--vdc", 0, 10000, true, false, "V",
     "DC-link voltage Vdc of eq (9) (active-vector amplitude)", [](S& s, double x) { s.vdc = x; },
     [](const S& s) { return s.vdc; }},
    {"reference.speed", "--speed", -10, 10, false, false, "m/s",
     "Final speed reference w (ramp from 0, then hold)",
     [](S& s, double x) {
       const auto& p = s.reference.points();
       s.reference = ramp_then_hold(x, p.size() == 2 ? p[1].t : 0.2);
     },
     [](const S& s) { return s.reference.points().back().value; }},
    {"reference.ramp_time", "--ramp-time", 0, 100, false, false, "s",
     "Time of the 0 -> speed ramp",
     [](S& s, double x) { s.reference = ramp_then_hold(s.reference.points().back().value, x); },
     [](const S& s) { return s.reference.settled_from(); }},
    {"load.initial", "--load", -5000, 5000, false, false, "N", "Load force F_L before the step",
     [](S& s, double x) { s.load = StepProfile(x, s.load.steps()); },
     [](const S& s) { return s.load.initial(); }},
    {"load.step", "--load-step", -5000, 5000, false, false, "N", "Load force F_L after the step",
     [](S& s, double x) {
       const double t = s.load.steps().empty() ? 0.5 : s.load.steps()[0].t;
       s.load = StepProfile(s.load.initial(), {{t, x}});
     },
     [](const S& s) {
       return s.load.steps().empty() ? s.load.initial() : s.load.steps()[0].value;
     }},
    {"load.step_time", nullptr, 0, 3600, false, false, "s", "Time of the load step",
     [](S& s, double x) {
       const double f = s.load.steps().empty() ? s.load.initial() : s.load.steps()[0].value;
       s.load = StepProfile(s.load.initial(), {{x, f}});
     },
     [](const S& s) { return s.load.steps().empty() ? 0.0 : s.load.steps()[0].t; }},
    {"plant.substeps", "--substeps", 1, 1000, false, true, "-",
     "Plant RK4 sub-steps per control period",
     [](S& s, double x) { s.plant_substeps = static_cast<int>(x); },
     [](const S& s) { return static_cast<double>(s.plant_substeps); }},
    {"limits.flux_max", "--flux-max", 0, 10, true, false, "Wb",
     "Secondary-flux limit (ENMPC and LMPC constraint; checked for every controller)",
     [](S& s, double x) { s.limits.flux_max = x; }, [](const S& s) { return s.limits.flux_max; }},
    {"limits.current_max", "--current-max", 0, 1000, true, false, "A",
     "Primary-current limit (ENMPC and LMPC constraint; checked for every controller)",
     [](S& s, double x) { s.limits.current_max = x; },
     [](const S& s) { return s.limits.current_max; }},
    {"metrics.settle_band", nullptr, 0, 10, true, false, "m/s or rad/s",
     "Settled: the windowed speed error stays within +- this (0.003 m/s on the LIM, 0.15 rad/s "
     "on the rotary machines)",
     [](S& s, double x) { s.settle_band = x; }, [](const S& s) { return s.settle_band; }},
    {"metrics.settle_window", nullptr, 0, 1, false, false, "s",
     "Window over which the speed error is averaged for settling",
     [](S& s, double x) { s.settle_window = x; }, [](const S& s) { return s.settle_window; }},
    {"analysis.steady_from", "--steady-from", 0, 3600, false, false, "s",
     "Start of the steady window of the drive-quality figures; default 0.1 s after the later of "
     "the last reference change and the last load step",
     [](S& s, double x) { s.analysis.steady_from = x; },
     [](const S& s) { return steady_window(s).from; }},
    {"analysis.steady_until", "--steady-until", 0, 3600, false, false, "s",
     "End of the steady window of the drive-quality figures; default the end of the run",
     [](S& s, double x) { s.analysis.steady_until = x; },
     [](const S& s) { return steady_window(s).until; }},
    {"analysis.tracking_band", nullptr, 0, 1e4, true, false, "m/s or rad/s",
     "Tracking: |v - w| stays within +- this after the reference ramp; default 20 % of the "
     "largest |reference|, at least 0.2",
     [](S& s, double x) { s.analysis.tracking_band = x; },
     [](const S& s) { return tracking_band(s); }},
    {"analysis.reverse_travel_max", nullptr, 0, 1e4, false, false, "m or rad",
     "Tracking: the mover gets at most this far behind its start (a reference that never goes "
     "negative)",
     [](S& s, double x) { s.analysis.reverse_travel_max = x; },
     [](const S& s) { return s.analysis.reverse_travel_max; }},
};

const char* table_name(SettingTable t) {
  switch (t) {
    case SettingTable::kMachine:
      return "machine";
    case SettingTable::kPlant:
      return "plant";
    case SettingTable::kConverter:
      return "converter";
    case SettingTable::kController:
      return "controller";
    case SettingTable::kRun:
      break;
  }
  return "";
}

PluginSettings& table_of(Scenario& s, SettingTable t) {
  switch (t) {
    case SettingTable::kMachine:
      return s.machine;
    case SettingTable::kPlant:
      return s.plant;
    case SettingTable::kConverter:
      return s.converter;
    default:
      return s.controller;
  }
}

// The resolved value of a plug-in key of a run.
SettingValue plugin_value(const Scenario& s, SettingTable t, const std::string& key) {
  if (t == SettingTable::kController) {
    const ControllerEntry* e = find_controller(s.controller.type);
    return e ? e->value(s, key) : SettingValue(0.0);
  }
  const nlohmann::json j = t == SettingTable::kMachine ? find_machine(s.machine.type)->nominal_json(s)
                           : t == SettingTable::kPlant ? plant_json(s)
                                                       : converter_json(s)["parameters"];
  if (t == SettingTable::kPlant && key == "rs_scale") return s.plant.number_or("rs_scale", 1.0);
  // "device.e_on" names e_on of the object "device" (a converter's [converter.device]).
  const nlohmann::json* value = &j;
  for (std::size_t from = 0;;) {
    const std::size_t dot = key.find('.', from);
    const std::string part = key.substr(from, dot == std::string::npos ? dot : dot - from);
    if (!value->is_object() || !value->contains(part)) return 0.0;
    value = &(*value)[part];
    if (dot == std::string::npos) break;
    from = dot + 1;
  }
  if (value->is_number()) return value->get<double>();
  if (value->is_string()) return value->get<std::string>();
  return 0.0;
}

struct Views {
  std::vector<NumberSetting> numbers;
  std::vector<ChoiceSetting> choices;

  void add(const Setting& row, SettingTable table, const char* owner) {
    const std::string key = fmt::format("{}.{}", table_name(table), row.key);
    if (row.kind == SettingKind::kChoice) {
      std::vector<std::string> allowed(row.allowed.begin(), row.allowed.end());
      choices.push_back({key, row.flag, {table, owner}, allowed, row.help, &row});
    } else {
      numbers.push_back({key, row.flag, {table, owner}, row.low, row.high, row.low_open,
                         row.integer, row.unit, row.help, &row});
    }
  }
};

const Views& views() {
  static const Views all = [] {
    Views v;
    for (const RunNumber& r : kRunNumbers)
      v.numbers.push_back({r.key, r.flag, {}, r.low, r.high, r.low_open, r.integer, r.unit,
                           r.help, nullptr, r.set, r.get});
    v.choices.push_back(
        {"machine.type", "--machine", {}, machine_types(),
         "Machine of the plant: lim (the paper's LIM, the default) or another of "
         "docs/machines.md; its parameters are the [machine] table, the plant's deviations "
         "from it the [plant] table",
         nullptr, [](S& s, const std::string& x) { select_machine(s, x); },
         [](const S& s) { return s.machine.type; }});
    v.choices.push_back({"converter.type", "--converter", {}, converter_types(),
                         "Converter driving it: 2l (the paper's two-level inverter, the default) "
                         "or another of docs/converters.md; its parameters are the [converter] "
                         "table",
                         nullptr,
                         [](S& s, const std::string& x) {
                           if (x != s.converter.type) s.converter = {x, {}};
                         },
                         [](const S& s) { return s.converter.type; }});
    for (const MachineEntry& m : machine_entries()) {
      for (const Setting& row : m.settings) v.add(row, SettingTable::kMachine, m.type);
      // The plant deviates in numbers; a choice (the PMSM's variant) picks the machine itself.
      for (const Setting& row : m.settings)
        if (row.kind != SettingKind::kChoice) v.add(row, SettingTable::kPlant, m.type);
      if (m.has_rs_scale) {
        v.add(kRsScale, SettingTable::kPlant, m.type);
        v.numbers.back().flag = "--rs-scale";
      }
    }
    for (const ConverterEntry& c : converter_entries())
      for (const Setting& row : c.settings) v.add(row, SettingTable::kConverter, c.type);
    for (const ControllerEntry* c : controller_entries())
      for (const Setting& row : c->settings) v.add(row, SettingTable::kController, c->type);
    return v;
  }();
  return all;
}

}  // namespace

void NumberSetting::set(Scenario& run, double value) const {
  if (run_set) return run_set(run, value);
  table_of(run, scope.table).set(short_key(), value);
}

void NumberSetting::set_list(Scenario& run, const std::vector<double>& values) const {
  if (run_set || values.size() == 1) return set(run, values.front());
  table_of(run, scope.table).set(short_key(), values);
}

double NumberSetting::get(const Scenario& run) const {
  if (run_get) return run_get(run);
  const SettingValue v = plugin_value(run, scope.table, short_key());
  if (const double* x = std::get_if<double>(&v)) return *x;
  if (const auto* list = std::get_if<std::vector<double>>(&v); list && !list->empty())
    return list->front();
  return 0;
}

std::string NumberSetting::get_text(const Scenario& run) const {
  if (run_get) return fmt::format("{}", run_get(run));
  const SettingValue v = plugin_value(run, scope.table, short_key());
  if (const auto* list = std::get_if<std::vector<double>>(&v))
    return fmt::format("{}", fmt::join(*list, ", "));
  return fmt::format("{}", get(run));
}

std::string NumberSetting::short_key() const {
  return row ? row->key : key;
}

void ChoiceSetting::set(Scenario& run, const std::string& value) const {
  if (run_set) return run_set(run, value);
  table_of(run, scope.table).set(short_key(), value);
}

std::string ChoiceSetting::get(const Scenario& run) const {
  if (run_get) return run_get(run);
  const SettingValue v = plugin_value(run, scope.table, short_key());
  const std::string* x = std::get_if<std::string>(&v);
  return x ? *x : std::string();
}

std::string ChoiceSetting::short_key() const {
  return row ? row->key : key;
}

std::span<const NumberSetting> number_settings() {
  return views().numbers;
}
std::span<const ChoiceSetting> choice_settings() {
  return views().choices;
}

bool in_scope(const Scenario& run, const SettingScope& scope) {
  switch (scope.table) {
    case SettingTable::kRun:
      return true;
    case SettingTable::kMachine:
    case SettingTable::kPlant:
      return run.machine.type == scope.owner;
    case SettingTable::kConverter:
      return run.converter.type == scope.owner;
    case SettingTable::kController:
      return run.controller.type == scope.owner;
  }
  return false;
}

const NumberSetting* find_number(const std::string& key, const Scenario& run) {
  for (const NumberSetting& s : number_settings())
    if (key == s.key && in_scope(run, s.scope)) return &s;
  return nullptr;
}

const ChoiceSetting* find_choice(const std::string& key, const Scenario& run) {
  for (const ChoiceSetting& s : choice_settings())
    if (key == s.key && in_scope(run, s.scope)) return &s;
  return nullptr;
}

const NumberSetting& number_setting_of_flag(const std::string& flag) {
  for (const NumberSetting& s : number_settings())
    if (s.flag && flag == s.flag) return s;
  std::abort();  // a programming error: no setting has the flag
}

const NumberSetting& number_setting_of_key(const std::string& key, const std::string& owner) {
  for (const NumberSetting& s : number_settings())
    if (key == s.key && s.scope.owner && owner == s.scope.owner) return s;
  std::abort();  // a programming error: the plug-in has no such key
}

bool known_key(const std::string& key) {
  for (const NumberSetting& s : number_settings())
    if (key == s.key) return true;
  for (const ChoiceSetting& s : choice_settings())
    if (key == s.key) return true;
  return false;
}

namespace {

Setting row_of(const NumberSetting& s) {
  Setting row = s.row ? *s.row : Setting{"", nullptr, SettingKind::kNumber};
  row.kind = SettingKind::kNumber;
  row.low = s.low;
  row.high = s.high;
  row.low_open = s.low_open;
  row.integer = s.integer;
  row.unit = s.unit;
  return row;
}

}  // namespace

std::string range_text(const NumberSetting& s) {
  return range_text(row_of(s));
}

std::string check_number(const NumberSetting& s, double value) {
  return check_value(row_of(s), value);
}

std::string check_number_text(const NumberSetting& s, const std::string& text, double& value) {
  return check_number_text(row_of(s), text, value);
}

std::string check_choice(const ChoiceSetting& s, const std::string& value) {
  for (const std::string& allowed : s.allowed)
    if (value == allowed) return {};
  std::string list;
  for (std::size_t i = 0; i < s.allowed.size(); ++i)
    list += (i == 0 ? "" : i + 1 == s.allowed.size() ? " or " : ", ") + s.allowed[i];
  return fmt::format("must be {} (got {})", list, one_line(value));
}

bool has_machine_range(const NumberSetting& setting) {
  return setting.key == "reference.speed" || setting.key == "load.initial" ||
         setting.key == "load.step";
}

NumberSetting range_for_machine(const NumberSetting& setting, const std::string& machine_type) {
  const MachineEntry* machine = find_machine(machine_type);
  if (!machine || !has_machine_range(setting)) return setting;
  const bool speed = setting.key == "reference.speed";
  NumberSetting own = setting;
  own.high = speed ? machine->speed_max : machine->load_max;
  own.low = -own.high;
  own.unit = speed ? machine->speed_unit : machine->load_unit;
  return own;
}

}  // namespace enmpc::sim
