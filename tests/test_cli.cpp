// The enmpc executable: bad flags are refused with one line naming the flag, exit code 2 and
// nothing written; a good run writes the documented files.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code;
  std::string out, err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Per-process folders: ctest runs the tests of this file in parallel processes.
fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("enmpc_cli_" + std::to_string(::getpid()) + "_" + name);
}

// `env`: assignments put before the command, e.g. "PATH=/nonexistent".
Outcome run(const std::string& args, const std::string& env = "") {
  const fs::path dir = scratch("io");
  fs::create_directories(dir);
  const std::string command = env + " " + std::string(ENMPC_EXECUTABLE) + " " + args + " >" +
                              (dir / "stdout").string() + " 2>" + (dir / "stderr").string();
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "stdout"),
          slurp(dir / "stderr")};
}

fs::path fresh_out(const std::string& name) {
  const fs::path out = scratch(name);
  fs::remove_all(out);
  return out;
}

void expect_rejected(const std::string& args, const std::string& flag) {
  const fs::path out = fresh_out("rejected");
  const Outcome o = run("run --out " + out.string() + " " + args);
  EXPECT_EQ(o.exit_code, 2) << args;
  EXPECT_NE(o.err.find(flag), std::string::npos) << args << " -> " << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_FALSE(fs::exists(out)) << args << " wrote " << out;
}

TEST(Cli, RejectsOutOfRangeAndMalformedFlags) {
  expect_rejected("--duration -1", "--duration");
  expect_rejected("--duration 0", "--duration");
  expect_rejected("--nu 0", "--nu");
  expect_rejected("--nu 7", "--nu");
  expect_rejected("--vdc 0", "--vdc");
  expect_rejected("--vdc -400", "--vdc");
  expect_rejected("--vdc nan", "--vdc");
  expect_rejected("--speed inf", "--speed");
  expect_rejected("--pj -1", "--pj");
  expect_rejected("--nu two", "--nu");
  expect_rejected("--rs-scale 0", "--rs-scale");
  expect_rejected("--delay 2", "--delay");
  expect_rejected("--schedule 1,0,4", "--schedule");
  // Checked against Nu once every key is read: named by its key.
  expect_rejected("--nu 3 --schedule 1,4", "controller.schedule must list 3..16 step lengths");
  expect_rejected("--load-knowledge psychic", "--load-knowledge");
  expect_rejected("--no-such-flag", "--no-such-flag");
  // A setting of the other ENMPC formulation, and settings enmpc does not have.
  expect_rejected("--formulation tradeoff --pi 3",
                  "controller.Pi is read with formulation = \"paper\" only");
  expect_rejected("--set controller.flux_weight=3e6",
                  "controller.flux_weight is read with formulation = \"tradeoff\" or "
                  "flux_reference_rule = \"loss-minimising\" only");
  expect_rejected("--terminal-weight 0.5", "--terminal-weight");
  expect_rejected("--integral-prediction frozen", "--integral-prediction");
  expect_rejected("--flux-estimator low-pass", "--flux-estimator");
  // A value with a real line break (printf in /bin/sh) is echoed on one line.
  expect_rejected("--load-knowledge \"$(printf 'two\\nlines')\"", "--load-knowledge");
}

// A flag several controllers share (--nu of ENMPC 1..6 and LMPC 1..5, --carrier of FOC
// 10 Hz..1 MHz and LMPC 100 Hz..100 kHz) takes the range of the run's controller.
TEST(Cli, ASharedFlagHasTheRangeOfTheRunsController) {
  for (const std::string& args :
       {std::string("--nu 6 --duration 0.0002"),
        std::string("--controller foc --carrier 200000 --duration 0.0002")}) {
    const fs::path out = fresh_out("shared");
    const Outcome o = run("run --quiet --no-trace " + args + " --out " + out.string());
    EXPECT_EQ(o.exit_code, 0) << args << " -> " << o.err;
    fs::remove_all(out);
  }
  expect_rejected("--controller lmpc --nu 6", "--nu must be an integer in 1..5 moves (got 6)");
  expect_rejected("--controller lmpc --carrier 200000",
                  "--carrier must be a finite number in [100, 100000] Hz (got 200000)");
  expect_rejected("--nu 7", "--nu must be an integer in 1..6 (got 7)");
}

TEST(Cli, HelpExplainsFlagsWithUnitsAndDefaults) {
  const Outcome o = run("run --help");
  EXPECT_EQ(o.exit_code, 0);
  for (const char* text :
       {"--speed FLOAT=2", "in [-10, 10] m/s", "--vdc FLOAT=400", "in (0, 10000] V", "--nu INT=1",
        "in 1..6", "--pj", "--rs-scale", "--true-flux", "--duration", "in (0, 3600] s"})
    EXPECT_NE(o.out.find(text), std::string::npos) << text;
}

TEST(Cli, ShortRunWritesTraceAndSummary) {
  const fs::path out = fresh_out("short");
  const Outcome o = run("run --duration 0.05 --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("summary.json"), std::string::npos);
  const std::string trace = slurp(out / "trace.csv");
  EXPECT_EQ(std::count(trace.begin(), trace.end(), '\n'), 1 + 500);
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  for (const char* key :
       {"plant", "controller", "vdc", "transitions_per_s", "device_switching_hz", "rms_speed_error",
        "max_speed_error", "settling_time_start", "settling_time_load", "max_flux", "max_current",
        "constraint_violations", "infeasible_steps", "controller_ns"})
    EXPECT_TRUE(summary.contains(key)) << key;
  for (const char* key : {"Rs", "Rr", "Ls", "Lr", "Lm", "h", "M", "D", "np"})
    EXPECT_TRUE(summary["plant"].contains(key)) << key;
  for (const char* key : {"mean", "p99", "max"})
    EXPECT_TRUE(summary["controller_ns"].contains(key)) << key;
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_FALSE(fs::exists(out / "trace.csv.partial"));
}

TEST(Cli, FlagsReachTheScenario) {
  const fs::path out = fresh_out("flags");
  const Outcome o =
      run("run --duration 0.02 --nu 2 --pj 7 --vdc 350 --rs-scale 1.5 --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto s = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(s["controller"]["Nu"], 2);
  EXPECT_EQ(s["controller"]["P"][1], 7.0);
  EXPECT_EQ(s["vdc"], 350.0);
  EXPECT_NEAR(s["plant"]["Rs"].get<double>(), 1.5 * 5.3685, 1e-12);
  EXPECT_NEAR(s["controller"]["model"]["Rs"].get<double>(), 5.3685, 1e-12);
}

}  // namespace

namespace {

TEST(CliScenario, FlagsOverrideTheFileAndEachControllerGetsAFolder) {
  const fs::path dir = scratch("scenario");
  fs::create_directories(dir);
  {
    std::ofstream file(dir / "two.toml");
    file << "duration = 0.5\n[reference]\nspeed = 1.0\n"
            "[[controller]]\ntype = \"enmpc\"\nlabel = \"Nu two\"\nnu = 2\n"
            "[[controller]]\ntype = \"enmpc\"\nlabel = \"Heavy Pj\"\npj = 50\n";
  }
  const fs::path out = dir / "out";
  const Outcome o =
      run("run " + (dir / "two.toml").string() + " --duration 0.02 --pj 3 --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto a = nlohmann::json::parse(slurp(out / "nu-two" / "summary.json"));
  const auto b = nlohmann::json::parse(slurp(out / "heavy-pj" / "summary.json"));
  EXPECT_EQ(a["duration"], 0.02);           // flag over file
  EXPECT_EQ(a["controller"]["Nu"], 2);      // file over default
  EXPECT_EQ(a["controller"]["P"][0], 3.0);  // flag over default
  EXPECT_EQ(b["controller"]["P"][0], 3.0);  // flag over file
  EXPECT_EQ(a["reference_breakpoints"][1][1], 1.0);
  const std::string table = slurp(out / "comparison.md");
  // 0.02 s ends before the ramp: nothing to judge tracking by, and the label says so.
  EXPECT_NE(table.find("| Nu two (tracking n/a"), std::string::npos) << table;
  EXPECT_NE(table.find("| Heavy Pj (tracking n/a"), std::string::npos) << table;
}

TEST(CliScenario, BadFileIsRefusedWithFileLineAndKeyAndNothingWritten) {
  const fs::path dir = scratch("badfile");
  fs::create_directories(dir);
  {
    std::ofstream file(dir / "bad.toml");
    file << "duration = 1\n[[controller]]\ntype = \"enmpc\"\nwobble = 3\n";
  }
  const fs::path out = dir / "out";
  const Outcome o = run("run " + (dir / "bad.toml").string() + " --out " + out.string());
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("bad.toml:4: controller[0].wobble: is not a parameter of controller "
                       "enmpc (its parameters: formulation, nu, Ts, "),
            std::string::npos)
      << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_FALSE(fs::exists(out));
  const Outcome missing = run("run " + (dir / "nope.toml").string() + " --out " + out.string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.toml: cannot read the scenario file: No such file"),
            std::string::npos)
      << missing.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace

namespace {

TEST(CliBenchRt, BadFlagsAreRefusedWithOneLine) {
  for (const auto& [args, flag] : std::vector<std::pair<std::string, std::string>>{
           {"bench --max-nu 9", "--max-nu"},
           {"bench --repeats 0", "--repeats"},
           {"rt --duration -1", "--duration"},
           {"rt --nu 0", "--nu"},
           {"rt --speed nan", "--speed"},
           {"rt --node-budget -5", "--node-budget"},
           {"run --set controller.node_budget=-5", "--set controller.node_budget must be"},
           {"run --set controller.node_budget=2.5", "--set controller.node_budget must be"}}) {
    const Outcome o = run(args);
    EXPECT_EQ(o.exit_code, 2) << args;
    EXPECT_NE(o.err.find(flag), std::string::npos) << args << " -> " << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  }
}

TEST(CliBenchRt, NodeBudgetReachesTheSummary) {
  const fs::path out = fresh_out("budget");
  const Outcome o =
      run("run --duration 0.05 --nu 4 --set controller.node_budget=300 --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto s = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(s["controller"]["node_budget"], 300.0);
  EXPECT_GT(s["budget_exhausted_steps"].get<long>(), 0);
}

}  // namespace
