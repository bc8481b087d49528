// `enmpc sweep` and `enmpc pareto` as a user runs them: the table does not depend on the
// thread count, on MPI ranks or on being killed and resumed; failing points are recorded;
// bad specs are refused with one line and nothing written.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "sim/figure_style.hpp"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code;
  std::string out, err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("enmpc_sweep_" + std::to_string(::getpid()) + "_" + name);
}

Outcome run(const std::string& args, const std::string& prefix = "") {
  const fs::path dir = scratch("io");
  fs::create_directories(dir);
  const std::string command = prefix + " " + std::string(ENMPC_EXECUTABLE) + " " + args + " >" +
                              (dir / "stdout").string() + " 2>" + (dir / "stderr").string();
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "stdout"),
          slurp(dir / "stderr")};
}

fs::path write_spec(const std::string& name, const std::string& text) {
  const fs::path dir = scratch("specs");
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

// 24 short points over two controllers and three axes.
const char* kSpec = R"(
name = "cli"
[base]
duration = 0.03
[base.reference]
speed = 1.0
ramp_time = 0.01
[base.load]
initial = 350.0
steps = [[0.02, 500.0]]
[[base.controller]]
type = "enmpc"
label = "ENMPC"
[[base.controller]]
type = "dtc"
label = "DTC, \"quoted\""
[[axis]]
key = "controller.pj"
logspace = [0.01, 100, 5]
[[axis]]
key = "controller.nu"
values = [1, 2]
[[axis]]
key = "controller.period"
values = [25e-6, 50e-6]
[[axis]]
key = "controller.force_band"
values = [20, 40, 60, 80, 100]
[[axis]]
key = "vdc"
values = [380, 420]
)";

// results.csv without the timing columns (wall_s, controller_ns.*), row by row.
std::vector<std::string> table_without_timing(const fs::path& csv) {
  std::istringstream in(slurp(csv));
  std::vector<std::string> lines;
  std::string line;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        fields.push_back(field);
        field.clear();
      } else {
        field += c;
      }
    }
    fields.push_back(field);
    if (keep.empty())
      for (const std::string& f : fields)
        keep.push_back(f != "wall_s" && f.rfind("controller_ns", 0) != 0);
    std::string kept;
    for (std::size_t i = 0; i < fields.size() && i < keep.size(); ++i)
      if (keep[i]) kept += fields[i] + ",";
    lines.push_back(kept);
  }
  return lines;
}

fs::path reference_sweep() {
  static const fs::path out = [] {
    const fs::path o = scratch("reference");
    fs::remove_all(o);
    const Outcome r = run("sweep " + write_spec("cli.toml", kSpec).string() +
                          " --quiet --no-trace "
                          "--threads 1 --out " +
                          o.string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return o;
  }();
  return out;
}

TEST(SweepCli, TwoThreadsGiveTheSameTableAsOne) {
  const fs::path ref = reference_sweep();
  const std::vector<std::string> one = table_without_timing(ref / "results.csv");
  ASSERT_EQ(one.size(), 1u + 20 + 20);  // ENMPC 5 x 2 x 2, DTC 2 x 5 x 2
  const fs::path out = scratch("two");
  fs::remove_all(out);
  const Outcome r = run("sweep " + write_spec("cli.toml", kSpec).string() +
                        " --quiet --no-trace --threads 2 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(table_without_timing(out / "results.csv"), one);
  EXPECT_FALSE(fs::exists(out / "points"));  // --no-trace writes no trace at all
  // --export rewrites the same file.
  const std::string csv = slurp(out / "results.csv");
  fs::remove(out / "results.csv");
  ASSERT_EQ(run("sweep --export " + out.string()).exit_code, 0);
  EXPECT_EQ(slurp(out / "results.csv"), csv);
  // The quoted label survives as one RFC 4180 field.
  EXPECT_NE(csv.find("\"DTC, \"\"quoted\"\"\""), std::string::npos);
}

TEST(SweepCli, KilledAtRandomMomentsThenResumedGivesTheUninterruptedTable) {
  const std::vector<std::string> expected = table_without_timing(reference_sweep() / "results.csv");
  const fs::path spec = write_spec("cli.toml", kSpec);
  // Kill moments spread over the length of an uninterrupted run (startup and export included).
  const auto started = std::chrono::steady_clock::now();
  const fs::path timed = scratch("timed");
  fs::remove_all(timed);
  ASSERT_EQ(
      run("sweep " + spec.string() + " --quiet --threads 2 --trace-every 7 --out " + timed.string())
          .exit_code,
      0);
  const auto length_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                             std::chrono::steady_clock::now() - started)
                             .count();
  std::mt19937 random(2026);
  int interrupted = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const fs::path out = scratch("killed");
    fs::remove_all(out);
    const pid_t child = fork();
    if (child == 0) {
      const int null = ::open("/dev/null", O_WRONLY);
      dup2(null, 2);
      dup2(null, 1);
      execl(ENMPC_EXECUTABLE, ENMPC_EXECUTABLE, "sweep", spec.c_str(), "--quiet", "--threads", "2",
            "--trace-every", "7", "--out", out.c_str(), nullptr);
      _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(
        std::uniform_int_distribution<long>(1, std::max(2L, length_ms * 9 / 10))(random)));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    interrupted += WIFSIGNALED(status);
    const Outcome r =
        run("sweep " + spec.string() + " --quiet --resume --trace-every 7 --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << "trial " << trial << ": " << r.err;
    EXPECT_EQ(table_without_timing(out / "results.csv"), expected) << "trial " << trial;
  }
  // Most kills must land inside a sweep, or the test proves nothing.
  EXPECT_GE(interrupted, 10);
}

TEST(SweepCli, AFailingPointIsRecordedAndTheSweepGoesOn) {
  const fs::path spec = write_spec("fails.toml", R"(
[base]
duration = 0.05
[base.plant]
substeps = 1
[[base.controller]]
type = "enmpc"
[[axis]]
key = "plant.h"
values = [0.027, 0.0001, 0.027]
)");
  const fs::path out = scratch("fails");
  fs::remove_all(out);
  const Outcome r = run("sweep " + spec.string() + " --no-trace --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = slurp(out / "results.csv");
  EXPECT_NE(csv.find(",failed,\"plant state diverged between"), std::string::npos) << csv;
  EXPECT_EQ(table_without_timing(out / "results.csv").size(), 4u);
  EXPECT_NE(r.out.find("1 of them failed"), std::string::npos) << r.out;
}

void expect_refused(const std::string& spec_text, const std::string& needle,
                    const std::string& flags = "") {
  const fs::path out = scratch("refused");
  fs::remove_all(out);
  const Outcome r = run("sweep " + write_spec("bad.toml", spec_text).string() + " --out " +
                        out.string() + " " + flags);
  EXPECT_EQ(r.exit_code, 2) << spec_text;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "wrote " << out;
}

TEST(SweepCli, BadSpecsAreRefusedWithOneLineAndNothingWritten) {
  const std::string base = "[base]\nduration = 0.01\n[[base.controller]]\ntype = \"enmpc\"\n";
  expect_refused("[[axis]]\nkey = \"controller.pjj\"\nvalues = [1]\n" + base, "axis[0].key");
  expect_refused("[[axis]]\nkey = \"controller.pj\"\nvalues = []\n" + base, "axis[0].values");
  expect_refused("[[axis]]\nkey = \"vdc\"\nvalues = [400, -1]\n" + base, "vdc");
  expect_refused("[[axis]]\nkey = \"plant.Lm\"\nvalues = [0.03]\n" + base, "plant.Lm = 0.03");
  expect_refused(
      "[[axis]]\nkey = \"vdc\"\nlinspace = [100, 500, 1001]\n[[axis]]\n"
      "key = \"controller.pj\"\nlinspace = [0, 1, 1000]\n" +
          base,
      "--yes");
}

TEST(SweepCli, ResumeRefusesADifferentSpecAndAnExistingStoreNeedsResume) {
  const fs::path out = scratch("resume");
  fs::remove_all(out);
  const std::string base = "[base]\nduration = 0.01\n[[base.controller]]\ntype = \"enmpc\"\n";
  const fs::path a = write_spec("a.toml", "[[axis]]\nkey = \"vdc\"\nvalues = [380, 400]\n" + base);
  const fs::path b = write_spec("b.toml", "[[axis]]\nkey = \"vdc\"\nvalues = [380, 420]\n" + base);
  ASSERT_EQ(run("sweep " + a.string() + " --quiet --out " + out.string()).exit_code, 0);
  const std::string csv = slurp(out / "results.csv");
  Outcome r = run("sweep " + b.string() + " --quiet --resume --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("different spec"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = run("sweep " + a.string() + " --quiet --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  // Resuming a finished sweep runs nothing and changes nothing.
  r = run("sweep " + a.string() + " --resume --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(0 run now"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(out / "results.csv"), csv);
}

TEST(ParetoCli, WritesTheFrontOfEachFamilyAndRefusesUnknownMetrics) {
  const fs::path ref = reference_sweep();
  const fs::path dir = scratch("pareto");
  fs::remove_all(dir);
  fs::copy(ref, dir);
  Outcome r = run("pareto " + dir.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = slurp(dir / "pareto.csv");
  EXPECT_EQ(csv.rfind("family,id,transitions_per_s,rms_speed_error,", 0), 0u) << csv;
  EXPECT_NE(csv.find("\r\nENMPC,"), std::string::npos);
  EXPECT_NE(csv.find("\r\n\"DTC, \"\"quoted\"\"\","), std::string::npos);
  // The paper's operating point: ENMPC Nu = 1, Pj = 1, at both Vdc values; no other point.
  const std::string op = slurp(dir / "pareto_op.dat");
  EXPECT_EQ(std::count(op.begin(), op.end(), '\n'), 1 + 2) << op;
  EXPECT_TRUE(fs::exists(dir / "pareto.png"));
  EXPECT_TRUE(fs::exists(dir / "pareto.svg"));
  // Each family in its controller's colour, the one a run's figures give it
  // (sim/figure_style.hpp); the axes in words with units; the spec's title.
  const std::string script = slurp(dir / "pareto.gp");
  for (int f = 0; f < 2; ++f) {
    const std::string header = slurp(dir / ("pareto_front_" + std::to_string(f) + ".dat"));
    const std::string type = header.rfind("ENMPC\t", 0) == 0 ? "enmpc" : "dtc";
    const std::string line = "'pareto_front_" + std::to_string(f) +
                             ".dat' using 1:2 with linespoints lw 2 dt 1 lc rgb '" +
                             enmpc::sim::controller_colour({type, ""}) + "'";
    EXPECT_NE(script.find(line), std::string::npos) << line << "\n" << script;
  }
  EXPECT_NE(script.find("set xlabel 'leg transitions [1/s]'"), std::string::npos) << script;
  EXPECT_NE(script.find("set ylabel 'rms speed error [m/s]'"), std::string::npos) << script;
  EXPECT_NE(script.find("set multiplot layout 1,1 title 'cli'"), std::string::npos) << script;
  r = run("pareto " + dir.string() + " --x no_such_metric");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_such_metric"), std::string::npos);
  r = run("pareto " + dir.string() + " --x \"a'b\"");
  EXPECT_EQ(r.exit_code, 2);
}

#ifdef ENMPC_MPIRUN
TEST(SweepCli, ThreeMpiRanksGiveTheSameTableAsALocalRun) {
  const std::vector<std::string> expected = table_without_timing(reference_sweep() / "results.csv");
  const fs::path out = scratch("mpi");
  fs::remove_all(out);
  const Outcome r =
      run("sweep " + write_spec("cli.toml", kSpec).string() + " --quiet --no-trace --out " +
              out.string(),
          // OpenMPI's own allocations outlive MPI_Finalize: LeakSanitizer (the CI's
          // ASan pass) would fail every rank at exit. Everything else stays checked.
          "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 " + std::string(ENMPC_MPIRUN) +
              " --oversubscribe --allow-run-as-root -n 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(table_without_timing(out / "results.csv"), expected);
}
#endif

}  // namespace
