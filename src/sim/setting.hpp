#pragma once
// One key of a settings table: the run's own ([reference], [load], [limits], ...) or a
// plug-in's ([machine], [plant], [converter], a [[controller]] of one type). The file reader,
// the flags of `enmpc run`, sweeps, Python and docs/scenarios.md all read the same rows, so a
// key means the same and is checked the same everywhere.

#include <cstddef>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace enmpc::sim {

enum class SettingKind : unsigned char {
  kNumber,      // a finite number in [low, high] (or (low, high]); an integer if `integer`
  kChoice,      // one of `allowed`
  kNumberList,  // 1..max_entries numbers, each as kNumber
};

struct Setting {
  const char* key;   // within its table: "speed", "Q", "Rs"
  const char* flag;  // "--speed", or nullptr: a file key (and `--set`) only
  SettingKind kind;
  double low = 0, high = 0;
  bool low_open = false;  // (low, high] rather than [low, high]
  bool integer = false;
  const char* unit = "-";
  std::span<const char* const> allowed{};  // kChoice
  const char* help = "";
  // A key read only in one mode of its plug-in, e.g. "formulation = paper": given in the other
  // mode it is refused (a setting whose meaning depends on a mode is a setting of that mode).
  const char* condition = nullptr;
  std::size_t max_entries = 1;  // kNumberList
};

// The choice of a yes/no key; summary.json writes it as a JSON boolean.
inline constexpr const char* kBooleanChoices[] = {"true", "false"};
constexpr bool is_boolean(const Setting& s) {
  return s.kind == SettingKind::kChoice && s.allowed.data() == kBooleanChoices;
}

// A Setting row of a number key.
constexpr Setting number_setting(const char* key, const char* flag, double low, double high,
                                 bool low_open, bool integer, const char* unit, const char* help) {
  Setting s{key, flag, SettingKind::kNumber};
  s.low = low;
  s.high = high;
  s.low_open = low_open;
  s.integer = integer;
  s.unit = unit;
  s.help = help;
  return s;
}

// A Setting row of a choice key.
constexpr Setting choice_setting(const char* key, const char* flag,
                                 std::span<const char* const> allowed, const char* help) {
  Setting s{key, flag, SettingKind::kChoice};
  s.allowed = allowed;
  s.help = help;
  return s;
}

// A value as given in a file, by a flag or by a sweep.
using SettingValue = std::variant<double, std::string, std::vector<double>>;

// A plug-in a run chooses: its type and the keys given for it. What is not given takes the
// plug-in's default, resolved by the plug-in when the run is checked or built.
struct PluginSettings {
  std::string type;
  std::map<std::string, SettingValue> values;

  bool has(const std::string& key) const { return values.count(key) != 0; }
  std::optional<double> number(const std::string& key) const;
  std::optional<std::string> choice(const std::string& key) const;
  const std::vector<double>* list(const std::string& key) const;
  double number_or(const std::string& key, double fallback) const {
    return number(key).value_or(fallback);
  }
  std::string choice_or(const std::string& key, const std::string& fallback) const {
    return choice(key).value_or(fallback);
  }
  void set(const std::string& key, SettingValue value) { values[key] = std::move(value); }
};

// "" if `value` is allowed for `setting`, else "must be ... (got ...)" naming range and unit.
std::string check_value(const Setting& setting, const SettingValue& value);
// The same for a number's text (a flag), before it is converted; on success `value` holds it.
std::string check_number_text(const Setting& setting, const std::string& text, double& value);
// "[low, high] unit", "1..6", "a, b or c" for help texts.
std::string range_text(const Setting& setting);
// "1, 2 or 3" of a list of names.
std::string alternatives(std::span<const char* const> names);

// The row of `table` with `key`, or nullptr.
const Setting* find_setting(std::span<const Setting> table, const std::string& key);

}  // namespace enmpc::sim
