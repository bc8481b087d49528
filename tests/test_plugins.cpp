// Selection of machine and converter (issue 12, src/sim/plugin_registry.hpp): scenario keys
// machine.type / converter.type with their tables, flags --machine / --converter, refusals.

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "sim/plugin_registry.hpp"
#include "sim/scenario.hpp"
#include "sim/scenario_file.hpp"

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
  for (ControllerKind k : {ControllerKind::kEnmpc, ControllerKind::kDtc, ControllerKind::kFoc,
                           ControllerKind::kLmpc}) {
    s.controller_kind = k;
    EXPECT_EQ(check_plugins(s), "") << controller_kind_name(k);
  }
  const nlohmann::json m = machine_json(s), c = converter_json(s);
  EXPECT_EQ(m["type"], "lim");
  EXPECT_EQ(m["parameters"]["Rs"], 5.3685);  // Table 2
  EXPECT_EQ(c["parameters"]["vdc"], 400.0);
}

TEST(Plugins, UnknownTypesAndKeysAreNamedWithWhatIsAllowed) {
  Scenario s;
  s.machine.type = "stepper";
  EXPECT_EQ(validate(s).rfind("machine.type must be lim", 0), 0u) << validate(s);
  s = Scenario{};
  s.converter.type = "matrix";
  EXPECT_EQ(validate(s).rfind("converter.type must be 2l", 0), 0u) << validate(s);
  s = Scenario{};
  s.machine.numbers["J"] = 0.1;
  EXPECT_EQ(validate(s),
            "machine.J is not a parameter of machine lim (its parameters are the [plant] table)");
  for (const PairEntry& p : pair_entries()) {
    EXPECT_NE(find_machine(p.machine), nullptr) << p.machine;
    EXPECT_NE(find_converter(p.converter), nullptr) << p.converter;
  }
}

TEST(Plugins, AScenarioFileChoosesThemInTheirTables) {
  const fs::path file = temp("ok.toml");
  std::ofstream(file) << "[machine]\ntype = \"lim\"\n[converter]\ntype = \"2l\"\n"
                         "[plant]\nRs = 4.0\n[[controller]]\ntype = \"enmpc\"\n";
  ScenarioFile loaded;
  std::string error;
  ASSERT_TRUE(load_scenario_file(file, loaded, error)) << error;
  ASSERT_EQ(loaded.runs.size(), 1u);
  EXPECT_EQ(loaded.runs[0].machine.type, "lim");
  EXPECT_EQ(loaded.runs[0].plant.Rs, 4.0);  // the LIM's parameters stay the [plant] table
  fs::remove(file);
}

TEST(Plugins, BadSelectionsAreRefusedInOneLineWithExitCode2) {
  const fs::path bad = temp("bad.toml");
  std::ofstream(bad) << "[machine]\ntype = \"lim\"\nRs = 3\n[[controller]]\ntype = \"enmpc\"\n";
  const fs::path out = temp("out");
  for (const auto& [args, expected] :
       {std::pair{std::vector<std::string>{"run", "--machine", "stepper", "--out", out.string()},
                  std::string("--machine must be lim")},
        std::pair{std::vector<std::string>{"run", "--converter", "npc9", "--out", out.string()},
                  std::string("--converter must be 2l")},
        std::pair{std::vector<std::string>{"run", bad.string(), "--out", out.string()},
                  std::string(":3: machine.Rs: is not a parameter of machine lim")}}) {
    const test::Finished r = test::run_enmpc(args, temp("log"));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.lines(), 1) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  fs::remove(bad);
}

}  // namespace
}  // namespace enmpc::sim
