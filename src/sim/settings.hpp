#pragma once
// Every setting of a run that a flag or a scenario file can give, in one table: its file key,
// its flag, its unit and allowed range, and how it changes a Scenario. The CLI and the TOML
// reader both use it, so a setting means the same and is checked the same in both places.

#include <span>
#include <string>
#include <vector>

#include "scenario.hpp"

namespace enmpc::sim {

// Which runs a setting applies to.
enum class SettingScope {
  kRun,            // every run of a scenario (plant, reference, load, inverter, limits, metrics)
  kEnmpc,          // runs whose controller is ENMPC ([[controller]] tables with type = "enmpc")
  kEnmpcPaper,     // ENMPC runs with objective (13) (controller.formulation = "paper")
  kEnmpcTradeoff,  // ENMPC runs with the trade-off formulation (formulation = "tradeoff")
  kDtc,            // runs whose controller is DTC (type = "dtc")
  kFoc,            // runs whose controller is FOC (type = "foc")
  kLmpc,           // runs whose controller is the linearised MPC (type = "lmpc")
  kAnyController,  // every [[controller]] table, whatever its type
};

struct NumberSetting {
  const char* key;   // file key: "duration", "reference.speed", "controller.nu", ...
  const char* flag;  // "--speed", or nullptr when only a file can set it
  SettingScope scope;
  double low, high;
  bool low_open;  // (low, high] rather than [low, high]
  bool integer;
  const char* unit;
  const char* help;
  void (*set)(Scenario&, double);
  double (*get)(const Scenario&);
};

struct ChoiceSetting {
  const char* key;
  const char* flag;
  SettingScope scope;
  std::vector<std::string> allowed;
  const char* help;
  void (*set)(Scenario&, const std::string&);
  std::string (*get)(const Scenario&);
};

std::span<const NumberSetting> number_settings();
std::span<const ChoiceSetting> choice_settings();

// "" if `value` is allowed, else "must be ... (got ...)" naming range and unit.
std::string check_number(const NumberSetting& setting, double value);
std::string check_choice(const ChoiceSetting& setting, const std::string& value);
// The same for a flag's text, before it is converted: "abc" is told the range as "1e9" is.
// On success `value` holds the number.
std::string check_number_text(const NumberSetting& setting, const std::string& text, double& value);
// The setting a flag of `enmpc run` sets (also the range of the same flag of rt and bench).
const NumberSetting& number_setting_of_flag(const std::string& flag);
// "[low, high] unit" for help texts.
std::string range_text(const NumberSetting& setting);

// The prediction schedule as step lengths in Ts; "" if usable for `control_horizon`, else why.
std::string check_schedule(const std::vector<int>& steps, int control_horizon);
void set_schedule(EnmpcParams<double>& params, const std::vector<int>& steps);

// Whether a run's controller is in `scope`.
bool in_scope(const Scenario& run, SettingScope scope);
// For a setting of one ENMPC objective (kEnmpcPaper, kEnmpcTradeoff): its formulation's name,
// "paper" or "tradeoff"; else nullptr.
const char* formulation_of(SettingScope scope);

}  // namespace enmpc::sim
