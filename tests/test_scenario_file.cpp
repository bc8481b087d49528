// Scenario files: every committed file parses and runs; malformed files are refused with the
// file, the line and the key.

#include <gtest/gtest.h>

#include <filesystem>

#include "sim/enmpc_loop.hpp"
#include "sim/metrics.hpp"
#include "sim/scenario_file.hpp"
#include "sim/settings.hpp"
#include "sim/simulation.hpp"

namespace enmpc::sim {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::string& text) {
  ScenarioFile file;
  std::string error;
  EXPECT_FALSE(parse_scenario(text, "bad.toml", file, error)) << text;
  return error;
}

TEST(ScenarioFile, EveryCommittedScenarioParsesAndRuns) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(ENMPC_SOURCE_DIR) / "scenarios")) {
    if (entry.path().extension() != ".toml") continue;
    ++count;
    ScenarioFile file;
    std::string error;
    ASSERT_TRUE(load_scenario_file(entry.path(), file, error)) << error;
    ASSERT_FALSE(file.runs.empty());
    for (Scenario run : file.runs) {
      run.duration = 0.03;  // shortened: parsing and wiring, not performance
      const SimulationResult r = simulate(run);
      EXPECT_FALSE(r.failed) << entry.path() << " " << run.label;
      EXPECT_GT(r.statistics.steps, 10);
    }
  }
  EXPECT_GE(count, 5);
}

TEST(ScenarioFile, ReadsEveryKindOfKey) {
  ScenarioFile file;
  std::string error;
  ASSERT_TRUE(parse_scenario(R"(
name = "probe"
title = "A probe"
duration = 0.5
vdc = 350
[reference]
breakpoints = [[0, 0], [0.1, 1.0], [0.3, 1.0], [0.4, 0.5]]
[load]
initial = 100
steps = [[0.2, 200], [0.3, 50]]
[plant]
rs_scale = 1.5
substeps = 20
[limits]
current_max = 40
[[controller]]
type = "enmpc"
label = "A"
nu = 3
pj = [3, 2, 1]
schedule = [1, 1, 1, 4, 4, 4]
load_knowledge = "measured"
preview = false
flux_source = "true"
)",
                             "probe.toml", file, error))
      << error;
  ASSERT_EQ(file.runs.size(), 1u);
  const Scenario& s = file.runs[0];
  EXPECT_EQ(file.name, "probe");
  EXPECT_EQ(file.title, "A probe");
  EXPECT_EQ(s.duration, 0.5);
  EXPECT_EQ(s.vdc, 350);
  EXPECT_DOUBLE_EQ(s.reference(0.35), 0.75);
  EXPECT_EQ(s.load(0.25), 200);
  EXPECT_EQ(s.load(0.35), 50);
  // The settings the run resolves: the plant's, and the controller's as its loop gets them.
  EXPECT_NEAR(find_number("plant.Rs", s)->get(s), 1.5 * 5.3685, 1e-12);
  const EnmpcSettings c = enmpc_settings(s);
  EXPECT_NEAR(c.model.Rs, 5.3685, 1e-12);
  EXPECT_EQ(s.plant_substeps, 20);
  EXPECT_EQ(effective_limits(s).current_max, 40);
  EXPECT_EQ(c.params.current_max, 40);
  EXPECT_EQ(c.params.control_horizon, 3);
  EXPECT_EQ(c.params.P[1], 2);
  EXPECT_EQ(c.params.prediction_steps, 6);
  EXPECT_EQ(c.params.load_knowledge, LoadKnowledge::kMeasured);
  EXPECT_FALSE(c.params.reference_preview);
  EXPECT_EQ(c.flux_source, FluxSource::kTrue);
}

TEST(ScenarioFile, EchoedStringsKeepTheMessageOnOneLine) {
  // Found by fuzz_scenario_file: a TOML string with an escaped line break, echoed in "got ...".
  EXPECT_EQ(error_of("[[controller]]\ntype = \"a\\nb\"\n"),
            "bad.toml:2: controller[0].type: must be enmpc, dtc, foc, lmpc or fcs-mpc (got a\\nb)");
  EXPECT_EQ(error_of("[[controller]]\ntype = \"enmpc\"\nload_knowledge = \"x\\ty\"\n"),
            "bad.toml:3: controller[0].load_knowledge: must be none or measured (got x\\ty)");
}

// Settings whose meaning depends on the objective are the objective's own: one of the other
// formulation is refused naming the key and its formulation, whatever the order of the keys.
TEST(ScenarioFile, ASettingOfTheOtherFormulationIsRefused) {
  EXPECT_EQ(error_of("[[controller]]\ntype = \"enmpc\"\nformulation = \"tradeoff\"\nPi = 3\n"),
            "bad.toml:1: controller[0]: controller.Pi is read with formulation = \"paper\" only");
  EXPECT_EQ(error_of("[[controller]]\ntype = \"enmpc\"\nflux_weight = 3\n"),
            "bad.toml:1: controller[0]: controller.flux_weight is read with formulation = "
            "\"tradeoff\" or flux_reference_rule = \"loss-minimising\" only");
  // flux_weight sorts before formulation: the objective is still applied first.
  const std::string late = error_of(
      "[[controller]]\ntype = \"enmpc\"\nflux_weight = 3e6\nformulation = "
      "\"tradeoff\"\nK = 1\n");
  EXPECT_NE(late.find("controller.K is read with formulation = \"paper\" only"), std::string::npos)
      << late;
  ScenarioFile file;
  std::string error;
  ASSERT_TRUE(parse_scenario(
      "[[controller]]\ntype = \"enmpc\"\nflux_weight = 3e6\nformulation = \"tradeoff\"\n",
      "ok.toml", file, error))
      << error;
  const EnmpcSettings settings = enmpc_settings(file.runs[0]);
  ASSERT_NE(settings.params.tradeoff_objective(), nullptr);
  EXPECT_EQ(settings.params.tradeoff_objective()->flux_weight, 3e6);
  // The rejected settings are no keys at all.
  for (const char* key : {"terminal_weight = 0.5", "cost_to_go_time = 1e-3", "flux_time = 1e-3",
                          "integral_prediction = \"frozen\""}) {
    const std::string e = error_of(std::string("[[controller]]\ntype = \"enmpc\"\n") + key + "\n");
    EXPECT_NE(e.find("is not a parameter of controller enmpc"), std::string::npos) << e;
  }
  EXPECT_EQ(error_of("[[controller]]\ntype = \"enmpc\"\nflux_estimator = \"low-pass\"\n"),
            "bad.toml:3: controller[0].flux_estimator: must be voltage-model or "
            "current-model-blend (got low-pass)");
}

TEST(ScenarioFile, ErrorsNameFileLineAndKey) {
  EXPECT_EQ(error_of("duration = 1\n[[controller]]\ntype = \"enmpc\"\nnu = 9\n"),
            "bad.toml:4: controller[0].nu: must be an integer in 1..6 (got 9)");
  EXPECT_EQ(error_of("duration = -1\n[[controller]]\ntype = \"enmpc\"\n"),
            "bad.toml:1: duration: must be a finite number in (0, 3600] s (got -1)");
  EXPECT_EQ(error_of("[reference]\nspeeed = 2\n[[controller]]\ntype = \"enmpc\"\n"),
            "bad.toml:2: reference.speeed: unknown key (did you mean reference.speed?) (see "
            "docs/scenarios.md)");
  EXPECT_EQ(error_of("duraton = 1\n[[controller]]\ntype = \"enmpc\"\n"),
            "bad.toml:1: duraton: unknown key (did you mean duration?) (see docs/scenarios.md)");
  EXPECT_EQ(error_of("[reference]\nbogus = 2\n[[controller]]\ntype = \"enmpc\"\n"),
            "bad.toml:2: reference.bogus: unknown key (see docs/scenarios.md)");  // nothing near
  EXPECT_EQ(error_of("[[controller]]\ntype = \"enmpc\"\nschedul = [1, 1]\n"),
            "bad.toml:3: controller[0].schedul: is not a parameter of controller enmpc (did you "
            "mean schedule?) (its parameters: formulation, nu, Ts, Q, Pi, K, pj, integral_limit, "
            "node_budget, delay, current_weight, neutral_point_weight, flux_reference_rule, "
            "flux_weight, flux_reference, flux_reference_min, flux_reference_time, offset_time, "
            "load_observer_time, flux_max, current_max, load_knowledge, preview, flux_source, "
            "flux_estimator, flux_crossover, precision, schedule)");
  // A number with its unit written in: the message names the unit and the range.
  EXPECT_EQ(error_of("duration = \"1 s\"\n[[controller]]\ntype = \"enmpc\"\n"),
            "bad.toml:1: duration: must be a finite number in (0, 3600] s, without quotes (got the "
            "string \"1 s\")");
  EXPECT_EQ(error_of("[[controller]]\ntype = \"enmpc\"\nnu = \"2\"\n"),
            "bad.toml:3: controller[0].nu: must be an integer in 1..6, without quotes (got the "
            "string \"2\")");
  EXPECT_EQ(error_of("vdc = \"400\"\n[[controller]]\ntype = \"enmpc\"\n"),
            "bad.toml:1: vdc: must be a finite number in (0, 10000] V, without quotes (got the "
            "string \"400\")");
  EXPECT_EQ(error_of("[[controller]]\ntype = \"enmpc\"\nnu = 1.5\n"),
            "bad.toml:3: controller[0].nu: must be an integer");
  EXPECT_EQ(error_of("[[controller]]\ntype = \"mpc\"\n"),
            "bad.toml:2: controller[0].type: must be enmpc, dtc, foc, lmpc or fcs-mpc (got mpc)");
  EXPECT_EQ(error_of("duration = 1\n"),
            "bad.toml:1: controller: a scenario needs at least one [[controller]] table");
  EXPECT_EQ(error_of("[[controller]]\ntype = \"enmpc\"\n[[controller]]\ntype = \"enmpc\"\n"),
            "bad.toml:3: controller[1].label: 'ENMPC' and controller[0].label 'ENMPC' both name "
            "the output folder 'enmpc' (a label's letters and digits in lower case): make them "
            "differ in letters or digits");
  EXPECT_EQ(error_of("[[controller]]\ntype = \"enmpc\"\nload_knowledge = \"psychic\"\n"),
            "bad.toml:3: controller[0].load_knowledge: must be none or measured (got psychic)");
  EXPECT_EQ(error_of("[plant]\nLm = 0.03\n[[controller]]\ntype = \"enmpc\"\n"),
            "bad.toml:3: controller[0]: plant parameters: Lm must be < sqrt(Ls*Lr) (leakage "
            "coefficient sigma > 0)");
  const std::string syntax = error_of("duration = = 1\n");
  EXPECT_EQ(syntax.rfind("bad.toml:1: TOML syntax:", 0), 0u) << syntax;
  // Checked against Nu once the controller's keys are all read: at the [[controller]] table.
  EXPECT_EQ(error_of("[[controller]]\ntype = \"enmpc\"\nnu = 3\nschedule = [1, 4]\n"),
            "bad.toml:1: controller[0]: controller.schedule must list 3..16 step lengths of 1..100 "
            "Ts");
}

}  // namespace
}  // namespace enmpc::sim
