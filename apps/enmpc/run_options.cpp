#include "run_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "flag_checks.hpp"
#include "sim/controller_table.hpp"
#include "sim/one_line.hpp"
#include "sim/plugin_registry.hpp"
#include "sim/overrides.hpp"
#include "sim/settings.hpp"

namespace enmpc::app {
namespace {

bool given(const RunOptions& o, const std::string& flag) {
  auto it = o.options.find(flag);
  return it != o.options.end() && it->second->count() > 0;
}

// The --help group of a setting: its plug-in's, or the run's.
std::string group_of(const sim::SettingScope& scope) {
  switch (scope.table) {
    case sim::SettingTable::kRun:
      return "Experiment";
    case sim::SettingTable::kMachine:
    case sim::SettingTable::kPlant:
      return "Machine and plant";
    case sim::SettingTable::kConverter:
      return "Converter";
    case sim::SettingTable::kController: {
      std::string name = scope.owner;
      for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      return name;
    }
  }
  return "Experiment";
}

// The default scenario with the plug-in of `scope`, to show a setting's default.
sim::Scenario defaults_for(const sim::SettingScope& scope) {
  sim::Scenario s;
  if (scope.table == sim::SettingTable::kController) s.controller = {scope.owner, {}};
  if (scope.table == sim::SettingTable::kConverter) s.converter = {scope.owner, {}};
  if (scope.table == sim::SettingTable::kMachine || scope.table == sim::SettingTable::kPlant)
    sim::select_machine(s, scope.owner);
  return s;
}

// "controller.nu of enmpc, lmpc", or "controller.Ts of enmpc, controller.period of dtc" where the
// owners name their keys differently.
std::string owners_text(const std::vector<std::pair<std::string, std::string>>& key_owner) {
  std::vector<std::pair<std::string, std::vector<std::string>>> by_key;
  for (const auto& [key, owner] : key_owner) {
    // Init-capture: clang 14 cannot capture a structured binding.
    auto it = std::find_if(by_key.begin(), by_key.end(),
                           [&wanted = key](const auto& e) { return e.first == wanted; });
    if (it == by_key.end()) {
      by_key.push_back({key, {}});
      it = by_key.end() - 1;
    }
    if (!owner.empty()) it->second.push_back(owner);
  }
  std::vector<std::string> parts;
  for (const auto& [key, owners] : by_key)
    parts.push_back(owners.empty() ? key : fmt::format("{} of {}", key, fmt::join(owners, ", ")));
  return fmt::format("{}", fmt::join(parts, ", "));
}

// Whether all of `text` is a number (strtod reads it to the end).
bool is_number(const std::string& text) {
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size();
}

// "enmpc, dtc, foc or lmpc".
std::string controller_alternatives() {
  const std::vector<std::string> types = sim::controller_types();
  std::vector<const char*> names;
  for (const std::string& t : types) names.push_back(t.c_str());
  return sim::alternatives(names);
}

}  // namespace

void add_run_options(CLI::App& cmd, RunOptions& o) {
  cmd.add_option("scenario", o.scenario_file,
                 "Scenario file (TOML, see scenarios/ and docs/scenarios.md); flags override it. "
                 "Without it: the paper's 2 m/s experiment with ENMPC");
  const std::string output = "Output";
  cmd.add_option("--out", o.out,
                 "Folder for the results, replaced whole by each run (it must be new, empty or "
                 "hold earlier results only)")
      ->capture_default_str()
      ->group(output);
  cmd.add_flag("--quiet", o.quiet, "Print nothing but errors")->group(output);
  o.options["--trace-every"] =
      cmd.add_option("--trace-every", o.trace_every,
                     "Write every N-th control step to trace.csv, in 1..1000000000 (switching.csv "
                     "and summary.json always use every step)")
          ->capture_default_str()
          ->type_name("INT")
          ->check(integer_check("--trace-every", 1, 1e9))
          ->group(output);
  cmd.add_option("--format", o.format,
                 "Trace file: csv (trace.csv) or mat (results.mat, MATLAB v5: structs trace and "
                 "summary; see docs/EMBEDDED.md)")
      ->capture_default_str()
      ->group(output);
  cmd.add_flag("--no-trace", o.no_trace,
               "Write neither trace.csv nor switching.csv, only summary.json (and the "
               "comparison)")
      ->group(output);
  cmd.add_flag("--plot", o.plot,
               "Also draw the figures (PNG and SVG, into OUT/figures) with gnuplot, if installed")
      ->group(output);
  o.options["--controller"] =
      cmd.add_option("--controller", o.controller,
                     fmt::format("Controller of the default experiment (no scenario file): {}",
                                 controller_alternatives()))
          ->capture_default_str()
          ->group("Experiment");

  // One option per flag of the settings tables; a flag several plug-ins share (--nu of ENMPC
  // and LMPC) is one option that sets the key of whichever the run has.
  std::set<std::string> declared;
  const auto declare = [&](const std::string& flag, const char* help,
                           const sim::SettingScope& scope, const std::string& shown,
                           const std::string& range, const sim::NumberSetting* number) {
    if (!declared.insert(flag).second) return;
    std::vector<std::string> owners;
    std::vector<std::pair<std::string, std::string>> key_owner;
    std::string groups;
    const bool machines = scope.table == sim::SettingTable::kMachine ||
                          scope.table == sim::SettingTable::kPlant;
    const auto add_owner = [&](const std::string& own_key, const char* owner) {
      const std::string name = owner && !machines ? owner : "";
      if (std::find(key_owner.begin(), key_owner.end(), std::pair(own_key, name)) ==
          key_owner.end())
        key_owner.emplace_back(own_key, name);
      if (owner && std::find(owners.begin(), owners.end(), owner) == owners.end())
        owners.emplace_back(owner);
    };
    for (const sim::NumberSetting* s : sim::numbers_with_flag(flag)) add_owner(s->key, s->scope.owner);
    for (const sim::ChoiceSetting* s : sim::choices_with_flag(flag)) add_owner(s->key, s->scope.owner);
    groups = owners.size() > 1 && !machines
                 ? fmt::format("{}", fmt::join(owners, ", "))
                 : group_of(scope);
    if (owners.size() > 1 && !machines)
      for (char& c : groups) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    std::string& value = o.values[flag];
    value = shown;
    CLI::Option* option = cmd.add_option(
        flag, value,
        fmt::format("{}{} (file key {})", help, range.empty() ? "" : ", in " + range,
                    owners_text(key_owner)));
    option->capture_default_str()->group(groups);
    if (number && !number->is_list()) option->type_name(number->integer ? "INT" : "FLOAT")->check(number_check(*number));
    if (number && number->is_list()) option->type_name("LIST");
    o.options[flag] = option;
  };
  for (const sim::NumberSetting& s : sim::number_settings()) {
    if (!s.flag) continue;
    const sim::Scenario d = defaults_for(s.scope);
    declare(s.flag, s.help, s.scope, fmt::format("{}", s.get(d)), sim::range_text(s), &s);
  }
  for (const sim::ChoiceSetting& s : sim::choice_settings()) {
    if (!s.flag) continue;
    const sim::Scenario d = defaults_for(s.scope);
    std::string allowed;
    for (std::size_t i = 0; i < s.allowed.size(); ++i)
      allowed += (i == 0 ? "" : i + 1 == s.allowed.size() ? " or " : ", ") + s.allowed[i];
    declare(s.flag, s.help, s.scope, s.get(d), allowed, nullptr);
  }
  o.options["--set"] =
      cmd.add_option("--set", o.sets,
                     "KEY=VALUE: any key of a scenario file (docs/scenarios.md), e.g. "
                     "controller.speed_kp=300 or machine.Rs=0.5; a list as 1,1,4,4; applied after "
                     "the other flags, to every run that has the key; repeatable")
          ->type_name("KEY=VALUE")
          ->group("Any key");
  cmd.add_flag("--true-flux", o.true_flux,
               "Give ENMPC (or LMPC) the true secondary flux instead of the eq (15) estimate "
               "(file key controller.flux_source = \"true\")")
      ->group("ENMPC, LMPC");
}

std::string runs_from(const RunOptions& o, sim::ScenarioFile& file) {
  // Check every given number flag's text before reading anything, so a bad flag is named as a
  // flag. Speeds and loads in the units of the machine (--machine, else the LIM's); with a
  // scenario file that names its own machine they are checked once it is read (below).
  const std::string flag_machine = given(o, "--machine") ? o.values.at("--machine") : "lim";
  // A flag several plug-ins share (--nu of ENMPC and LMPC) has each owner's range: here only
  // that its text is a number; the range of the run's own is checked where it is applied.
  for (const sim::NumberSetting& s : sim::number_settings())
    if (s.flag && given(o, s.flag) && !s.is_list()) {
      if (!o.scenario_file.empty() && !given(o, "--machine") && sim::has_machine_range(s)) continue;
      double value = 0;
      const sim::NumberSetting range = sim::range_for_machine(s, flag_machine);
      const std::string& text = o.values.at(s.flag);
      std::string e = sim::check_number_text(range, text, value);
      if (sim::numbers_with_flag(s.flag).size() > 1 && std::isfinite(value) && is_number(text))
        e.clear();  // a number: its range is the run's controller's, checked when applied
      if (!e.empty()) return fmt::format("{} {}", s.flag, e);
    }
  for (const sim::ChoiceSetting& s : sim::choice_settings())
    if (s.flag && given(o, s.flag))
      if (std::string e = sim::check_choice(s, o.values.at(s.flag)); !e.empty())
        return fmt::format("{} {}", s.flag, e);
  if (o.out.empty()) return "--out must name a folder";
  const bool controller_given = given(o, "--controller");
  const sim::ControllerEntry* controller = sim::find_controller(o.controller);
  if (controller_given && !controller)
    return fmt::format("--controller must be {} (got {})", controller_alternatives(),
                       sim::one_line(o.controller));
  if (controller_given && !o.scenario_file.empty())
    return "--controller selects the default experiment's controller; a scenario file names its "
           "own in [[controller]] tables";
  if (o.trace_every < 1 || o.trace_every > 1'000'000'000)
    return fmt::format("--trace-every must be an integer in 1..1000000000 (got {})", o.trace_every);
  if (o.no_trace && o.plot) return "--plot draws from trace.csv: it cannot go with --no-trace";
  if (o.format != "csv" && o.format != "mat")
    return fmt::format("--format must be csv or mat (got {})", o.format);
  if (o.format == "mat" && o.plot)
    return "--plot draws from trace.csv: it cannot go with --format mat";
  for (const std::string& set : o.sets)
    if (set.find('=') == std::string::npos || set.front() == '=')
      return fmt::format("--set must be KEY=VALUE, e.g. controller.speed_kp=300 (got {})",
                         sim::one_line(set));

  if (o.scenario_file.empty()) {
    file = {};
    file.name = "run";
    file.title = "ENMPC, the paper's high-speed experiment unless flags say otherwise";
    file.runs.push_back(sim::Scenario{});
    file.runs.back().name = "run";
    if (controller_given) {
      sim::Scenario& run = file.runs.back();
      run.controller = {controller->type, {}};
      run.label = controller->label;
      file.title = fmt::format("{}, the paper's high-speed experiment unless flags say otherwise",
                               run.label);
    }
  } else {
    std::string error;
    if (!sim::load_scenario_file(o.scenario_file, file, error)) return error;
  }

  // The machine and the converter first: the machine sets the units of speeds and loads and
  // its own experiment, which the other flags override.
  for (const char* first : {"--machine", "--converter"})
    if (given(o, first))
      if (std::string e = sim::apply_flag(file.runs, first, o.values.at(first)); !e.empty()) return e;
  std::set<std::string> done = {"--machine", "--converter"};
  for (const sim::ChoiceSetting& s : sim::choice_settings())
    if (s.flag && given(o, s.flag) && done.insert(s.flag).second)
      if (std::string e = sim::apply_flag(file.runs, s.flag, o.values.at(s.flag)); !e.empty()) return e;
  for (const sim::NumberSetting& s : sim::number_settings())
    if (s.flag && given(o, s.flag) && done.insert(s.flag).second)
      if (std::string e = sim::apply_flag(file.runs, s.flag, o.values.at(s.flag)); !e.empty()) return e;
  for (const std::string& set : o.sets) {
    const std::size_t at = set.find('=');
    if (std::string e = sim::apply_setting_text(file.runs, set.substr(0, at), set.substr(at + 1),
                                           "--set " + sim::one_line(set.substr(0, at)));
        !e.empty())
      return e;
  }
  if (o.true_flux)
    if (std::string e = sim::apply_setting_text(file.runs, "controller.flux_source", "true",
                                           "--true-flux");
        !e.empty())
      return e;
  for (const sim::Scenario& run : file.runs)
    if (std::string e = sim::validate(run); !e.empty())
      return fmt::format("{}{}", o.scenario_file.empty() ? "" : o.scenario_file + ": ", e);
  // A MAT v5 file cannot be appended to, so --format mat holds the kept rows in memory until the
  // end (about 240 B a row with matio's copy): bounded here, as CSV is bounded by streaming.
  constexpr long kMatMaxRows = 500'000;
  if (o.format == "mat" && !o.no_trace)
    for (const sim::Scenario& run : file.runs) {
      const long rows = (sim::step_count(run) + o.trace_every - 1) / o.trace_every;
      if (rows > kMatMaxRows)
        return fmt::format(
            "--format mat keeps the trace in memory: at most {} rows (got {} for {}); raise "
            "--trace-every, give --no-trace or use --format csv",
            kMatMaxRows, rows, sim::one_line(run.label));
    }
  return {};
}

}  // namespace enmpc::app
