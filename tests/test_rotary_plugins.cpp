// The rotary machines as plug-ins (src/sim/plugins/induction.hpp and pmsm.hpp): each machine x
// controller runs from the CLI flags and from its scenario file and tracks its own experiment
// (0 -> 100 rad/s, docs/machines.md); the pairs a controller does not run on are refused in one
// line; speeds and loads are range-checked in the machine's units; summary.json records the
// machine.
// The rms bounds are about 3x the figures measured at the wiring (docs/machines.md).

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "child_process.hpp"

namespace enmpc {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / fmt::format("enmpc_rotary_{}_{}", ::getpid(), name);
}

nlohmann::json summary_of(const fs::path& folder) {
  std::ifstream in(folder / "summary.json");
  return nlohmann::json::parse(in);
}

struct Case {
  const char* machine;
  const char* controller;
  double rms_bound;  // [rad/s] over t >= 0.5 s
  double measured;   // [rad/s] at the wiring
};

// Measured with `enmpc run --machine M --controller C` (docs/machines.md).
constexpr Case kCases[] = {
    {"induction", "enmpc", 0.03, 0.0088}, {"induction", "foc", 0.16, 0.0526},
    {"induction", "dtc", 0.45, 0.147},    {"pmsm", "foc", 0.4, 0.124},
    {"pmsm", "enmpc", 0.2, 0.069},
};

TEST(RotaryPlugins, EachMachineAndControllerTracksFromTheFlags) {
  for (const Case& c : kCases) {
    const fs::path out = temp(fmt::format("{}_{}", c.machine, c.controller));
    const test::Finished r = test::run_enmpc(
        {"run", "--machine", c.machine, "--controller", c.controller, "--out", out.string()},
        temp("log"));
    ASSERT_EQ(r.exit_code, 0) << c.machine << " " << c.controller << ": " << r.err;
    const nlohmann::json s = summary_of(out);
    EXPECT_EQ(s["status"], "ok");
    EXPECT_EQ(s["machine"]["type"], c.machine);
    EXPECT_LT(s["rms_speed_error"].get<double>(), c.rms_bound) << c.machine << " " << c.controller;
    // ENMPC holds the current limit (FOC only limits its reference, DTC has none).
    if (std::string(c.controller) == "enmpc")
      EXPECT_EQ(s["constraint_violations"].get<double>(), 0) << c.machine;
    fs::remove_all(out);
  }
}

// The PMSM on the three-level NPC inverter under ENMPC (generic search, Q_np = 100 /V^2):
// measured 0.069 rad/s with all three levels used; FOC does not run there.
TEST(RotaryPlugins, ThePmsmOnTheNpcInverterTracksUnderEnmpc) {
  const fs::path out = temp("pmsm_npc3");
  const test::Finished r = test::run_enmpc(
      {"run", "--machine", "pmsm", "--converter", "npc3", "--out", out.string()}, temp("log"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = summary_of(out);
  EXPECT_EQ(s["converter"]["type"], "npc3");
  EXPECT_EQ(s["machine"]["type"], "pmsm");
  EXPECT_LT(s["rms_speed_error"].get<double>(), 0.2);
  EXPECT_EQ(s["constraint_violations"].get<double>(), 0);
  fs::remove_all(out);
  const test::Finished foc = test::run_enmpc({"run", "--machine", "pmsm", "--converter", "npc3",
                                              "--controller", "foc", "--out", out.string()},
                                             temp("log"));
  EXPECT_EQ(foc.exit_code, 2);
  EXPECT_EQ(foc.lines(), 1) << foc.err;
  EXPECT_NE(foc.err.find("controller foc does not run on machine pmsm with converter npc3 (it "
                         "runs on: lim on 2l, lim-end-effects on 2l, induction on 2l, pmsm on 2l)"),
            std::string::npos)
      << foc.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RotaryPlugins, SummaryRecordsTheMachineWithAllItsParameters) {
  const fs::path out = temp("summary");
  const test::Finished r = test::run_enmpc(
      {"run", "--machine", "induction", "--duration", "0.01", "--out", out.string()}, temp("log"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json p = summary_of(out)["machine"]["parameters"];
  // Krause's 3-hp machine: rs = 0.435 ohm, r'r = 0.816 ohm, XM = 26.13 ohm at 60 Hz, J = 0.089.
  EXPECT_EQ(p["Rs"], 0.435);
  EXPECT_EQ(p["Rr"], 0.816);
  EXPECT_NEAR(p["Lm"].get<double>(), 26.13 / (120 * 3.14159265358979), 1e-12);
  EXPECT_EQ(p["pole_pairs"], 2.0);
  EXPECT_EQ(p["J"], 0.089);
  EXPECT_EQ(p["B"], 0.0);
  fs::remove_all(out);
}

TEST(RotaryPlugins, TheScenarioFilesRunEveryControllerAndTrack) {
  for (const auto& [name, count] : {std::pair{"induction", 3}, std::pair{"pmsm", 2}}) {
    const fs::path out = temp(fmt::format("file_{}", name));
    const test::Finished r = test::run_enmpc(
        {"run",
         (fs::path(ENMPC_SOURCE_DIR) / "scenarios/machines" / (std::string(name) + ".toml"))
             .string(),
         "--out", out.string()},
        temp("log"));
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    int runs = 0;
    for (const Case& c : kCases) {
      if (std::string(c.machine) != name) continue;
      for (const auto& entry : fs::directory_iterator(out)) {
        if (!fs::exists(entry.path() / "summary.json")) continue;
        const nlohmann::json s = summary_of(entry.path());
        if (entry.path().filename().string().rfind(c.controller, 0) != 0) continue;
        EXPECT_EQ(s["machine"]["type"], name);
        EXPECT_LT(s["rms_speed_error"].get<double>(), c.rms_bound) << entry.path();
        ++runs;
      }
    }
    EXPECT_EQ(runs, count) << name;
    fs::remove_all(out);
  }
}

TEST(RotaryPlugins, UndefinedPairsAreRefusedInOneLineWithExitCode2) {
  const fs::path out = temp("refused");
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"run", "--machine", "induction", "--controller", "lmpc", "--out", out.string()},
       "controller lmpc does not run on machine induction with converter 2l (it runs on: lim on "
       "2l)"},
      {{"run", "--machine", "pmsm", "--controller", "dtc", "--out", out.string()},
       "controller dtc does not run on machine pmsm with converter 2l (it runs on: lim on 2l, "
       "lim-end-effects on 2l, induction on 2l)"},
      // ENMPC runs on the induction machine with the NPC inverter (its generic search runs on
      // every pair); FOC does not.
      {{"run", "--machine", "induction", "--converter", "npc3", "--controller", "foc", "--out",
        out.string()},
       "controller foc does not run on machine induction with converter npc3"},
      // The LIM keeps its range and message; a rotary machine has its own, in rad/s and N m.
      {{"run", "--speed", "20", "--out", out.string()},
       "--speed must be a finite number in [-10, 10] m/s (got 20)"},
      {{"run", "--machine", "induction", "--speed", "2e4", "--out", out.string()},
       "--speed must be a finite number in [-10000, 10000] rad/s (got 20000)"},
      {{"run", "--machine", "induction", "--load", "-2e5", "--out", out.string()},
       "--load must be a finite number in [-100000, 100000] N m (got -200000)"},
  };
  for (const auto& [args, expected] : cases) {
    const test::Finished r = test::run_enmpc(args, temp("log"));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.lines(), 1) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(RotaryPlugins, AScenarioFileChecksSpeedsInItsMachinesUnits) {
  const fs::path file = temp("fast.toml"), out = temp("fast_out");
  // 500 rad/s is a rotary speed (the LIM's range is 10 m/s), 1e5 rad/s is none.
  std::ofstream(file) << "duration = 0.01\n[reference]\nspeed = 500.0\n[machine]\ntype = "
                         "\"induction\"\n[[controller]]\ntype = \"foc\"\n";
  test::Finished r = test::run_enmpc({"run", file.string(), "--out", out.string()}, temp("log"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(file) << "duration = 0.01\n[reference]\nbreakpoints = [[0, 0], [1, 1e5]]\n"
                         "[machine]\ntype = \"induction\"\n[[controller]]\ntype = \"foc\"\n";
  fs::remove_all(out);
  r = test::run_enmpc({"run", file.string(), "--out", out.string()}, temp("log"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.lines(), 1) << r.err;
  EXPECT_NE(r.err.find("[-10000, 10000] rad/s"), std::string::npos) << r.err;
  fs::remove_all(out);
  fs::remove(file);
}

}  // namespace
}  // namespace enmpc
