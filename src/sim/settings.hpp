#pragma once
// Every setting a flag, a scenario file, a sweep or Python can give, in one view: the run's own
// settings (the table of settings.cpp) and the keys of every plug-in (machines, converters,
// controllers: their own tables), each with its full file key ("duration", "reference.speed",
// "machine.Rs", "plant.rs_scale", "converter.capacitance", "controller.Q"), its flag, unit and
// range, and how it changes a Scenario. A key means the same and is checked the same everywhere.

#include <span>
#include <string>
#include <vector>

#include "scenario.hpp"

namespace enmpc::sim {

// Which table a setting belongs to, and for a plug-in's table which plug-in owns it.
enum class SettingTable { kRun, kMachine, kPlant, kConverter, kController };
struct SettingScope {
  SettingTable table = SettingTable::kRun;
  const char* owner = nullptr;  // the plug-in's type ("enmpc", "pmsm"); nullptr for kRun
};

struct NumberSetting {
  std::string key;   // full file key
  const char* flag;  // "--speed", or nullptr when only a file (or --set) can set it
  SettingScope scope;
  double low, high;
  bool low_open;  // (low, high] rather than [low, high]
  bool integer;
  const char* unit;
  const char* help;
  const Setting* row = nullptr;  // the plug-in's row (nullptr for the run's own settings)
  void (*run_set)(Scenario&, double) = nullptr;
  double (*run_get)(const Scenario&) = nullptr;

  void set(Scenario& run, double value) const;
  // A list key (kNumberList rows: controller.pj, controller.schedule) given several values.
  void set_list(Scenario& run, const std::vector<double>& values) const;
  bool is_list() const { return row && row->kind == SettingKind::kNumberList; }
  // The value the run resolves to (the plug-in's default where not given).
  double get(const Scenario& run) const;
  // The same as text: a list key's whole list, "1, 1, 4, 4".
  std::string get_text(const Scenario& run) const;
  std::string short_key() const;  // within its table: "Q"
};

struct ChoiceSetting {
  std::string key;
  const char* flag;
  SettingScope scope;
  std::vector<std::string> allowed;
  const char* help;
  const Setting* row = nullptr;
  void (*run_set)(Scenario&, const std::string&) = nullptr;
  std::string (*run_get)(const Scenario&) = nullptr;

  void set(Scenario& run, const std::string& value) const;
  std::string get(const Scenario& run) const;
  std::string short_key() const;
};

std::span<const NumberSetting> number_settings();
std::span<const ChoiceSetting> choice_settings();

// The number / choice key `key` of `run` (its own, or of one of its plug-ins), or nullptr.
const NumberSetting* find_number(const std::string& key, const Scenario& run);
const ChoiceSetting* find_choice(const std::string& key, const Scenario& run);
// The setting with `flag` (the first owner's where several share it), or with full `key` of
// plug-in `owner`: a programming error (abort) if there is none.
const NumberSetting& number_setting_of_flag(const std::string& flag);
const NumberSetting& number_setting_of_key(const std::string& key, const std::string& owner);
// Whether any plug-in (or the run) has a key of that name.
bool known_key(const std::string& key);

// "" if `value` is allowed, else "must be ... (got ...)" naming range and unit.
std::string check_number(const NumberSetting& setting, double value);
std::string check_choice(const ChoiceSetting& setting, const std::string& value);
// The same for a flag's text, before it is converted: "abc" is told the range as "1e9" is.
// On success `value` holds the number.
std::string check_number_text(const NumberSetting& setting, const std::string& text, double& value);
// "[low, high] unit" for help texts.
std::string range_text(const NumberSetting& setting);

// `setting` (reference.speed, load.initial, load.step; any other is returned unchanged) with
// the range and unit of machine `machine_type`.
NumberSetting range_for_machine(const NumberSetting& setting, const std::string& machine_type);
// True for the settings whose range is the machine's (those three).
bool has_machine_range(const NumberSetting& setting);

// Whether a setting of `scope` is one of `run`'s.
bool in_scope(const Scenario& run, const SettingScope& scope);

}  // namespace enmpc::sim
