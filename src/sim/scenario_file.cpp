#include "scenario_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "controller_table.hpp"
#include "input_limits.hpp"
#include "one_line.hpp"
#include "overrides.hpp"
#include "plugin_registry.hpp"
#include "scenario_table.hpp"
#include "settings.hpp"
#include "suggest.hpp"
#include "writers.hpp"

namespace enmpc::sim {
namespace {

// Raised inside the reader, turned into the one-line message at its edge.
struct Problem {
  std::string message;
};

std::string where(const std::string& source, const toml::node& node) {
  return fmt::format("{}:{}", source, node.source().begin.line);
}

[[noreturn]] void fail(const std::string& source, const toml::node& node, const std::string& key,
                       const std::string& what) {
  // `what` may echo a string from the file, line breaks and all.
  throw Problem{one_line(fmt::format("{}: {}: {}", where(source, node), key, what))};
}

std::string alternatives_of(const std::vector<std::string>& names) {
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i)
    list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return list;
}

double number_of(const std::string& source, const toml::node& node, const std::string& key) {
  if (auto i = node.value_exact<int64_t>()) return static_cast<double>(*i);
  if (auto d = node.value_exact<double>()) return *d;
  fail(source, node, key, "must be a number");
}

// `duration = "1 s"`: the unit is implied; say which, and the range, as --set does.
[[noreturn]] void not_a_number(const std::string& source, const toml::node& node,
                               const std::string& key, bool integer, const std::string& range) {
  const auto text = node.value_exact<std::string>();
  fail(source, node, key,
       fmt::format("must be {} in {}, without quotes (got {})",
                   integer ? "an integer" : "a finite number", range,
                   text ? fmt::format("the string \"{}\"", *text) : "a non-number"));
}

// A value of a plug-in key as the file gives it: a number, a string (true/false for a
// yes/no key), or a list of numbers where the key takes one.
SettingValue plugin_value_of(const std::string& source, const toml::node& node,
                             const std::string& key, const Setting& row) {
  switch (row.kind) {
    case SettingKind::kNumber: {
      if (!node.is_number()) not_a_number(source, node, key, row.integer, range_text(row));
      if (row.integer && !node.is_integer()) fail(source, node, key, "must be an integer");
      return number_of(source, node, key);
    }
    case SettingKind::kChoice: {
      if (auto b = node.value_exact<bool>()) return std::string(*b ? "true" : "false");
      if (auto text = node.value_exact<std::string>()) return *text;
      fail(source, node, key, "must be a string");
    }
    case SettingKind::kNumberList: {
      const toml::array* list = node.as_array();
      if (!list) {
        if (row.integer && !node.is_integer()) fail(source, node, key, "must be an integer");
        return number_of(source, node, key);
      }
      if (list->empty() || list->size() > row.max_entries)
        fail(source, node, key,
             fmt::format("must list 1..{} values (got {})", row.max_entries, list->size()));
      std::vector<double> values;
      for (const toml::node& item : *list) {
        if (row.integer && !item.is_integer()) fail(source, item, key, "must list integers");
        values.push_back(number_of(source, item, key));
      }
      return values;
    }
  }
  fail(source, node, key, "is not a setting");
}

// [time, value] pairs: times in [0, 3600] s, values within the range of the setting
// `value_key` (reference.speed for the reference, load.initial for the load).
std::vector<Breakpoint> pairs_of(const std::string& source, const toml::node& node,
                                 const std::string& key, const char* value_key,
                                 const Scenario& run) {
  // In the units of the run's machine (its [machine] table is read first).
  const NumberSetting range = range_for_machine(*find_number(value_key, run), run.machine.type);
  const toml::array* list = node.as_array();
  if (!list) fail(source, node, key, "must be a list of [time, value] pairs");
  std::vector<Breakpoint> points;
  for (const toml::node& item : *list) {
    const toml::array* pair = item.as_array();
    if (!pair || pair->size() != 2) fail(source, item, key, "each entry must be [time, value]");
    const double t = number_of(source, *pair->get(0), key);
    const double value = number_of(source, *pair->get(1), key);
    if (!(t >= 0 && t <= 3600))
      fail(source, item, key, fmt::format("times must be in [0, 3600] s (got {})", t));
    if (std::string e = check_number(range, value); !e.empty())
      fail(source, item, key, fmt::format("values {}", e));
    points.push_back({t, value});
  }
  return points;
}

// One key `table`.`name` of a run: a setting of the run itself, of one of its plug-ins' tables,
// or one of the run's list keys.
void apply_key(const std::string& source, const std::string& table, const std::string& name,
               const toml::node& node, Scenario& run) {
  const std::string key = table.empty() ? name : table + "." + name;
  if (table == "reference" && name == "breakpoints") {
    run.reference = PiecewiseLinearProfile(pairs_of(source, node, key, "reference.speed", run));
    if (std::string e = run.reference.check(); !e.empty()) fail(source, node, key, e);
    return;
  }
  if (table == "load" && name == "steps") {
    run.load = StepProfile(run.load.initial(), pairs_of(source, node, key, "load.initial", run));
    if (std::string e = run.load.check(); !e.empty()) fail(source, node, key, e);
    return;
  }
  // A run setting ([plant] holds the plant's sub-steps besides the machine's deviations).
  if (const NumberSetting* s = find_number(key, run); s && s->scope.table == SettingTable::kRun) {
    const NumberSetting range = range_for_machine(*s, run.machine.type);
    if (!node.is_number()) not_a_number(source, node, key, s->integer, range_text(range));
    if (s->integer && !node.is_integer()) fail(source, node, key, "must be an integer");
    const double value = number_of(source, node, key);
    if (std::string e = check_number(range, value); !e.empty()) fail(source, node, key, e);
    s->set(run, value);
    return;
  }
  if (table == "machine" || table == "plant" || table == "converter" || table == "controller") {
    if (const Setting* row = find_plugin_setting(run, table, name)) {
      const SettingValue value = plugin_value_of(source, node, key, *row);
      if (std::string e = check_value(*row, value); !e.empty()) fail(source, node, key, e);
      PluginSettings& settings = table == "machine"     ? run.machine
                                 : table == "plant"     ? run.plant
                                 : table == "converter" ? run.converter
                                                        : run.controller;
      settings.set(name, value);
      return;
    }
    // An unknown plug-in key is named by check_plugin_tables, with what is allowed.
    Scenario named = run;
    (table == "machine"     ? named.machine
     : table == "plant"     ? named.plant
     : table == "converter" ? named.converter
                            : named.controller)
        .set(name, 0.0);
    if (std::string e = check_plugin_tables(named); !e.empty())
      fail(source, node, key, e.rfind(key + " ", 0) == 0 ? e.substr(key.size() + 1) : e);
  }
  const std::string hint = did_you_mean(key, keys_of_run(run));
  fail(source, node, key,
       table == "controller"
           ? fmt::format("unknown key for this controller type{} (see docs/scenarios.md)", hint)
           : fmt::format("unknown key{} (see docs/scenarios.md)", hint));
}

// Keys that set the same thing two ways: one would silently win over the other.
constexpr std::pair<const char*, const char*> kConflicts[] = {
    {"reference.breakpoints", "reference.speed"},
    {"reference.breakpoints", "reference.ramp_time"},
    {"load.steps", "load.step"},
    {"load.steps", "load.step_time"},
    {"plant.rs_scale", "plant.Rs"},
};

void apply_section(const std::string& source, const std::string& section, const toml::table& table,
                   Scenario& base) {
  for (const auto& [first, second] : kConflicts) {
    const std::string a = first, b = second;
    if (a.compare(0, section.size() + 1, section + ".") != 0) continue;
    const toml::node* x = table.get(a.substr(section.size() + 1));
    const toml::node* y = table.get(b.substr(section.size() + 1));
    if (x && y)
      fail(source, *y, b,
           fmt::format("cannot be given together with {} (line {}): both set the same; keep one", a,
                       x->source().begin.line));
  }
  for (auto&& [name, node] : table) {
    const std::string own(name.str());
    // [converter.device]: the converter's device keys, "device.<key>" of its table.
    if (section == "converter" && own == "device" && node.is_table()) {
      for (auto&& [device_key, device_node] : *node.as_table()) {
        const std::string key = "device." + std::string(device_key.str());
        if (device_node.is_table()) fail(source, device_node, section + "." + key, "unknown table");
        apply_key(source, section, key, device_node, base);
      }
      continue;
    }
    if (node.is_table()) fail(source, node, section + "." + own, "unknown table");
    if ((section == "machine" || section == "converter") && own == "type") continue;
    apply_key(source, section, own, node, base);
  }
}

// [machine] or [converter]: the type first (the machine's own experiment with it), then the
// keys of that plug-in's table, each checked where it stands.
void apply_plugin_type(const std::string& source, const std::string& section,
                       const toml::table& table, Scenario& run) {
  const toml::node* type = table.get("type");
  if (!type) return;
  const std::string key = section + ".type";
  auto text = type->value_exact<std::string>();
  if (!text) fail(source, *type, key, "must be a string");
  const ChoiceSetting* s = find_choice(key, run);
  if (std::string e = check_choice(*s, *text); !e.empty()) fail(source, *type, key, e);
  s->set(run, *text);
}

Scenario controller_run(const std::string& source, const toml::table& table, const Scenario& base,
                        int index) {
  Scenario run = base;
  const toml::node* type = table.get("type");
  const std::string context = fmt::format("controller[{}]", index);
  const std::string types = alternatives_of(controller_types());
  if (!type) fail(source, table, context + ".type", fmt::format("missing: must be {}", types));
  const auto kind = type->value_exact<std::string>();
  const ControllerEntry* entry = kind ? find_controller(*kind) : nullptr;
  if (!entry)
    fail(source, *type, context + ".type",
         fmt::format("must be {} (got {})", types, kind ? one_line(*kind) : "a non-string"));
  run.controller = {entry->type, {}};
  run.label = entry->label;
  for (auto&& [name, node] : table) {
    const std::string key(name.str());
    if (key == "type") continue;
    if (key == "label") {
      auto label = node.value_exact<std::string>();
      if (!label) fail(source, node, context + ".label", "must be a non-empty string");
      if (std::string e = check_user_text(*label, kMaxLabelBytes); !e.empty())
        fail(source, node, context + ".label", e);
      run.label = *label;
      continue;
    }
    if (node.is_table()) fail(source, node, context + "." + key, "unknown table");
    try {
      apply_key(source, "controller", key, node, run);
    } catch (Problem& p) {
      // Name the controller by its index rather than the generic table name.
      const std::string generic = ": controller.";
      if (auto at = p.message.find(generic); at != std::string::npos)
        p.message.replace(at, generic.size(), ": " + context + ".");
      throw;
    }
  }
  return run;
}

}  // namespace

bool parse_toml(const std::string& text, const std::string& source, toml::table& root,
                std::string& error) {
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    // toml++ quotes the offending character, which may be a line break.
    error = one_line(
        fmt::format("{}:{}: TOML syntax: {}", source, e.source().begin.line, e.description()));
    return false;
  }
  return true;
}

bool parse_scenario(const std::string& text, const std::string& source, ScenarioFile& file,
                    std::string& error) {
  toml::table root;
  if (!parse_toml(text, source, root, error)) return false;
  return parse_scenario_table(root, source, file, error);
}

bool parse_scenario_table(const toml::table& root, const std::string& source, ScenarioFile& file,
                          std::string& error) {
  try {
    Scenario base;
    base.name = std::filesystem::path(source).stem().string();
    file = {};
    const toml::array* controllers = nullptr;
    // [machine] and [converter] first: the machine sets the units of speeds and loads and the
    // controller settings the other keys override (plugin_registry.hpp).
    for (const char* section : {"machine", "converter"})
      if (const toml::node* node = root.get(section)) {
        const toml::table* table = node->as_table();
        if (!table) fail(source, *node, section, "must be a table");
        apply_plugin_type(source, section, *table, base);
      }
    for (const char* section : {"machine", "converter"})
      if (const toml::node* node = root.get(section))
        apply_section(source, section, *node->as_table(), base);
    for (auto&& [name, node] : root) {
      const std::string key(name.str());
      if (key == "machine" || key == "converter") continue;  // read first
      if (key == "name" || key == "title") {
        auto value = node.value_exact<std::string>();
        if (!value) fail(source, node, key, "must be a string");
        if (std::string e = check_user_text(*value, kMaxTitleBytes); !e.empty())
          fail(source, node, key, e);
        (key == "name" ? base.name : file.title) = *value;
      } else if (key == "controller") {
        controllers = node.as_array();
        if (!controllers || !controllers->is_array_of_tables())
          fail(source, node, key, "must be [[controller]] tables");
      } else if (key == "reference" || key == "load" || key == "plant" || key == "limits" ||
                 key == "metrics" || key == "analysis") {
        const toml::table* table = node.as_table();
        if (!table) fail(source, node, key, "must be a table");
        apply_section(source, key, *table, base);
      } else if (node.is_table()) {
        fail(source, node, key,
             "unknown table (allowed: reference, load, plant, limits, metrics, analysis, machine, "
             "converter, [[controller]])");
      } else {
        apply_key(source, "", key, node, base);
      }
    }
    file.name = base.name;
    if (!controllers || controllers->empty())
      fail(source, root, "controller", "a scenario needs at least one [[controller]] table");
    for (std::size_t i = 0; i < controllers->size(); ++i)
      file.runs.push_back(
          controller_run(source, *controllers->get(i)->as_table(), base, static_cast<int>(i)));
    for (std::size_t i = 0; i < file.runs.size(); ++i) {
      // Labels name output folders (folder_name: lower case, [a-z0-9-]): two that map to one
      // folder would overwrite each other's results.
      const std::string folder = folder_name(file.runs[i].label);
      if (folder == "figures")
        fail(source, *controllers->get(i), fmt::format("controller[{}].label", i),
             fmt::format("'{}' would name the folder 'figures', which holds the plots: choose "
                         "another label",
                         file.runs[i].label));
      for (std::size_t j = 0; j < i; ++j)
        if (folder == folder_name(file.runs[j].label))
          fail(source, *controllers->get(i), fmt::format("controller[{}].label", i),
               fmt::format("'{}' and controller[{}].label '{}' both name the output folder "
                           "'{}' (a label's letters and digits in lower case): make them differ "
                           "in letters or digits",
                           file.runs[i].label, j, file.runs[j].label, folder));
      if (std::string e = validate(file.runs[i]); !e.empty())
        fail(source, *controllers->get(i), fmt::format("controller[{}]", i), e);
    }
  } catch (const Problem& p) {
    error = p.message;
    return false;
  }
  return true;
}

bool load_scenario_file(const std::filesystem::path& path, ScenarioFile& file, std::string& error) {
  // Only a regular file of at most kMaxScenarioFileBytes: not a device that never ends
  // (/dev/zero), a FIFO that blocks, or a folder. O_NONBLOCK keeps open() of a FIFO from
  // waiting for a writer; fstat() then tells what was opened.
  const auto refuse = [&](const std::string& why) {
    error = one_line(fmt::format("{}: {}", path.string(), why));
    return false;
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return refuse(fmt::format("cannot read the scenario file: {}", std::strerror(errno)));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    return refuse(S_ISDIR(info.st_mode)
                      ? "is a folder, not a scenario file"
                      : "is not a regular file (a device, FIFO or socket): a scenario must be a "
                        "TOML file");
  }
  if (static_cast<std::uint64_t>(info.st_size) > kMaxScenarioFileBytes) {
    ::close(fd);
    return refuse(fmt::format("is {} bytes; a scenario file may have at most {} bytes (1 MiB)",
                              info.st_size, kMaxScenarioFileBytes));
  }
  std::string text(kMaxScenarioFileBytes + 1, '\0');
  std::size_t used = 0;
  while (used < text.size()) {
    const ssize_t n = ::read(fd, text.data() + used, text.size() - used);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      return refuse(fmt::format("cannot read the scenario file: {}", std::strerror(e)));
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (used > kMaxScenarioFileBytes)  // grew since fstat()
    return refuse(
        fmt::format("a scenario file may have at most {} bytes (1 MiB)", kMaxScenarioFileBytes));
  text.resize(used);
  return parse_scenario(text, path.string(), file, error);
}

}  // namespace enmpc::sim
