// Selection of machine and converter (issue 12, src/sim/plugin_registry.hpp): scenario keys
// machine.type / converter.type with their tables, flags --machine / --converter, refusals.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "sim/controller_table.hpp"
#include "sim/plugin_registry.hpp"
#include "sim/scenario.hpp"
#include "sim/scenario_file.hpp"
#include "sim/settings.hpp"
#include "sim/simulation.hpp"
#include "sim/trace_sink.hpp"
#include "sim/writers.hpp"

namespace enmpc::sim {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / fmt::format("enmpc_plugins_{}_{}", ::getpid(), name);
}

TEST(Plugins, TheDefaultIsTheLimOnTheTwoLevelInverterWithEveryController) {
  Scenario s;
  EXPECT_EQ(s.machine.type, "lim");
  EXPECT_EQ(s.converter.type, "2l");
  EXPECT_EQ(machine_types().front(), "lim");
  EXPECT_EQ(converter_types().front(), "2l");
  for (const std::string& type : controller_types()) {
    s.controller = {type, {}};
    EXPECT_EQ(check_plugins(s), "") << type;
  }
  const nlohmann::json m = machine_json(s), c = converter_json(s);
  EXPECT_EQ(m["type"], "lim");
  EXPECT_EQ(m["parameters"]["Rs"], 5.3685);  // Table 2
  EXPECT_EQ(c["parameters"]["vdc"], 400.0);
}

TEST(Plugins, UnknownTypesAndKeysAreNamedWithWhatIsAllowed) {
  Scenario s;
  s.machine.type = "stepper";
  EXPECT_EQ(validate(s).rfind("machine.type must be lim, lim-end-effects", 0), 0u) << validate(s);
  s = Scenario{};
  s.converter.type = "matrix";
  EXPECT_EQ(validate(s).rfind("converter.type must be 2l", 0), 0u) << validate(s);
  s = Scenario{};
  s.machine.set("J", 0.1);
  EXPECT_EQ(validate(s),
            "machine.J is not a parameter of machine lim (its parameters: Rs, Rr, Ls, Lr, Lm, h, "
            "M, D, np)");
}

TEST(Plugins, AScenarioFileChoosesThemInTheirTables) {
  const fs::path file = temp("ok.toml");
  std::ofstream(file) << "[machine]\ntype = \"lim\"\n[converter]\ntype = \"2l\"\n"
                         "[plant]\nRs = 4.0\n[[controller]]\ntype = \"enmpc\"\n";
  ScenarioFile loaded;
  std::string error;
  ASSERT_TRUE(load_scenario_file(file, loaded, error)) << error;
  ASSERT_EQ(loaded.runs.size(), 1u);
  const Scenario& run = loaded.runs[0];
  EXPECT_EQ(run.machine.type, "lim");
  // [plant] holds the simulated plant's deviations; the nominal machine stays Table 2.
  EXPECT_EQ(find_number("plant.Rs", run)->get(run), 4.0);
  EXPECT_EQ(find_number("machine.Rs", run)->get(run), 5.3685);
  fs::remove(file);
}

TEST(Plugins, BadSelectionsAreRefusedInOneLineWithExitCode2) {
  const fs::path bad = temp("bad.toml");
  std::ofstream(bad) << "[machine]\ntype = \"lim\"\nJ = 3\n[[controller]]\ntype = \"enmpc\"\n";
  const fs::path out = temp("out");
  for (const auto& [args, expected] :
       {std::pair{std::vector<std::string>{"run", "--machine", "stepper", "--out", out.string()},
                  std::string("--machine must be lim, lim-end-effects, induction or pmsm")},
        std::pair{std::vector<std::string>{"run", "--converter", "npc9", "--out", out.string()},
                  std::string("--converter must be 2l or npc3")},
        std::pair{std::vector<std::string>{"run", bad.string(), "--out", out.string()},
                  std::string(":3: machine.J: is not a parameter of machine lim")}}) {
    const test::Finished r = test::run_enmpc(args, temp("log"));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.lines(), 1) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  fs::remove(bad);
}

TEST(Plugins, TheLimWithEndEffectsRunsTheLimControllersButNotLmpc) {
  Scenario s;
  select_machine(s, "lim-end-effects");
  s.duration = 0.3;
  for (const char* type : {"enmpc", "dtc", "foc"}) {
    s.controller = {type, {}};
    ASSERT_EQ(validate(s), "") << type;
  }
  s.controller = {"lmpc", {}};
  EXPECT_EQ(validate(s),
            "controller lmpc does not run on machine lim-end-effects with converter 2l (it runs "
            "on: lim on 2l)");
  s.controller = {"enmpc", {}};
  s.machine.set("primary_length", -1.0);
  EXPECT_EQ(validate(s).rfind("machine.primary_length must be", 0), 0u) << validate(s);
}

// Duncan's f(Q) = (1 - e^-Q)/Q takes thrust away as the speed rises: the same run on the LIM
// with end effects delivers less force per primary current than on the plain LIM, and with a
// primary 1000 times longer (Q 1000 times larger, f(Q) near 0) it is the plain LIM again.
TEST(Plugins, EndEffectsCostThrustAndVanishForALongPrimary) {
  const auto run = [](const std::string& machine, double length) {
    Scenario s;
    s.duration = 0.4;
    select_machine(s, machine);
    if (length > 0) s.machine.set("primary_length", length);
    TraceRecorder rows;
    const SimulationResult r = simulate(s, &rows);
    EXPECT_FALSE(r.failed) << r.failure;
    double force_per_current = 0;  // mean F_e / |i_s| once at speed
    int n = 0;
    for (const TraceRow& row : rows.rows)
      if (row.t > 0.3) {
        force_per_current += row.F_e / row.x.current_magnitude();
        ++n;
      }
    return force_per_current / n;
  };
  const double lim = run("lim", 0), duncan = run("lim-end-effects", 0);
  const double long_primary = run("lim-end-effects", 216.0);
  EXPECT_LT(duncan, 0.97 * lim);               // f(Q) = 0.075 at 2 m/s (docs/machines.md)
  EXPECT_NEAR(long_primary, lim, 5e-3 * lim);  // the closed loops differ by 0.2 %
}

// Mean |v - w| [m/s] over [from, to) of a run.
double mean_error(const Scenario& run, double from, double to) {
  TraceRecorder rows;
  const SimulationResult r = simulate(run, &rows);
  EXPECT_FALSE(r.failed) << run.label << ": " << r.failure;
  double sum = 0;
  int n = 0;
  for (const TraceRow& row : rows.rows)
    if (row.t >= from && row.t < to) {
      sum += std::fabs(row.x.v - row.w);
      ++n;
    }
  return n ? sum / n : 1e9;
}

// The LIM on the three-level NPC inverter under ENMPC with the generic exact search.
TEST(Plugins, TheLimOnTheNpcInverterTracksUnderEnmpcOnly) {
  Scenario s;
  s.converter.type = "npc3";
  s.duration = 0.5;
  ASSERT_EQ(validate(s), "");
  TraceRecorder rows;
  const SimulationResult r = simulate(s, &rows);
  ASSERT_FALSE(r.failed) << r.failure;
  EXPECT_EQ(r.fault_steps, 0);
  double sum = 0;
  int n = 0;
  for (const TraceRow& row : rows.rows) {
    for (double level : row.u) {
      EXPECT_GE(level, -1);  // the mean leg level of a three-level leg
      EXPECT_LE(level, 1);
    }
    if (row.t >= 0.3) {
      sum += std::fabs(row.x.v - row.w);
      ++n;
    }
  }
  EXPECT_LT(sum / n, 0.02);  // 2 m/s held
  const nlohmann::json c = converter_json(s);
  EXPECT_EQ(c["type"], "npc3");
  EXPECT_EQ(c["parameters"]["capacitance"], 1e-3);
  // The balancing weight is the controller's (ENMPC's neutral-point term), not the converter's.
  EXPECT_FALSE(c["parameters"].contains("neutral_point_weight"));
  EXPECT_EQ(scenario_json(s)["controller"]["neutral_point_weight"], 100.0);
  s.controller = {"dtc", {}};
  EXPECT_EQ(validate(s),
            "controller dtc does not run on machine lim with converter npc3 (it runs on: lim on "
            "2l, lim-end-effects on 2l, induction on 2l)");
  s.controller = {"enmpc", {}};
  s.controller.set("formulation", "tradeoff");
  EXPECT_EQ(validate(s).rfind("converter npc3: ENMPC's generic search has objective (13) only", 0),
            0u);
  s.controller.set("formulation", "paper");
  // Not the LIM with end effects on the NPC inverter (its plain-LIM model under the two-level
  // tuning does not start it).
  select_machine(s, "lim-end-effects");
  EXPECT_EQ(validate(s).rfind("controller enmpc does not run on machine lim-end-effects with "
                              "converter npc3",
                              0),
            0u);
}

TEST(Plugins, TheNpcScenarioFileRuns) {
  ScenarioFile file;
  std::string error;
  ASSERT_TRUE(load_scenario_file(fs::path(ENMPC_SOURCE_DIR) / "scenarios/converters/npc3.toml",
                                 file, error))
      << error;
  ASSERT_EQ(file.runs.size(), 1u);
  Scenario run = file.runs[0];
  EXPECT_EQ(run.converter.type, "npc3");
  EXPECT_EQ(run.converter.number_or("capacitance", 0), 1e-3);
  run.duration = 0.4;
  ASSERT_EQ(validate(run), "");
  EXPECT_LT(mean_error(run, 0.3, 0.4), 0.02);
}

// `enmpc bench --converter npc3`: the generic exact search's figures on 27 states.
TEST(Plugins, BenchTimesTheGenericSearchOnTheNpcInverter) {
  const test::Finished r = test::run_enmpc(
      {"bench", "--converter", "npc3", "--max-nu", "1", "--repeats", "1", "--json"}, temp("b"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json rows = nlohmann::json::parse(r.out).at("rows");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0]["converter"], "npc3");
  EXPECT_EQ(rows[0]["exhaustive_nodes"].get<double>(), 27.0 * 4);  // 27^1 x N = 4 steps
  EXPECT_GT(rows[0]["nodes"].get<double>(), 0);
  EXPECT_LE(rows[0]["nodes"].get<double>(), 27.0 * 4);
  const test::Finished bad = test::run_enmpc({"bench", "--converter", "npc9"}, temp("b2"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.lines(), 1) << bad.err;
}

// scenarios/machines/end_effects.toml: every controller tracks 0.1 m/s; at 2 m/s ENMPC still
// does, while FOC (its force limit reached with 20 % less thrust per commanded force) settles
// near 1.79 m/s, as docs/machines.md reports; on the plain LIM FOC tracks 2 m/s.
TEST(Plugins, TheEndEffectsScenarioRunsEveryController) {
  ScenarioFile file;
  std::string error;
  ASSERT_TRUE(load_scenario_file(fs::path(ENMPC_SOURCE_DIR) / "scenarios/machines/end_effects.toml",
                                 file, error))
      << error;
  ASSERT_EQ(file.runs.size(), 4u);
  for (Scenario run : file.runs) {
    EXPECT_EQ(run.machine.type, "lim-end-effects");
    // 350 N throughout, as the file says: `[load] initial` alone kept the default experiment's
    // 500 N step at 0.5 s, under which the CLI's DTC and FOC did not hold 3 m/s.
    EXPECT_EQ(run.load.initial(), 350.0);
    EXPECT_TRUE(run.load.steps().empty()) << run.label;
    run.duration = 1.2;  // 0.1 m/s, then 2 m/s held from 0.7 s
    ASSERT_EQ(validate(run), "") << run.label;
    EXPECT_LT(mean_error(run, 0.4, 0.5), 0.02) << run.label;
    const double at_2 = mean_error(run, 1.1, 1.2);
    if (run.controller.type == "enmpc") {
      EXPECT_LT(at_2, 0.02) << run.label;
    }
    if (run.controller.type == "foc") {
      // Under 350 N the nominal-kf FOC tracks (docs/machines.md; it ran out under 500 N).
      EXPECT_LT(at_2, 0.02) << run.label;
      select_machine(run, "lim");
      EXPECT_LT(mean_error(run, 1.1, 1.2), 0.02) << "FOC on the plain LIM";
    }
  }
}

}  // namespace
}  // namespace enmpc::sim
