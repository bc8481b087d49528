// The enmpc executable hardened: a run whose plant diverges exits non-zero, leaves a
// summary marked failed and no trace; two runs of every scenario write identical files but
// for the wall-time field controller_ns.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("enmpc_hcli_" + std::to_string(::getpid()) + "_" + name);
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int run(const std::string& args, const fs::path& log) {
  const std::string command =
      std::string(ENMPC_EXECUTABLE) + " " + args + " >" + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(HardeningCli, DivergingRunExitsNonZeroWithAFailedSummaryAndNoTrace) {
  const fs::path dir = scratch("diverge");
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream toml(dir / "diverges.toml");
    toml << "name = \"diverges\"\nduration = 0.05\n[plant]\nsubsteps = 1\nh = 0.0001\n"
            "[[controller]]\ntype = \"enmpc\"\nlabel = \"ENMPC\"\n";
  }
  const fs::path out = dir / "out";
  const int code = run("run " + (dir / "diverges.toml").string() + " --quiet --out " + out.string(),
                       dir / "log");
  EXPECT_EQ(code, 1) << slurp(dir / "log");
  const std::string log = slurp(dir / "log");
  EXPECT_NE(log.find("diverged between t = "), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out / "enmpc" / "trace.csv"));
  EXPECT_FALSE(fs::exists(out / "enmpc" / "switching.csv"));
  ASSERT_TRUE(fs::exists(out / "enmpc" / "summary.json"));
  const nlohmann::json summary = nlohmann::json::parse(slurp(out / "enmpc" / "summary.json"));
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_NE(summary["failure"].get<std::string>().find("diverged"), std::string::npos);

  // The same file with enough sub-steps succeeds: the test can tell the two apart.
  const int fine =
      run("run " + (dir / "diverges.toml").string() +
              " --quiet --substeps 400 --duration 0.002 --out " + (dir / "fine").string(),
          dir / "log2");
  EXPECT_EQ(fine, 0) << slurp(dir / "log2");
  EXPECT_TRUE(fs::exists(dir / "fine" / "enmpc" / "trace.csv"));
  fs::remove_all(dir);
}

// Every file under `a` equals its twin under `b`; summary.json files without controller_ns.
int expect_same_tree(const fs::path& a, const fs::path& b) {
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    const fs::path twin = b / fs::relative(entry.path(), a);
    EXPECT_TRUE(fs::exists(twin)) << twin;
    if (entry.path().filename() == "enmpc-manifest.json") {
      // Its run id is per run and it hashes summary.json, timings included: the same files
      // must be listed.
      nlohmann::json x = nlohmann::json::parse(slurp(entry.path()));
      nlohmann::json y = nlohmann::json::parse(slurp(twin));
      EXPECT_NE(x["run_id"], y["run_id"]);
      std::vector<std::string> xs, ys;
      for (const auto& [file, digest] : x["files"].items()) xs.push_back(file);
      for (const auto& [file, digest] : y["files"].items()) ys.push_back(file);
      EXPECT_EQ(xs, ys) << entry.path();
    } else if (entry.path().filename() == "summary.json") {
      nlohmann::json x = nlohmann::json::parse(slurp(entry.path()));
      nlohmann::json y = nlohmann::json::parse(slurp(twin));
      EXPECT_TRUE(x.contains("controller_ns"));
      x.erase("controller_ns");
      y.erase("controller_ns");
      EXPECT_EQ(x, y) << entry.path();
    } else {
      EXPECT_EQ(slurp(entry.path()), slurp(twin)) << entry.path();
    }
    ++files;
  }
  return files;
}

TEST(HardeningCli, TwoRunsOfEveryScenarioWriteIdenticalFiles) {
  const fs::path dir = scratch("twice");
  fs::remove_all(dir);
  fs::create_directories(dir);
  int scenarios = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(ENMPC_SOURCE_DIR) / "scenarios")) {
    if (entry.path().extension() != ".toml") continue;
    const fs::path stem = dir / entry.path().stem();
    for (const char* copy : {"a", "b"}) {
      const int code = run("run " + entry.path().string() + " --quiet --duration 0.02 --out " +
                               (stem / copy).string(),
                           dir / "log");
      ASSERT_EQ(code, 0) << slurp(dir / "log");
    }
    EXPECT_GE(expect_same_tree(stem / "a", stem / "b"), 5) << entry.path();
    ++scenarios;
  }
  EXPECT_GE(scenarios, 6);
  fs::remove_all(dir);
}

}  // namespace
