// Every input of the enmpc executable judged: each test gives one bad input and expects one
// line on stderr naming the flag or key and what is allowed, exit code 2 and nothing written
// (or a clean, documented success).

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "rfc4180_reader.hpp"

namespace enmpc::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("enmpc_input_{}_{}", ::getpid(), name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A scenario file whose `body` comes first, then `controllers` ([[controller]] tables).
fs::path scenario(const fs::path& dir, const std::string& body,
                  const std::string& controllers =
                      "[[controller]]\ntype = "
                      "\"enmpc\"\n") {
  write(dir / "s.toml", "duration = 0.02\n" + body + "\n" + controllers);
  return dir / "s.toml";
}

// Refused: exit 2, one line containing every one of `words`, no output folder.
void expect_refused(const std::vector<std::string>& args, const std::vector<std::string>& words,
                    const fs::path& dir) {
  std::vector<std::string> full = args;
  if (std::find(args.begin(), args.end(), "--out") == args.end())
    full.insert(full.end(), {"--out", (dir / "out").string()});
  const Finished f = run_enmpc(full, dir / "log");
  EXPECT_EQ(f.exit_code, 2) << f.err << f.out;
  EXPECT_EQ(f.lines(), 1) << f.err;
  EXPECT_EQ(f.err.rfind("enmpc", 0), 0u) << f.err;
  for (const std::string& w : words)
    EXPECT_NE(f.err.find(w), std::string::npos) << w << ": " << f.err;
  EXPECT_FALSE(fs::exists(dir / "out")) << f.err;
}

// --- 1: no user text reaches gnuplot as code ---------------------------------------------------

TEST(PlotInjection, LabelsTitlesAndPathsAreDataForGnuplot) {
  const fs::path dir = scratch("inject");
  // Short marker paths: a label has at most 80 bytes.
  const std::string m = fmt::format("/tmp/epw{}x", ::getpid());  // no _: main escaped it
  // Backquotes, gnuplot's system(), a macro, quotes of both kinds and a backslash.
  write(dir / "s.toml",
        fmt::format("duration = 0.02\ntitle = \"T' . system('touch {0}1') . '\\\\ \\\" end\"\n"
                    "[[controller]]\ntype = \"enmpc\"\nlabel = \"x `touch {0}2` @M $(touch {0}3) "
                    "\\\" ' y\"\n[[controller]]\ntype = \"dtc\"\nlabel = \"eval('touch {0}4')\"\n",
                    m));
  const Finished f = run_enmpc(
      {"run", (dir / "s.toml").string(), "--plot", "--quiet", "--out", (dir / "plain").string()},
      dir / "log");
  EXPECT_EQ(f.exit_code, 0) << f.err;
  EXPECT_EQ(f.err, "");
  for (const char* n : {"1", "2", "3", "4"}) EXPECT_FALSE(fs::exists(m + n)) << m + n;
  EXPECT_TRUE(fs::exists(dir / "plain" / "figures" / "speed.png"));
  // A folder name that breaks a command line built for sh.
  const fs::path out = dir / "it's \"out\"";
  const Finished quoted = run_enmpc(
      {"run", (dir / "s.toml").string(), "--plot", "--quiet", "--out", out.string()}, dir / "log");
  EXPECT_EQ(quoted.exit_code, 0) << quoted.err;
  EXPECT_EQ(quoted.err, "");
  EXPECT_TRUE(fs::exists(out / "figures" / "speed.png"));
  // The title with a line break that would start a command of its own is refused at parse.
  write(
      dir / "nl.toml",
      fmt::format("title = \"T\\nsystem 'touch {}5'\\n#\"\n[[controller]]\ntype = \"enmpc\"\n", m));
  expect_refused({"run", (dir / "nl.toml").string(), "--plot"}, {"nl.toml:1: title", "one line"},
                 dir);
  EXPECT_FALSE(fs::exists(m + "5"));
  for (const char* n : {"1", "2", "3", "4", "5"}) fs::remove(m + n);
  fs::remove_all(dir);
}

// --- 2: labels that collide --------------------------------------------------------------------

TEST(Labels, LabelsThatNameOneFolderAreRefusedBeforeSimulating) {
  const fs::path dir = scratch("labels");
  const auto two = [&](const std::string& a, const std::string& b) {
    return scenario(dir, "",
                    fmt::format("[[controller]]\ntype = \"enmpc\"\nlabel = \"{}\"\n"
                                "[[controller]]\ntype = \"dtc\"\nlabel = \"{}\"\n",
                                a, b));
  };
  for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
           {"Fast", "fast"}, {"a b", "a/b"}, {"A-B!", "a b"}, {"é", "ü"}, {"日本", "run"}})
    expect_refused({"run", two(a, b).string()},
                   {"controller[1].label", "both name the output folder"}, dir);
  expect_refused({"run", two("Figures", "x").string()}, {"controller[0].label", "figures"}, dir);
  const auto started = std::chrono::steady_clock::now();
  expect_refused({"run", two(std::string(5000, 'L'), "x").string(), "--duration", "3600"},
                 {"controller[0].label", "at most 80 bytes"}, dir);
  // Refused at parse time: simulating the hour first would take 30 s (minutes under ASan), so
  // a bound 100 times the refusal's own time cannot be hit by a loaded machine.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(),
            10.0);
  fs::remove_all(dir);
}

// --- 7: rt and the ranges shared by run, bench and rt -------------------------------------------

TEST(FlagRanges, RtRefusesAZeroPeriodRunAndSharedFlagsHaveOneRange) {
  const fs::path dir = scratch("rt");
  const Finished zero = run_enmpc({"rt", "--duration", "0.000049"}, dir / "rt");
  EXPECT_EQ(zero.exit_code, 2) << zero.err;
  EXPECT_EQ(zero.lines(), 1) << zero.err;
  EXPECT_NE(zero.err.find("--duration"), std::string::npos);
  EXPECT_NE(zero.err.find("[0.0001, 3600] s"), std::string::npos) << zero.err;
  // --nu 7: the same range in all three commands.
  for (const auto& args : std::vector<std::vector<std::string>>{{"run", "--nu", "7"},
                                                                {"rt", "--nu", "7"},
                                                                {"bench", "--max-nu", "7"},
                                                                {"bench", "--anytime-nu", "7"}}) {
    const Finished f = run_enmpc(args, dir / "nu");
    EXPECT_EQ(f.exit_code, 2) << args[0];
    EXPECT_NE(f.err.find("must be an integer in 1..6 (got 7)"), std::string::npos) << f.err;
  }
  // run takes the key by --set (it has no flag there), rt by its own flag.
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"run", "--set", "controller.node_budget=-1"}, {"rt", "--node-budget", "-1"}}) {
    const Finished f = run_enmpc(args, dir / "budget");
    EXPECT_EQ(f.exit_code, 2);
    EXPECT_NE(f.err.find("must be an integer in 0..1000000000 nodes (got -1)"), std::string::npos)
        << f.err;
  }
  fs::remove_all(dir);
}

// --- 8: 64-bit integers checked before narrowing -----------------------------------------------

TEST(Integers, EveryIntegerKeyIsCheckedOnItsSixtyFourBitValue) {
  const fs::path dir = scratch("ints");
  expect_refused({"run", scenario(dir, "",
                                  "[[controller]]\ntype = \"enmpc\"\nschedule = "
                                  "[4294967297, 1, 4, 4]\n")
                             .string()},
                 {"controller[0].schedule", "1..100", "4294967297"}, dir);
  expect_refused({"run", "--schedule", "4294967297,1,4,4"}, {"--schedule", "1..100"}, dir);
  expect_refused({"run", scenario(dir, "[plant]\nsubsteps = 4294967306\n").string()},
                 {"plant.substeps", "1..1000"}, dir);
  expect_refused({"run", scenario(dir, "",
                                  "[[controller]]\ntype = \"enmpc\"\nnu = "
                                  "-9223372036854775807\n")
                             .string()},
                 {"controller[0].nu", "1..6"}, dir);
  expect_refused({"run", "--trace-every", "99999999999999999999"},
                 {"--trace-every", "1..1000000000"}, dir);
  fs::remove_all(dir);
}

// --- 9: conflicting keys and breakpoint ranges -------------------------------------------------

TEST(Keys, KeysThatSetTheSameThingTwiceAreRefusedAndBreakpointsAreRanged) {
  const fs::path dir = scratch("keys");
  expect_refused(
      {"run", scenario(dir, "[reference]\nbreakpoints = [[0, 0], [0.1, 1]]\nspeed = 2\n").string()},
      {"reference.speed", "reference.breakpoints"}, dir);
  expect_refused({"run", scenario(dir, "[load]\nsteps = [[0.5, 500]]\nstep = 400\n").string()},
                 {"load.step", "load.steps"}, dir);
  expect_refused({"run", scenario(dir, "[plant]\nrs_scale = 1.5\nRs = 5\n").string()},
                 {"plant.Rs", "plant.rs_scale"}, dir);
  expect_refused({"run", scenario(dir, "[reference]\nbreakpoints = [[0, 1e300]]\n").string()},
                 {"reference.breakpoints", "[-10, 10] m/s", "1e+300"}, dir);
  expect_refused({"run", scenario(dir, "[load]\nsteps = [[1e9, 500]]\n").string()},
                 {"load.steps", "[0, 3600] s"}, dir);
  expect_refused({"run", scenario(dir, "[load]\nsteps = [[0.5, -1e6]]\n").string()},
                 {"load.steps", "[-5000, 5000] N"}, dir);
  fs::remove_all(dir);
}

TEST(Keys, TheSteadyWindowIsCheckedByKeyAndFlag) {
  const fs::path dir = scratch("steady");
  expect_refused({"run", scenario(dir, "[analysis]\nsteady_from = -1\n").string()},
                 {"analysis.steady_from", "[0, 3600] s"}, dir);
  expect_refused(
      {"run", scenario(dir, "[analysis]\nsteady_from = 0.5\nsteady_until = 0.4\n").string()},
      {"analysis.steady_until", "later than analysis.steady_from"}, dir);
  expect_refused({"run", "--steady-until", "nan"}, {"--steady-until", "[0, 3600] s"}, dir);
  expect_refused({"run", "--set", "analysis.steady_from=1e9"},
                 {"analysis.steady_from", "[0, 3600] s"}, dir);
  expect_refused({"run", scenario(dir, "[analysis]\nsteady = 0.5\n").string()},
                 {"analysis.steady", "unknown key"}, dir);
  fs::remove_all(dir);
}

// --- 10: figures follow the run and failures are loud -------------------------------------------

TEST(Plots, ShortRunsGetEveryFigureAndAFailedGnuplotIsAnError) {
  const fs::path dir = scratch("plots");
  // 0.3 s ends before the load step at 0.5 s: no zoom on it, every figure drawn.
  const Finished f = run_enmpc(
      {"run", "--duration", "0.3", "--plot", "--quiet", "--out", (dir / "short").string()},
      dir / "short");
  EXPECT_EQ(f.exit_code, 0) << f.err;
  EXPECT_EQ(f.err, "");
  for (const char* figure : {"speed", "force", "currents", "limits", "switching"})
    for (const char* format : {".png", ".svg"})
      EXPECT_GT(fs::file_size(dir / "short" / "figures" / (std::string(figure) + format)), 1000u)
          << figure << format;
  // A run that never switches has no positive rate for the log scale: drawn linear.
  EXPECT_EQ(run_enmpc({"run", "--vdc", "10000", "--duration", "0.05", "--plot", "--quiet", "--out",
                       (dir / "still").string()},
                      dir / "still")
                .exit_code,
            0);
  EXPECT_TRUE(fs::exists(dir / "still" / "figures" / "switching.svg"));
  // A gnuplot that fails: one line on stderr, exit 1, results kept, no figures.
  fs::create_directories(dir / "bin");
  write(dir / "bin" / "gnuplot",
        "#!/bin/sh\necho 'line 3: all points y value undefined!' >&2\nexit 1\n");
  ::chmod((dir / "bin" / "gnuplot").c_str(), 0755);
  const std::string path = "PATH=" + (dir / "bin").string() + ":/usr/bin:/bin";
  const Finished bad =
      run_enmpc({"run", "--duration", "0.05", "--plot", "--quiet", "--out", (dir / "bad").string()},
                dir / "bad", {path});
  EXPECT_EQ(bad.exit_code, 1) << bad.err;
  EXPECT_EQ(bad.lines(), 1) << bad.err;
  EXPECT_NE(bad.err.find("gnuplot failed"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("all points y value undefined"), std::string::npos) << bad.err;
  EXPECT_TRUE(fs::exists(dir / "bad" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "bad" / "figures"));
  // One that exits 0 but draws nothing.
  write(dir / "bin" / "gnuplot", "#!/bin/sh\nexit 0\n");
  const Finished quiet = run_enmpc(
      {"run", "--duration", "0.05", "--plot", "--quiet", "--out", (dir / "quiet").string()},
      dir / "quiet", {path});
  EXPECT_EQ(quiet.exit_code, 1);
  EXPECT_NE(quiet.err.find("gnuplot drew no speed.png"), std::string::npos) << quiet.err;
  fs::remove_all(dir);
}

// --- 11: one line, naming the flag or key and the range, on every path --------------------------

TEST(Messages, EveryMessageIsOneLineNamingTheFlagAndItsRange) {
  const fs::path dir = scratch("messages");
  expect_refused({"run", "--duration", "1e-300"}, {"--duration", "[0.0001, 3600] s"}, dir);
  expect_refused({"run", "--duration", "abc"}, {"--duration", "(0, 3600] s", "abc"}, dir);
  expect_refused(
      {"frobnicate"},
      {"unknown subcommand 'frobnicate'", "run, sweep, pareto, opp, settings, bench or rt"}, dir);
  expect_refused({"run", "--out", "/proc/x\ny"}, {"--out /proc/x\\ny"}, dir);
  write(dir / "nl.toml", "[[controller]]\ntype = \"enmpc\"\nlabel = \"two\\nlines\"\n");
  expect_refused({"run", (dir / "nl.toml").string()}, {"controller[0].label", "one line"}, dir);
  fs::remove_all(dir);
}

// --- 12: CSV and Markdown tables hold any label -------------------------------------------------

TEST(Tables, LabelsWithCommasQuotesAndPipesKeepTheirRow) {
  const fs::path dir = scratch("tables");
  const std::string label = "fast, \"tuned\" | v2";
  write(dir / "s.toml",
        "duration = 0.02\n[[controller]]\ntype = \"enmpc\"\nlabel = \"fast, \\\"tuned\\\" | v2\"\n"
        "[[controller]]\ntype = \"dtc\"\nlabel = \"plain\"\n");
  ASSERT_EQ(
      run_enmpc({"run", (dir / "s.toml").string(), "--quiet", "--out", (dir / "out").string()},
                dir / "log")
          .exit_code,
      0);
  const auto rows = read_csv(slurp(dir / "out" / "comparison.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].size(), rows[0].size());
  EXPECT_EQ(rows[1][0], label);
  EXPECT_EQ(rows[2][0], "plain");
  // Markdown: every table row has as many unescaped pipes as the header.
  const std::string md = slurp(dir / "out" / "comparison.md");
  std::vector<int> pipes;
  std::size_t start = 0;
  for (std::size_t end; (end = md.find('\n', start)) != std::string::npos; start = end + 1) {
    const std::string line = md.substr(start, end - start);
    if (line.empty() || line[0] != '|') continue;
    int n = 0;
    for (std::size_t i = 0; i < line.size(); ++i)
      n += line[i] == '|' && (i == 0 || line[i - 1] != '\\');
    pipes.push_back(n);
  }
  ASSERT_EQ(pipes.size(), 4u);
  for (int n : pipes) EXPECT_EQ(n, pipes[0]);
  fs::remove_all(dir);
}

// --- 13: only regular files of at most 1 MiB ---------------------------------------------------

TEST(Files, DevicesFifosFoldersAndHugeFilesAreRefused) {
  const fs::path dir = scratch("files");
  expect_refused({"run", "/dev/zero"}, {"/dev/zero", "not a regular file"}, dir);
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  {
    // On main the read blocks for ever: give it 5 s.
    Child child({"run", (dir / "fifo").string(), "--out", (dir / "out").string()}, dir / "fifo");
    bool blocked = false;
    const Finished f = child.wait_for(5, &blocked);
    EXPECT_FALSE(blocked) << "enmpc run FIFO still reading after 5 s";
    EXPECT_EQ(f.exit_code, 2);
    EXPECT_NE(f.err.find("not a regular file"), std::string::npos) << f.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
  expect_refused({"run", dir.string()}, {"is a folder"}, dir);
  write(dir / "big.toml", "# " + std::string(2 << 20, 'x') + "\n");
  expect_refused({"run", (dir / "big.toml").string()}, {"big.toml", "at most 1048576 bytes"}, dir);
  fs::remove_all(dir);
}

// --- 15: runs that never track are flagged ------------------------------------------------------

TEST(Tracking, ARunWhoseInverterNeverSwitchesIsFlagged) {
  const fs::path dir = scratch("tracking");
  for (const auto& flags :
       std::vector<std::vector<std::string>>{{"--vdc", "10000"}, {"--current-max", "1e-300"}}) {
    std::vector<std::string> args = {"run", "--duration", "0.05", "--out", (dir / "out").string()};
    args.insert(args.end(), flags.begin(), flags.end());
    const Finished f = run_enmpc(args, dir / "log");
    EXPECT_EQ(f.exit_code, 0) << f.err;
    EXPECT_EQ(f.lines(), 1) << f.err;
    EXPECT_NE(f.err.find("warning"), std::string::npos) << f.err;
    EXPECT_NE(f.err.find("did not track"), std::string::npos) << f.err;
    EXPECT_NE(f.out.find("NOT TRACKING"), std::string::npos) << f.out;
    EXPECT_EQ(json::parse(slurp(dir / "out" / "summary.json"))["tracking"], false);
  }
  const Finished good =
      run_enmpc({"run", "--duration", "0.25", "--out", (dir / "good").string()}, dir / "good");
  EXPECT_EQ(good.err, "");
  EXPECT_EQ(json::parse(slurp(dir / "good" / "summary.json"))["tracking"], true);
  // Ending before the ramp does, the run has nothing to judge: null, "n/a" with the reason.
  const Finished early =
      run_enmpc({"run", "--duration", "0.05", "--out", (dir / "early").string()}, dir / "early");
  EXPECT_EQ(early.err, "");
  EXPECT_TRUE(json::parse(slurp(dir / "early" / "summary.json"))["tracking"].is_null());
  EXPECT_NE(early.out.find("tracking                 n/a (the evaluation window is empty"),
            std::string::npos)
      << early.out;
  fs::remove_all(dir);
}

// The console report: no 0 for a window that held nothing, "never" for a time that never
// came, the machine's units and words, and the flux limit only where one applies.
TEST(Report, SaysNaNeverAndTheMachinesUnits) {
  const fs::path dir = scratch("report");
  const Finished shorter = run_enmpc({"run", "--machine", "induction", "--duration", "0.3",
                                      "--no-trace", "--out", (dir / "induction").string()},
                                     dir / "induction");
  EXPECT_EQ(shorter.exit_code, 0) << shorter.err;
  EXPECT_NE(shorter.out.find("speed error after ramp   n/a (the evaluation window is empty"),
            std::string::npos)
      << shorter.out;
  EXPECT_EQ(shorter.out.find("0.00000"), std::string::npos) << shorter.out;
  EXPECT_NE(shorter.out.find("n/a (the run ends at 0.3 s, before the load step at 0.7 s)"),
            std::string::npos)
      << shorter.out;
  EXPECT_NE(shorter.out.find("peak rotor flux"), std::string::npos) << shorter.out;
  EXPECT_NE(shorter.out.find("rad/s lowest speed"), std::string::npos) << shorter.out;
  EXPECT_EQ(shorter.out.find("nan"), std::string::npos) << shorter.out;

  // With a 3 mrad/s settling band the PMSM's ENMPC never settles (its offset, docs/machines.md).
  const Finished pmsm =
      run_enmpc({"run", "--machine", "pmsm", "--duration", "0.3", "--no-trace", "--set",
                 "metrics.settle_band=0.003", "--out", (dir / "pmsm").string()},
                dir / "pmsm");
  EXPECT_EQ(pmsm.exit_code, 0) << pmsm.err;
  EXPECT_NE(pmsm.out.find("peak stator flux"), std::string::npos) << pmsm.out;
  EXPECT_NE(pmsm.out.find("(no flux limit applies)"), std::string::npos) << pmsm.out;
  EXPECT_EQ(pmsm.out.find("limit 0.45"), std::string::npos) << pmsm.out;
  EXPECT_EQ(pmsm.out.find(" m/s"), std::string::npos) << pmsm.out;
  EXPECT_NE(pmsm.out.find("never from start"), std::string::npos) << pmsm.out;
  EXPECT_NE(pmsm.out.find("energy balance residual"), std::string::npos) << pmsm.out;

  // Rolled back at start: not tracking, the travel shown and the reason on both streams.
  const Finished pj = run_enmpc(
      {"run", "--pj", "100000", "--duration", "0.3", "--no-trace", "--out", (dir / "pj").string()},
      dir / "pj");
  EXPECT_EQ(pj.exit_code, 0) << pj.err;
  EXPECT_NE(pj.out.find("NOT TRACKING: the mover went"), std::string::npos) << pj.out;
  EXPECT_NE(pj.out.find("m/s lowest speed"), std::string::npos) << pj.out;
  EXPECT_NE(pj.err.find("backwards"), std::string::npos) << pj.err;
  fs::remove_all(dir);
}

// --format mat cannot stream (MAT v5 is written whole): a trace that would not fit the memory
// bound is refused before simulating, and thinning it makes the same run acceptable.
TEST(MatFormat, ATraceTooLongForMemoryIsRefusedUpFront) {
  const fs::path dir = scratch("mat");
  expect_refused({"run", "--format", "mat", "--duration", "100"},
                 {"--format mat", "500000", "--trace-every"}, dir);
  const Finished thinned =
      run_enmpc({"run", "--format", "mat", "--duration", "100", "--trace-every", "1000", "--quiet",
                 "--out", (dir / "ok").string()},
                dir / "ok-log");
  EXPECT_EQ(thinned.exit_code, 0) << thinned.err;
}

// A mistyped flag, subcommand or key is answered with the closest valid one (src/sim/suggest.hpp);
// a name with nothing near gets no guess.
TEST(DidYouMean, MistypedFlagsSubcommandsAndKeysGetTheClosestValidName) {
  const fs::path dir = scratch("did_you_mean");
  expect_refused({"run", "--sped", "1"}, {"--sped", "(did you mean --speed?)"}, dir);
  expect_refused({"run", "--duraton=1"}, {"--duraton", "(did you mean --duration?)"}, dir);
  expect_refused({"sweep", "--ot", "x"}, {"--ot", "(did you mean --out?)"}, dir);
  expect_refused({"rnu"}, {"unknown subcommand 'rnu'", "(did you mean run?)"}, dir);
  expect_refused({"run", "--set", "reference.sped=1"},
                 {"reference.sped", "(did you mean reference.speed?)"}, dir);
  expect_refused({"run", "--set", "controller.schedul=1"},
                 {"controller.schedul", "(did you mean controller.schedule?)"}, dir);
  expect_refused({"run", scenario(dir, "[load]\ninital = 1\n").string()},
                 {"load.inital", "(did you mean load.initial?)"}, dir);
  expect_refused({"run", scenario(dir, "[machine]\ntype = \"pmsm\"\nphi_pm = 0.5\n").string()},
                 {"machine.phi_pm", "(did you mean psi_pm?)"}, dir);
  const Finished none =
      run_enmpc({"run", "--temperature", "1", "--out", (dir / "out").string()}, dir / "log");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.err.find("did you mean"), std::string::npos) << none.err;
  // A unit written into a number: named with the range.
  expect_refused({"run", scenario(dir, "").string(), "--duration", "1 s"},
                 {"--duration", "(0, 3600] s"}, dir);
  write(dir / "unit.toml", "duration = \"1 s\"\n[[controller]]\ntype = \"enmpc\"\n");
  expect_refused({"run", (dir / "unit.toml").string()},
                 {"duration", "(0, 3600] s", "without quotes", "\"1 s\""}, dir);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace enmpc::test
