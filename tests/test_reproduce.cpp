// enmpc-reproduce, the study tool of studies/reproduction: it draws every figure, writes its page
// and runs under --out only (lock files included), copies the page over a study folder with
// --study, and refuses bad input in one line with exit code 2 and nothing written.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace {

namespace fs = std::filesystem;
using enmpc::test::Finished;
using enmpc::test::slurp;

const fs::path kSource = ENMPC_SOURCE_DIR;
const char* const kScenarios[] = {"fig3_high_speed", "fig4_low_speed",        "fig5_rs_plus50",
                                  "fig5_rs_minus50", "fig6_switching_weight", "fig7_constraints"};

// Per-process folders: ctest runs the tests of this file in parallel processes.
fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("enmpc_reproduce_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Finished reproduce(const fs::path& dir, std::vector<std::string> args,
                   const std::vector<std::string>& env = {}) {
  const std::vector<std::string> inputs = {
      "--quick", "--scenarios", (kSource / "scenarios").string(), "--template",
      (kSource / "studies" / "reproduction" / "README.template.md").string()};
  args.insert(args.begin(), inputs.begin(), inputs.end());
  return enmpc::test::run_enmpc(args, dir / "log", env);
}

// Lock files and manifests below `folder` (the output sets' own files).
std::vector<std::string> set_files(const fs::path& folder) {
  std::vector<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.ends_with(".enmpc-lock") || name == "enmpc-manifest.json" ||
        name.ends_with(".partial"))
      found.push_back(entry.path().string());
  }
  return found;
}

// --quick runs last 50 ms, which holds no load step: the figures adapt and all six sets are
// drawn. Without gnuplot the tool is refused up front, writing nothing.
TEST(Reproduce, QuickReproductionDrawsEveryFigureAndRefusesWithoutGnuplot) {
  const fs::path dir = scratch("quick");
  const fs::path study = dir / "study";
  fs::create_directories(study);
  { std::ofstream(study / "CMakeLists.txt") << "the tool's own files stay\n"; }
  const Finished o = reproduce(dir, {"--out", (dir / "out").string(), "--study", study.string()});
  EXPECT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(o.err, "");
  const std::string page = slurp(dir / "out" / "page" / "README.md");
  EXPECT_NE(page.find("| claim | paper | ours |"), std::string::npos);
  EXPECT_NE(page.find("--quick"), std::string::npos);
  EXPECT_NE(page.find("1542 /s"), std::string::npos);
  EXPECT_EQ(page.find("figures not drawn"), std::string::npos);
  for (const char* name : kScenarios)
    for (const char* figure : {"speed.png", "currents.svg", "switching.png"}) {
      const fs::path drawn = dir / "out" / "page" / "figures" / name / figure;
      EXPECT_GT(fs::file_size(drawn), 1000u) << name;
      EXPECT_EQ(slurp(study / "figures" / name / figure), slurp(drawn)) << name;
    }
  EXPECT_TRUE(fs::exists(dir / "out" / "runs" / "fig3_high_speed" / "enmpc" / "summary.json"));

  // --study: the page over the study folder, nothing else touched, no set files left there.
  EXPECT_EQ(slurp(study / "README.md"), page);
  EXPECT_EQ(slurp(study / "CMakeLists.txt"), "the tool's own files stay\n");
  EXPECT_EQ(set_files(study), std::vector<std::string>{});
  // Nothing beside the inputs either (the tool once locked figure folders in the source tree).
  EXPECT_EQ(set_files(kSource / "scenarios"), std::vector<std::string>{});
  EXPECT_EQ(set_files(kSource / "studies" / "reproduction"), std::vector<std::string>{});

  const Finished bare = reproduce(dir, {"--out", (dir / "out2").string()}, {"PATH=/nonexistent"});
  EXPECT_EQ(bare.exit_code, 2) << bare.err;
  EXPECT_NE(bare.err.find("gnuplot"), std::string::npos) << bare.err;
  EXPECT_EQ(bare.lines(), 1) << bare.err;
  EXPECT_FALSE(fs::exists(dir / "out2"));
  fs::remove_all(dir);
}

TEST(Reproduce, BadInputIsRefusedInOneLineWritingNothing) {
  const fs::path dir = scratch("bad");
  const fs::path out = dir / "out";
  const Finished scenarios = enmpc::test::run_enmpc(
      {"--quick", "--scenarios", (dir / "none").string(), "--out", out.string()}, dir / "log");
  EXPECT_EQ(scenarios.exit_code, 2);
  EXPECT_NE(scenarios.err.find("fig3_high_speed.toml: cannot read the scenario file"),
            std::string::npos)
      << scenarios.err;
  for (const auto& [args, expected] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--out", out.string(), "--template", (dir / "none.md").string()}, "--template"},
           {{"--out", out.string(), "--study", (dir / "none").string()}, "--study"}}) {
    const Finished o = reproduce(dir, args);
    EXPECT_EQ(o.exit_code, 2) << o.err;
    EXPECT_NE(o.err.find(expected), std::string::npos) << o.err;
    EXPECT_EQ(o.lines(), 1) << o.err;
  }
  const Finished flag = enmpc::test::run_enmpc({"--bogus"}, dir / "log");
  EXPECT_EQ(flag.exit_code, 2) << flag.err;
  EXPECT_NE(flag.err.find("--bogus"), std::string::npos) << flag.err;
  EXPECT_EQ(flag.lines(), 1) << flag.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

}  // namespace
