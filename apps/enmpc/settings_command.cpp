#include "settings_command.hpp"

#include <fmt/format.h>

#include "sim/controller_table.hpp"
#include "sim/plugin_registry.hpp"
#include "sim/plugins/machine_plugin.hpp"
#include "sim/settings.hpp"
#include "sim/table_text.hpp"

namespace enmpc::app {
namespace {

struct Row {
  std::string key, flag, range, unit, default_value, help;
};

Row number_row(const sim::NumberSetting& s, const sim::Scenario& defaults) {
  std::string help = s.help;
  if (s.row && s.row->condition) help += fmt::format(" (read {} only)", s.row->condition);
  const std::string unit = std::string(s.unit) == "-" ? "" : s.unit;
  std::string range = sim::range_text(s);
  if (!unit.empty() && range.size() > unit.size() + 1) range.resize(range.size() - unit.size() - 1);
  if (s.is_list()) range = fmt::format("1..{} values, each {}", s.row->max_entries, range);
  return {s.key, s.flag ? s.flag : "", range, unit, s.get_text(defaults), help};
}

Row choice_row(const sim::ChoiceSetting& s, const sim::Scenario& defaults) {
  std::string help = s.help;
  if (s.row && s.row->condition) help += fmt::format(" (read {} only)", s.row->condition);
  std::string allowed;
  for (std::size_t i = 0; i < s.allowed.size(); ++i)
    allowed += (i == 0 ? "" : ", ") + s.allowed[i];
  return {s.key, s.flag ? s.flag : "", allowed, "", s.get(defaults), help};
}

// The rows of one table, resolved on `defaults` (a run with that table's plug-in).
std::vector<Row> rows_of(sim::SettingTable table, const char* owner,
                         const sim::Scenario& defaults) {
  std::vector<Row> rows;
  const nlohmann::json nominal = table == sim::SettingTable::kMachine
                                    ? sim::find_machine(owner)->nominal_json(defaults)
                                    : nlohmann::json::object();
  for (const sim::NumberSetting& s : sim::number_settings())
    if (s.scope.table == table && (!owner || (s.scope.owner && std::string(owner) == s.scope.owner))) {
      rows.push_back(number_row(s, defaults));
      // An optional parameter (the end effects' leakage share) has no default value.
      if (table == sim::SettingTable::kMachine && !nominal.contains(s.short_key()))
        rows.back().default_value.clear();
    }
  for (const sim::ChoiceSetting& s : sim::choice_settings())
    if (s.scope.table == table && (!owner || (s.scope.owner && std::string(owner) == s.scope.owner)))
      rows.push_back(choice_row(s, defaults));
  return rows;
}

// Text as a Markdown code span ("–" when empty): ranges and defaults need no escaping there.
std::string code(const std::string& text) {
  if (text.empty()) return "–";
  return text.find('`') == std::string::npos ? fmt::format("`{}`", text) : sim::markdown_cell(text);
}

std::string markdown_table(const std::vector<Row>& rows) {
  std::string text =
      "| key | flag | range | unit | default | meaning |\n|---|---|---|---|---|---|\n";
  for (const Row& r : rows)
    text += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", r.key, code(r.flag), code(r.range),
                        sim::markdown_cell(r.unit), code(r.default_value),
                        sim::markdown_cell(r.help));
  return text;
}

std::string plain_table(const std::vector<Row>& rows) {
  std::string text;
  for (const Row& r : rows)
    text += fmt::format("  {:<34} {:<18} {} {} (default {})\n      {}\n", r.key, r.flag, r.range,
                        r.unit, r.default_value, r.help);
  return text;
}

}  // namespace

void add_settings_options(CLI::App& cmd, SettingsOptions& o) {
  cmd.add_flag("--markdown", o.markdown,
               "Write Markdown tables (the generated part of docs/scenarios.md)");
}

int settings_command(const SettingsOptions& o) {
  const auto table = [&](const std::vector<Row>& rows) {
    return o.markdown ? markdown_table(rows) : plain_table(rows);
  };
  const auto heading = [&](const std::string& text) {
    return o.markdown ? fmt::format("\n### {}\n\n", text) : fmt::format("\n{}\n", text);
  };
  std::string out;
  out += heading("The run (top level, [reference], [load], [plant] substeps, [limits], [metrics], [analysis])");
  std::vector<Row> run = rows_of(sim::SettingTable::kRun, nullptr, sim::Scenario{});
  run.push_back({"reference.breakpoints", "", "times in [0, 3600] non-decreasing", "s, m/s", "",
                 "Piecewise-linear reference [[t, w], ...]; not with reference.speed or "
                 "reference.ramp_time"});
  run.push_back({"load.steps", "", "times in [0, 3600] non-decreasing", "s, N", "[[0.5, 500.0]]",
                 "Load steps [[t, F], ...]; not with load.step or load.step_time"});
  out += table(run);
  for (const sim::MachineEntry& m : sim::machine_entries()) {
    sim::Scenario d;
    sim::select_machine(d, m.type);
    out += heading(fmt::format("Machine {} ([machine], and the plant's deviations in [plant]): {}",
                               m.type, m.description));
    std::vector<Row> rows = rows_of(sim::SettingTable::kMachine, m.type, d);
    if (rows.empty()) rows.push_back({"(none)", "", "", "", "", "its parameters are fixed"});
    out += table(rows);
    if (o.markdown)
      out += fmt::format(
          "\n[plant] takes the same keys (plant.<key>: the simulated plant's value; the "
          "controllers keep [machine]'s) and `plant.rs_scale` (flag `--rs-scale`, (0, 10]: plant "
          "Rs = scale x the machine's Rs).\n");
  }
  for (const sim::ConverterEntry& c : sim::converter_entries()) {
    sim::Scenario d;
    d.converter = {c.type, {}};
    out += heading(fmt::format("Converter {} ([converter]): {}", c.type, c.description));
    std::vector<Row> rows = rows_of(sim::SettingTable::kConverter, c.type, d);
    if (rows.empty()) rows.push_back({"(none)", "", "", "", "", "its dc link is the run's vdc"});
    out += table(rows);
  }
  for (const sim::ControllerEntry* c : sim::controller_entries()) {
    sim::Scenario d;
    d.controller = {c->type, {}};
    out += heading(fmt::format("Controller {} ([[controller]] type = \"{}\"): {}", c->type, c->type,
                               c->description));
    out += table(rows_of(sim::SettingTable::kController, c->type, d));
  }
  if (o.markdown)
    out += "\nDefaults are those of the paper's LIM on the two-level inverter; another machine "
           "starts its controllers from its own tuning (docs/machines.md).\n";
  fmt::print("{}", out);
  return 0;
}

}  // namespace enmpc::app
