#include "overrides.hpp"

#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "one_line.hpp"
#include "suggest.hpp"

namespace enmpc::sim {
namespace {

// Numbers separated by commas (a list key's flag value), each checked by `check`.
bool parse_list(const std::string& text, std::vector<double>& values) {
  std::stringstream stream(text);
  std::string item;
  values.clear();
  while (std::getline(stream, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size()) return false;
    values.push_back(x);
  }
  return !values.empty();
}

}  // namespace

std::vector<std::string> keys_of_run(const Scenario& run) {
  std::vector<std::string> keys = {"reference.breakpoints", "load.steps"};
  for (const NumberSetting& s : number_settings())
    if (in_scope(run, s.scope)) keys.push_back(s.key);
  for (const ChoiceSetting& s : choice_settings())
    if (in_scope(run, s.scope)) keys.push_back(s.key);
  return keys;
}

std::vector<std::string> every_key() {
  std::vector<std::string> keys = {"reference.breakpoints", "load.steps"};
  for (const NumberSetting& s : number_settings()) keys.push_back(s.key);
  for (const ChoiceSetting& s : choice_settings()) keys.push_back(s.key);
  return keys;
}

std::vector<const NumberSetting*> numbers_with_flag(const std::string& flag) {
  std::vector<const NumberSetting*> all;
  for (const NumberSetting& s : number_settings())
    if (s.flag && flag == s.flag) all.push_back(&s);
  return all;
}
std::vector<const ChoiceSetting*> choices_with_flag(const std::string& flag) {
  std::vector<const ChoiceSetting*> all;
  for (const ChoiceSetting& s : choice_settings())
    if (s.flag && flag == s.flag) all.push_back(&s);
  return all;
}

namespace {

// Sets a number setting from the text of a flag or of --set in one run.
std::string set_number(Scenario& run, const NumberSetting& s, const std::string& text,
                       const std::string& what) {
  const NumberSetting range = range_for_machine(s, run.machine.type);
  if (s.is_list()) {
    std::vector<double> values;
    if (!parse_list(text, values))
      return fmt::format("{} must be numbers separated by commas, each {} (got {})", what,
                         range_text(range), one_line(text));
    if (values.size() > s.row->max_entries)
      return fmt::format("{} must list 1..{} values (got {})", what, s.row->max_entries,
                         values.size());
    for (double x : values)
      if (std::string e = check_number(range, x); !e.empty()) return fmt::format("{} {}", what, e);
    s.set_list(run, values);
    return {};
  }
  double value = 0;
  if (std::string e = check_number_text(range, text, value); !e.empty())
    return fmt::format("{} {}", what, e);
  s.set(run, value);
  return {};
}

std::string set_choice(Scenario& run, const ChoiceSetting& s, const std::string& text,
                       const std::string& what) {
  if (std::string e = check_choice(s, text); !e.empty()) return fmt::format("{} {}", what, e);
  s.set(run, text);
  return {};
}

}  // namespace

std::string apply_flag(std::vector<Scenario>& runs, const std::string& flag,
                       const std::string& text) {
  const auto numbers = numbers_with_flag(flag);
  const auto choices = choices_with_flag(flag);
  bool applied = false;
  std::set<std::string> owners;
  for (Scenario& run : runs) {
    for (const NumberSetting* s : numbers) {
      if (s->scope.owner) owners.insert(s->scope.owner);
      if (!in_scope(run, s->scope)) continue;
      if (std::string e = set_number(run, *s, text, flag); !e.empty()) return e;
      applied = true;
      break;
    }
    for (const ChoiceSetting* s : choices) {
      if (s->scope.owner) owners.insert(s->scope.owner);
      if (!in_scope(run, s->scope)) continue;
      if (std::string e = set_choice(run, *s, text, flag); !e.empty()) return e;
      applied = true;
      break;
    }
  }
  if (applied) return {};
  std::vector<std::string> types;
  for (const Scenario& run : runs) types.push_back(run.controller.type);
  return fmt::format("{} is a setting of {}: no run here has one (the runs: {} on {})", flag,
                     fmt::join(owners, ", "), fmt::join(types, ", "),
                     runs.empty() ? "" : runs.front().machine.type);
}

std::string apply_setting_text(std::vector<Scenario>& runs, const std::string& key,
                               const std::string& text, const std::string& what) {
  bool known = false, applied = false;
  for (Scenario& run : runs) {
    if (const NumberSetting* s = find_number(key, run)) {
      if (std::string e = set_number(run, *s, text, what); !e.empty()) return e;
      applied = true;
    } else if (const ChoiceSetting* c = find_choice(key, run)) {
      if (std::string e = set_choice(run, *c, text, what); !e.empty()) return e;
      applied = true;
    }
  }
  if (applied) return {};
  known = known_key(key);
  if (!known) {
    // The closest key of the runs' own tables first, else of any plug-in.
    std::string hint;
    for (const Scenario& run : runs)
      if (hint.empty()) hint = did_you_mean(key, keys_of_run(run));
    if (hint.empty()) hint = did_you_mean(key, every_key());
    return fmt::format("{}: {} is no key of any table{} (docs/scenarios.md lists them)", what,
                       one_line(key), hint);
  }
  return fmt::format("{}: {} is not a key of this run's machine, converter or controller", what,
                     one_line(key));
}

}  // namespace enmpc::sim
