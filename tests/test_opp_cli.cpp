// `enmpc opp` as a user meets it: a small table written whole, bad flags refused in one line
// with exit code 2 and nothing written.

#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "child_process.hpp"

namespace {

namespace fs = std::filesystem;
using enmpc::test::run_enmpc;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("enmpc_test_opp_cli_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(OppCli, WritesASmallCsvTable) {
  const fs::path dir = scratch("csv");
  const auto r = run_enmpc({"opp", "--max-angles", "2", "--m-min", "0.5", "--m-step", "0.25",
                            "--quiet", "--out", (dir / "t.csv").string()},
                           dir / "log");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = enmpc::test::slurp(dir / "t.csv");
  EXPECT_EQ(text.rfind("d,pulse_number,m,flux_distortion,first_level,alpha_1,alpha_2\n", 0), 0u);
  // d = 1, 2 on m = 0.5, 0.75, 1.0, 1.25, 4/π: ten rows and the header.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 11);
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(OppCli, CompareGivesTheRatioAgainstSvpwm) {
  const fs::path dir = scratch("compare");
  const auto r = run_enmpc({"opp", "--compare", "15,31"}, dir / "log");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("SVPWM / OPP, N = 31"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| 0.50 |"), std::string::npos) << r.out;
}

TEST(OppCli, BadFlagsAreOneLineExitTwoAndWriteNothing) {
  const fs::path dir = scratch("bad");
  const std::string out = (dir / "t.csv").string();
  const std::vector<std::vector<std::string>> cases{
      {"--m-step", "0", "--out", out},
      {"--m-step", "nan", "--out", out},
      {"--m-min", "abc", "--out", out},
      {"--max-angles", "61", "--out", out},
      {"--min-angles", "5", "--max-angles", "3", "--out", out},
      {"--out", (dir / "t.txt").string()},
      {"--out", (dir / "missing" / "t.csv").string()},
      {"--out", dir.string() + "/"},
      {"--compare", "2", "--out", out}};
  for (const auto& flags : cases) {
    std::vector<std::string> args{"opp"};
    args.insert(args.end(), flags.begin(), flags.end());
    const auto r = run_enmpc(args, dir / "log");
    EXPECT_EQ(r.exit_code, 2) << flags[0] << " " << flags[1] << ": " << r.err;
    EXPECT_EQ(r.lines(), 1) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
