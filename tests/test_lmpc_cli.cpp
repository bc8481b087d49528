// `enmpc run` with the linearised MPC: --controller lmpc runs it, bad settings (N < Nu, N = 0,
// negative weights, NaN, unknown solver) are refused with one line, exit code 2, nothing written.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("enmpc_lmpc_cli_" + std::to_string(::getpid()) + "_" + name);
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Outcome {
  int exit_code;
  std::string err;
};

Outcome run(const std::string& args) {
  const fs::path dir = scratch("io");
  fs::create_directories(dir);
  const std::string command = std::string(ENMPC_EXECUTABLE) + " " + args + " >" +
                              (dir / "stdout").string() + " 2>" + (dir / "stderr").string();
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "stderr")};
}

void expect_refused(const std::string& args, const std::string& words) {
  const fs::path out = scratch("out");
  fs::remove_all(out);
  const Outcome o = run("run --out " + out.string() + " " + args);
  EXPECT_EQ(o.exit_code, 2) << args;
  EXPECT_NE(o.err.find(words), std::string::npos) << args << " -> " << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_FALSE(fs::exists(out)) << args;
}

fs::path scenario(const std::string& name, const std::string& controller_lines) {
  const fs::path path = scratch(name + ".toml");
  std::ofstream(path) << "duration = 0.01\n[[controller]]\ntype = \"lmpc\"\n" << controller_lines;
  return path;
}

TEST(LmpcCli, BadSettingsAreRefusedWithOneLine) {
  // LMPC's keys without a flag of their own go through --set; --nu and --carrier are the run's
  // controller's.
  expect_refused("--controller lmpc --set controller.n=0",
                 "--set controller.n must be an integer in 1..20");
  expect_refused("--controller lmpc --set controller.n=1 --nu 2",
                 "prediction horizon N must be in Nu");
  expect_refused("--controller lmpc --nu 6", "--nu must be an integer in 1..5");
  expect_refused("--controller lmpc --set controller.solver=cplex",
                 "--set controller.solver must be ipopt or active-set");
  expect_refused("--controller lmpc --carrier nan", "--carrier");
  expect_refused("--controller mpc", "--controller must be enmpc, dtc, foc");
  expect_refused("--controller mpc", "lmpc or fcs-mpc (got mpc)");
  expect_refused(scenario("negative", "Q = -1.0\n").string(), "controller[0].Q: must be");
  expect_refused(scenario("nan", "flux_weight = nan\n").string(), "controller[0].flux_weight");
  expect_refused(scenario("zero_r", "R = 0.0\n").string(), "controller[0].R: must be");
  expect_refused(scenario("n_below_nu", "n = 2\nnu = 3\n").string(),
                 "prediction horizon N must be in Nu..20");
  expect_refused(scenario("sides", "polygon_sides = 8\n").string(), "controller[0].polygon_sides");
  expect_refused(scenario("file", "").string() + " --controller lmpc",
                 "--controller selects the default experiment");
}

TEST(LmpcCli, ControllerLmpcRunsTheDefaultExperimentAndCountsSolverFailures) {
  const fs::path out = scratch("good");
  fs::remove_all(out);
  const Outcome o = run("run --controller lmpc --duration 0.01 --quiet --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json s = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(s["controller"]["type"], "lmpc");
  EXPECT_EQ(s["label"], "LMPC");
  EXPECT_EQ(s["solver_failures"], 0);
  EXPECT_EQ(s["controller"]["N"], 10);
  EXPECT_EQ(s["controller"]["Nu"], 2);

  // Ipopt stopped after one iteration: every step falls back, and summary.json says so.
  fs::remove_all(out);
  const Outcome f =
      run("run --controller lmpc --set controller.solver=ipopt --set controller.max_iterations=1 "
          "--duration 0.002 --quiet --out " +
          out.string());
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const nlohmann::json failed = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(failed["solver_failures"], 20);
  EXPECT_EQ(failed["controller"]["solver"], "ipopt");
  fs::remove_all(out);
}

}  // namespace
