// The three plug-in tables (plugin_registry.hpp, controller_table.hpp) enumerated: every
// machine x converter x controller that the controller's runs_on() allows runs a short closed
// loop that stays finite and names its plug-ins in summary.json; every other triple is refused
// in one line naming the controller and the pairs it runs on. Every key of every table is read
// by the scenario-file reader and by --set (sim::apply_setting_text, what `enmpc run --set`
// calls), and a key its plug-in does not read is refused in one line.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "sim/controller_table.hpp"
#include "sim/metrics.hpp"
#include "sim/overrides.hpp"
#include "sim/plugin_registry.hpp"
#include "sim/scenario_file.hpp"
#include "sim/settings.hpp"
#include "sim/simulation.hpp"
#include "sim/trace_sink.hpp"
#include "sim/writers.hpp"

namespace enmpc::sim {
namespace {

struct Triple {
  std::string machine, converter, controller;
};

std::vector<Triple> every_triple() {
  std::vector<Triple> all;
  for (const MachineEntry& m : machine_entries())
    for (const ConverterEntry& c : converter_entries())
      for (const ControllerEntry* k : controller_entries())
        all.push_back({m.type, c.type, k->type});
  return all;
}

// The default run of a triple: the machine's own experiment, the plug-ins' defaults.
Scenario run_of(const Triple& t) {
  Scenario s;
  select_machine(s, t.machine);
  s.converter = {t.converter, {}};
  s.controller = {t.controller, {}};
  s.label = find_controller(t.controller)->label;
  return s;
}

// Names a plug-in added later does not change: the defaults first, each type once, and where
// each controller runs (from the concepts its core controller requires).
TEST(PluginTables, TheDefaultsComeFirstEachTypeOnceAndTheControllersRunWhereTheirConceptsAllow) {
  EXPECT_EQ(machine_types().front(), "lim");
  EXPECT_EQ(converter_types().front(), "2l");
  EXPECT_EQ(controller_types().front(), "enmpc");
  for (const std::vector<std::string>& types :
       {machine_types(), converter_types(), controller_types()})
    for (std::size_t i = 0; i < types.size(); ++i)
      for (std::size_t j = 0; j < i; ++j) EXPECT_NE(types[i], types[j]);
  for (const ControllerEntry* k : controller_entries()) {
    EXPECT_EQ(find_controller(k->type), k);
    EXPECT_TRUE(k->runs_on("lim", "2l")) << k->type;  // the paper's pair runs every controller
  }
  const auto runs_on = [](const char* controller, const char* machine, const char* converter) {
    return find_controller(controller)->runs_on(machine, converter);
  };
  // ENMPC: its fast search on every LIM-structured machine on two levels, its generic search on
  // the LIM and the PMSM on every converter; not the end effects or the induction machine on the
  // NPC (there it would not start the machine).
  for (const MachineEntry& m : machine_entries())
    for (const ConverterEntry& c : converter_entries()) {
      const std::string machine = m.type, converter = c.type;
      const bool expected = converter == "2l" || machine == "lim" || machine == "pmsm";
      EXPECT_EQ(runs_on("enmpc", m.type, c.type), expected) << m.type << " " << c.type;
    }
  // DTC and FOC need the two-level inverter; DTC the LIM's state, FOC that or the PMSM's.
  for (const char* machine : {"lim", "lim-end-effects", "induction"}) {
    EXPECT_TRUE(runs_on("dtc", machine, "2l")) << machine;
    EXPECT_TRUE(runs_on("foc", machine, "2l")) << machine;
  }
  EXPECT_FALSE(runs_on("dtc", "pmsm", "2l"));
  EXPECT_TRUE(runs_on("foc", "pmsm", "2l"));
  for (const MachineEntry& m : machine_entries()) {
    EXPECT_FALSE(runs_on("dtc", m.type, "npc3")) << m.type;
    EXPECT_FALSE(runs_on("foc", m.type, "npc3")) << m.type;
    // LMPC: the LIM itself on two levels only.
    EXPECT_EQ(runs_on("lmpc", m.type, "2l"), std::string(m.type) == "lim") << m.type;
    EXPECT_FALSE(runs_on("lmpc", m.type, "npc3")) << m.type;
  }
}

// The allowed triples' short runs (0.02 s), each with what it is.
struct ShortRun {
  std::string what;
  Triple triple;
  Scenario scenario;
  std::string invalid;  // validate()'s refusal, if any
  SimulationResult result;
  std::vector<TraceRow> rows;
};

std::vector<ShortRun> short_runs() {
  std::vector<ShortRun> runs;
  for (const Triple& t : every_triple()) {
    if (!find_controller(t.controller)->runs_on(t.machine, t.converter)) continue;
    ShortRun r;
    r.triple = t;
    r.what = fmt::format("{} on {} with {}", t.controller, t.machine, t.converter);
    r.scenario = run_of(t);
    r.scenario.duration = 0.02;
    // The induction machine's ENMPC defaults to the trade-off objective, which the generic
    // search (every converter but 2l) does not have: the refusal says what to give.
    const std::string paper_only = "give controller.formulation = \"paper\"";
    if (t.controller == "enmpc" && validate(r.scenario).find(paper_only) != std::string::npos)
      r.scenario.controller.set("formulation", "paper");
    r.invalid = validate(r.scenario);
    if (r.invalid.empty()) {
      TraceRecorder rows;
      r.result = simulate(r.scenario, &rows);
      r.rows = std::move(rows.rows);
    }
    runs.push_back(std::move(r));
  }
  return runs;
}

TEST(PluginTables, EveryAllowedTripleRunsAShortFiniteClosedLoop) {
  const std::vector<ShortRun> runs = short_runs();
  EXPECT_GE(runs.size(), controller_entries().size());
  for (const ShortRun& run : runs) {
    const std::string& what = run.what;
    const Scenario& s = run.scenario;
    const SimulationResult& r = run.result;
    ASSERT_EQ(run.invalid, "") << what;
    ASSERT_FALSE(r.failed) << what << ": " << r.failure;
    EXPECT_EQ(r.statistics.steps, step_count(s)) << what;
    EXPECT_EQ(static_cast<long>(run.rows.size()), step_count(s)) << what;
    EXPECT_EQ(r.fault_steps, 0) << what;
    for (const TraceRow& row : run.rows) {
      ASSERT_TRUE(row.x.is_finite()) << what << " at " << row.t;
      ASSERT_TRUE(std::isfinite(row.lambda_est.alpha) && std::isfinite(row.lambda_est.beta))
          << what << " at " << row.t;
      ASSERT_TRUE(std::isfinite(row.F_e) && std::isfinite(row.v_np)) << what << " at " << row.t;
    }
    EXPECT_TRUE(std::isfinite(r.peak_current) && std::isfinite(r.peak_flux)) << what;
    const Metrics m = compute_metrics(s, r);
    const nlohmann::json summary = summary_json(s, r, m);
    EXPECT_EQ(summary["status"], "ok") << what;
    EXPECT_EQ(summary["machine"]["type"], run.triple.machine) << what;
    EXPECT_EQ(summary["converter"]["type"], run.triple.converter) << what;
    EXPECT_EQ(summary["controller"]["type"], run.triple.controller) << what;
  }
}

// Allowed is more than accepted: each triple's controller drives its converter from rest.
TEST(PluginTables, EveryAllowedTripleSwitchesItsConverterFromRest) {
  for (const ShortRun& run : short_runs()) {
    if (!run.invalid.empty()) continue;  // the test above names it
    EXPECT_GT(run.result.leg_transitions, 0)
        << run.what << ": the converter never switched in " << run.scenario.duration << " s";
  }
}

TEST(PluginTables, EveryOtherTripleIsRefusedInOneLineNamingWhereTheControllerRuns) {
  std::size_t refused = 0;
  for (const Triple& t : every_triple()) {
    const ControllerEntry* k = find_controller(t.controller);
    if (k->runs_on(t.machine, t.converter)) continue;
    ++refused;
    std::vector<std::string> pairs;
    for (const MachineEntry& m : machine_entries())
      for (const ConverterEntry& c : converter_entries())
        if (k->runs_on(m.type, c.type)) pairs.push_back(fmt::format("{} on {}", m.type, c.type));
    const std::string e = validate(run_of(t));
    EXPECT_EQ(e, fmt::format("controller {} does not run on machine {} with converter {} (it runs "
                             "on: {})",
                             t.controller, t.machine, t.converter, fmt::join(pairs, ", ")));
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    // The loop is not run behind the check's back either.
    Scenario s = run_of(t);
    s.duration = 0.001;
    const SimulationResult r = k->simulate(s, nullptr);
    EXPECT_TRUE(r.failed) << e;
    EXPECT_EQ(r.failure, e);
  }
  EXPECT_GT(refused, 0u);
}

// ---- Keys

// One key of a plug-in table, as a scenario file and --set name it.
struct Key {
  std::string table;  // "machine", "plant", "converter", "controller"
  const Setting* row;
  std::string owner;  // the plug-in's type
  std::string full() const { return table + "." + row->key; }
};

std::vector<Key> every_key() {
  std::vector<Key> keys;
  for (const MachineEntry& m : machine_entries()) {
    for (const Setting& row : m.settings) keys.push_back({"machine", &row, m.type});
    // [plant] takes the machine's numbers (a choice, the PMSM's variant, picks the machine).
    for (const Setting& row : m.settings)
      if (row.kind != SettingKind::kChoice) keys.push_back({"plant", &row, m.type});
    if (m.has_rs_scale) {
      Scenario probe;
      select_machine(probe, m.type);
      const Setting* rs_scale = find_plugin_setting(probe, "plant", "rs_scale");
      EXPECT_NE(rs_scale, nullptr) << m.type;
      if (rs_scale) keys.push_back({"plant", rs_scale, m.type});
    }
  }
  for (const ConverterEntry& c : converter_entries())
    for (const Setting& row : c.settings) keys.push_back({"converter", &row, c.type});
  for (const ControllerEntry* k : controller_entries())
    for (const Setting& row : k->settings) keys.push_back({"controller", &row, k->type});
  return keys;
}

// The runs in which a key may be read: every allowed triple of its plug-in, and for ENMPC each
// with either formulation (keys of one objective are read with it only).
std::vector<Scenario> contexts_of(const Key& key) {
  std::vector<Scenario> runs;
  for (const Triple& t : every_triple()) {
    const bool mine = key.table == "converter"    ? t.converter == key.owner
                      : key.table == "controller" ? t.controller == key.owner
                                                  : t.machine == key.owner;
    if (!mine || !find_controller(t.controller)->runs_on(t.machine, t.converter)) continue;
    runs.push_back(run_of(t));
    if (t.controller == "enmpc") {
      runs.push_back(run_of(t));
      runs.back().controller.set("formulation", "tradeoff");
      if (validate(runs.back()) != "") runs.pop_back();  // the generic search: objective 13 only
    }
    // The keys of the loss-minimising flux reference are read with that rule only.
    runs.push_back(run_of(t));
    runs.back().controller.set("flux_reference_rule", std::string("loss-minimising"));
    if (validate(runs.back()) != "") runs.pop_back();  // no flux reference (the PMSM)
  }
  return runs;
}

// Values to try for a key in a run: 10 % either side of the value the run resolves for it (one
// either side for an integer), points of its range, then the value itself; a choice's
// alternatives, the run's own last. Values other than the run's come first, so that a reader
// that dropped the key would give another run than --set does.
std::vector<SettingValue> candidates(const Key& key, const Scenario& run) {
  std::vector<SettingValue> values;
  if (key.row->kind == SettingKind::kChoice) {
    const ChoiceSetting* own = find_choice(key.full(), run);
    const std::string resolved = own ? own->get(run) : std::string();
    for (const char* a : key.row->allowed)
      if (resolved != a) values.emplace_back(std::string(a));
    values.emplace_back(resolved);
    return values;
  }
  SettingValue resolved = 0.0;
  if (key.table == "controller") {
    resolved = find_controller(run.controller.type)->value(run, key.row->key);
  } else if (const NumberSetting* s = find_number(key.full(), run)) {
    resolved = s->get(run);
  }
  const double low = key.row->low, high = key.row->high;
  std::vector<double> near;
  if (const double* x = std::get_if<double>(&resolved)) {
    near = key.row->integer ? std::vector<double>{*x + 1, *x - 1}
                            : std::vector<double>{*x * 1.1, *x * 0.9};
  }
  for (double share : {0.5, 0.3, 0.01}) near.push_back(low + share * (high - low));
  if (!key.row->low_open) near.push_back(low);
  near.push_back(high);
  for (double x : near) {
    if (key.row->integer) x = std::floor(x);
    const bool inside = (key.row->low_open ? x > low : x >= low) && x <= high;
    if (inside) values.emplace_back(x);
  }
  values.push_back(resolved);
  return values;
}

std::string toml_of(const Setting& row, const SettingValue& value) {
  if (const auto* list = std::get_if<std::vector<double>>(&value))
    return fmt::format("[{}]", fmt::join(*list, ", "));
  if (const auto* text = std::get_if<std::string>(&value))
    return is_boolean(row) ? *text : fmt::format("\"{}\"", *text);
  return fmt::format("{}", std::get<double>(value));  // shortest exact: "3", "1e-05", "0.45"
}

std::string text_of(const SettingValue& value) {
  if (const auto* list = std::get_if<std::vector<double>>(&value))
    return fmt::format("{}", fmt::join(*list, ","));
  if (const auto* text = std::get_if<std::string>(&value)) return *text;
  return fmt::format("{}", std::get<double>(value));
}

// A scenario file of `run`'s plug-ins (and formulation) with `key` = `value`.
std::string file_of(const Scenario& run, const Key& key, const SettingValue& value) {
  std::string text = fmt::format("[machine]\ntype = \"{}\"\n", run.machine.type);
  const std::string line = fmt::format("{} = {}\n", key.row->key, toml_of(*key.row, value));
  if (key.table == "machine") text += line;
  text += fmt::format("[converter]\ntype = \"{}\"\n", run.converter.type);
  if (key.table == "converter") text += line;
  if (key.table == "plant") text += "[plant]\n" + line;
  text += fmt::format("[[controller]]\ntype = \"{}\"\n", run.controller.type);
  if (const auto formulation = run.controller.choice("formulation"))
    if (key.row->key != std::string("formulation"))
      text += fmt::format("formulation = \"{}\"\n", *formulation);
  if (const auto rule = run.controller.choice("flux_reference_rule"))
    if (key.row->key != std::string("flux_reference_rule"))
      text += fmt::format("flux_reference_rule = \"{}\"\n", *rule);
  if (key.table == "controller") text += line;
  return text;
}

// `key` = `value` on `run` by the file reader and by --set: "" and the run, or why not.
struct Given {
  std::string error;
  Scenario run;
};
Given given(const Scenario& run, const Key& key, const SettingValue& value) {
  ScenarioFile file;
  std::string error;
  const std::string text = file_of(run, key, value);
  if (!parse_scenario(text, "keys.toml", file, error)) return {error, {}};
  if (file.runs.size() != 1) return {"not one run", {}};
  if (std::string e = validate(file.runs[0]); !e.empty()) return {e, {}};
  std::vector<Scenario> runs = {run};
  const std::string set =
      apply_setting_text(runs, key.full(), text_of(value), "--set " + key.full());
  EXPECT_EQ(set, "") << key.full() << " = " << text_of(value) << ", by file: " << text;
  EXPECT_EQ(validate(runs[0]), "") << key.full() << " = " << text_of(value);
  // Both give the run the same settings.
  Scenario by_file = file.runs[0];
  by_file.name = runs[0].name;
  EXPECT_EQ(scenario_json(by_file).dump(), scenario_json(runs[0]).dump()) << key.full();
  return {"", runs[0]};
}

TEST(PluginTables, EveryKeyOfEveryTableIsReadByTheFileReaderAndBySet) {
  const std::vector<Key> keys = every_key();
  EXPECT_GT(keys.size(), 100u);
  for (const Key& key : keys) {
    bool accepted = false;
    std::string last;  // why the last try failed
    for (const Scenario& run : contexts_of(key)) {
      for (const SettingValue& value : candidates(key, run)) {
        const Given g = given(run, key, value);
        if (!g.error.empty()) {
          last = g.error;
          continue;
        }
        accepted = true;
        break;
      }
      if (accepted) break;
    }
    EXPECT_TRUE(accepted) << key.full() << " of " << key.owner << " is read nowhere: " << last;
  }
}

// A key is not only accepted: a value other than the run's own changes what the run records.
TEST(PluginTables, EveryKeyGivenAnotherValueChangesTheRunsSummary) {
  for (const Key& key : every_key()) {
    bool changed = false, tried = false;
    for (const Scenario& run : contexts_of(key)) {
      const std::string before = scenario_json(run).dump();
      for (const SettingValue& value : candidates(key, run)) {
        const Given g = given(run, key, value);
        if (!g.error.empty()) continue;
        tried = true;
        if (scenario_json(g.run).dump() != before) {
          changed = true;
          break;
        }
      }
      if (changed) break;
    }
    // LMPC's flux source reaches the loop (tests/test_lmpc.cpp) but not its summary block, as
    // before the plug-ins.
    if (key.full() == "controller.flux_source" && key.owner == "lmpc") continue;
    if (tried) EXPECT_TRUE(changed) << key.full() << " of " << key.owner << " changes nothing";
  }
}

TEST(PluginTables, AKeyAPlugInDoesNotReadIsRefusedInOneLine) {
  struct Case {
    const char* machine;
    const char* converter;
    const char* controller;
    const char* formulation;  // or nullptr
    const char* key;          // full key
    const char* value;
    const char* expected;  // what validate() says
  };
  const Case cases[] = {
      {"lim", "2l", "enmpc", "tradeoff", "controller.Pi", "1",
       "controller.Pi is read with formulation = \"paper\" only"},
      {"lim", "2l", "enmpc", nullptr, "controller.flux_weight", "1",
       "controller.flux_weight is read with formulation = \"tradeoff\" or "
       "flux_reference_rule = \"loss-minimising\" only"},
      {"pmsm", "2l", "enmpc", nullptr, "controller.flux_estimator", "current-model-blend",
       "controller.flux_estimator is read on a machine with a flux estimator (the LIM family, "
       "induction) only"},
      {"lim", "2l", "enmpc", nullptr, "controller.neutral_point_weight", "50",
       "controller.neutral_point_weight is read on a converter with a neutral point (npc3) only"},
      {"lim", "npc3", "enmpc", nullptr, "controller.precision", "float",
       "controller.precision is read with the fast search (the LIM family and induction on 2l) "
       "only"},
      {"pmsm", "2l", "foc", nullptr, "controller.speed_kp", "300",
       "controller.speed_kp is read on the LIM family and the induction machine only"},
      {"lim", "2l", "foc", nullptr, "controller.speed_bandwidth", "300",
       "controller.speed_bandwidth is read on the PMSM only"},
  };
  for (const Case& c : cases) {
    Scenario s;
    select_machine(s, c.machine);
    s.converter = {c.converter, {}};
    s.controller = {c.controller, {}};
    if (c.formulation) s.controller.set("formulation", c.formulation);
    std::vector<Scenario> runs = {s};
    ASSERT_EQ(apply_setting_text(runs, c.key, c.value, "--set"), "") << c.key;
    EXPECT_EQ(validate(runs[0]), c.expected);
  }
  // Keys no plug-in of the run has, in a file and by --set.
  const std::pair<const char*, const char*> files[] = {
      {"[machine]\ntype = \"lim\"\nJ = 0.1\n[[controller]]\ntype = \"enmpc\"\n",
       "keys.toml:3: machine.J: is not a parameter of machine lim (its parameters: Rs, Rr, Ls, "
       "Lr, Lm, h, M, D, np)"},
      {"[converter]\ntype = \"npc3\"\nneutral_point_weight = 100\n[[controller]]\ntype = "
       "\"enmpc\"\n",
       "keys.toml:3: converter.neutral_point_weight: is not a parameter of converter npc3 (its "
       "parameters: capacitance, device.e_on, device.e_off, device.e_rr, "
       "device.reference_current, device.reference_voltage, device.igbt_threshold, "
       "device.igbt_resistance, device.diode_threshold, device.diode_resistance)"},
      {"[[controller]]\ntype = \"dtc\"\nQ = 1\n",
       "keys.toml:3: controller[0].Q: is not a parameter of controller dtc (its parameters: "
       "period, flux_reference, flux_reference_rule, flux_reference_min, flux_reference_time, "
       "flux_band, force_band, speed_kp, speed_ki, force_max, force_limit, flux_estimator, "
       "flux_crossover)"},
  };
  for (const auto& [text, expected] : files) {
    ScenarioFile file;
    std::string error;
    EXPECT_FALSE(parse_scenario(text, "keys.toml", file, error)) << text;
    EXPECT_EQ(error, expected);
  }
  std::vector<Scenario> runs(1);
  EXPECT_EQ(apply_setting_text(runs, "controller.speed_kp", "300", "--set controller.speed_kp"),
            "--set controller.speed_kp: controller.speed_kp is not a key of this run's machine, "
            "converter or controller");
  EXPECT_EQ(apply_setting_text(runs, "controller.bogus", "1", "--set controller.bogus"),
            "--set controller.bogus: controller.bogus is no key of any table (docs/scenarios.md "
            "lists them)");
  EXPECT_EQ(apply_setting_text(runs, "machine.J", "1", "--set machine.J"),
            "--set machine.J: machine.J is not a key of this run's machine, converter or "
            "controller");
}

}  // namespace
}  // namespace enmpc::sim
