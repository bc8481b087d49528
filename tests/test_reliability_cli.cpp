// The enmpc executable under hostile use: one test (or more) per defect class of
// docs/HARDENING.md, "Output sets" and "Memory bound".
// Output sets are killed at random moments (SIGKILL, >= 50 trials) and starved of disk
// (RLIMIT_FSIZE, and a full tmpfs where mounting one is allowed); after each trial the folder
// must hold exactly one complete set: the files its manifest lists, with their sizes and
// hashes, all of one run.

#include <gtest/gtest.h>

#include <sys/mount.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "child_process.hpp"

namespace enmpc::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("enmpc_rel_{}_{}", ::getpid(), name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

// "" if the run folders under `dir` are complete and of one run: every summary.json of a
// run that did not fail has its trace.csv (one row per step: simulated_time / Ts + header) and
// switching.csv, the trace's load F_L at t = 0 is the summary's load.initial, every summary
// has the same load.initial (`load` gets it), and no .partial file is left. Needs no manifest,
// so it also judges the output of builds from before manifests.
std::string content_problem(const fs::path& dir, double* load) {
  std::set<double> loads;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().extension() == ".partial") return entry.path().string() + " left";
    if (entry.path().filename() != "summary.json") continue;
    const fs::path run = entry.path().parent_path();
    const json summary = json::parse(slurp(entry.path()));
    const double initial = summary["load"]["initial"].get<double>();
    loads.insert(initial);
    if (summary["status"] != "ok") continue;
    if (!fs::exists(run / "switching.csv")) return run.string() + ": no switching.csv";
    const std::string trace = slurp(run / "trace.csv");
    const long rows = std::count(trace.begin(), trace.end(), '\n');
    const double Ts = summary["controller"]["Ts"].get<double>();
    const long steps = std::lround(summary["simulated_time"].get<double>() / Ts);
    if (rows != steps + 1)
      return fmt::format("{}: trace.csv has {} rows, its summary {} steps", run.string(), rows - 1,
                         steps);
    const std::string first = trace.substr(trace.find('\n') + 1);
    const std::string last_field = first.substr(first.rfind(',', first.find('\n')) + 1);
    if (std::stod(last_field) != initial)
      return fmt::format("{}: trace.csv of load {}, summary.json of load {}", run.string(),
                         std::stod(last_field), initial);
  }
  if (loads.size() != 1) return fmt::format("summaries of {} different runs", loads.size());
  if (load) *load = *loads.begin();
  return {};
}

// The content check, and that `dir` holds exactly the files its manifest lists, each of the
// listed size and hash. (ENMPC_TEST_NO_MANIFEST=1 skips the manifest, for builds without.)
std::string set_problem(const fs::path& dir, double* load = nullptr) {
  if (std::string e = content_problem(dir, load); !e.empty()) return e;
  if (const char* no = std::getenv("ENMPC_TEST_NO_MANIFEST"); no && std::string(no) == "1")
    return {};
  if (!fs::exists(dir / "enmpc-manifest.json")) return "no manifest";
  json manifest;
  try {
    manifest = json::parse(slurp(dir / "enmpc-manifest.json"));
  } catch (const std::exception& e) {
    return std::string("manifest unreadable: ") + e.what();
  }
  std::set<std::string> listed, present;
  for (const auto& [file, digest] : manifest.at("files").items()) {
    listed.insert(file);
    const std::string bytes = slurp(dir / file);
    if (bytes.size() != digest.at("bytes").get<std::size_t>()) return file + ": size differs";
    if (fmt::format("{:016x}", fnv1a64(bytes)) != digest.at("fnv1a64").get<std::string>())
      return file + ": hash differs";
  }
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (!entry.is_directory()) present.insert(fs::relative(entry.path(), dir).string());
  present.erase("enmpc-manifest.json");
  if (present != listed) return "files on disk differ from the manifest";
  return {};
}

// Staging or old folders of `dir` left beside it.
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> found;
  const std::string prefix = "." + dir.filename().string() + ".enmpc-";
  for (const auto& entry : fs::directory_iterator(dir.parent_path())) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && name != prefix + "lock") found.push_back(name);
  }
  return found;
}

const char* const kTwoControllers =
    "name = \"two\"\ntitle = \"two controllers\"\nduration = 0.1\n"
    "[[controller]]\ntype = \"enmpc\"\nlabel = \"ENMPC\"\n"
    "[[controller]]\ntype = \"dtc\"\nlabel = \"DTC\"\n";

// --- 3, 14: the output set is one unit ----------------------------------------------------------

TEST(OutputSet, SigkillAtRandomMomentsNeverLeavesAMixedOrPartialSet) {
  const fs::path dir = scratch("kill");
  write(dir / "two.toml", kTwoControllers);
  const fs::path out = dir / "out";
  const auto args = [&](double load) {
    return std::vector<std::string>{"run",       (dir / "two.toml").string(), "--quiet",
                                    "--load",    fmt::format("{}", load),     "--out",
                                    out.string()};
  };
  // A complete first set, and the time a run takes.
  const auto started = std::chrono::steady_clock::now();
  ASSERT_EQ(run_enmpc(args(300), dir / "first").exit_code, 0);
  // The fastest complete run so far: a first run slowed by a loaded machine would otherwise
  // spread the moments past the end of most later runs.
  double run_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count();
  double committed = 300;
  ASSERT_EQ(set_problem(out), "");
  std::mt19937 random(20261213);  // reproducible moments
  // Moments from the start to past the end: some land in the simulation, some in the swap and
  // the removal of the previous set, some after the run ended.
  std::uniform_real_distribution<double> unit(0, 1.5);
  int killed = 0, completed = 0, trials = 0, killed_after_swap = 0;
  for (; killed < 50 && trials < 300; ++trials) {
    const double load = 301 + trials;
    const auto spawned = std::chrono::steady_clock::now();
    Child child(args(load), dir / "trial");
    std::this_thread::sleep_for(
        std::chrono::microseconds(static_cast<long>(unit(random) * run_us)));
    child.kill(SIGKILL);
    const Finished f = child.wait();
    if (f.exit_code == 0) {
      run_us = std::fmin(run_us, std::chrono::duration<double, std::micro>(
                                     std::chrono::steady_clock::now() - spawned)
                                     .count());
    }
    killed += f.signal == SIGKILL;
    completed += f.exit_code == 0;
    double found = 0;
    ASSERT_EQ(set_problem(out, &found), "") << "trial " << trials;
    // The previous set untouched, or this run's complete set.
    ASSERT_TRUE(found == committed || found == load) << found << " after trial " << trials;
    if (f.exit_code == 0) {
      ASSERT_EQ(found, load);
    }
    killed_after_swap += f.signal == SIGKILL && found == load;
    committed = found;
  }
  std::printf(
      "kill trials: %d, killed by SIGKILL %d (%d of them after the swap), completed %d (a run "
      "takes %.0f ms)\n",
      trials, killed, killed_after_swap, completed, run_us / 1000);
  EXPECT_GE(killed, 50);
  // The next run cleans what the killed ones left beside the folder.
  ASSERT_EQ(run_enmpc(args(1000), dir / "last").exit_code, 0);
  EXPECT_EQ(leftovers(out), std::vector<std::string>{});
  double found = 0;
  EXPECT_EQ(set_problem(out, &found), "");
  EXPECT_EQ(found, 1000);
  fs::remove_all(dir);
}

// RLIMIT_FSIZE (ulimit -f): the DTC trace outgrows the limit after the ENMPC folder was
// written; the run fails with one line and the previous set stays, comparison and all.
TEST(OutputSet, FileSizeLimitMidRunLeavesThePreviousSet) {
  const fs::path dir = scratch("fsize");
  write(dir / "two.toml", kTwoControllers);
  const fs::path out = dir / "out";
  const auto args = [&](double load, const char* duration) {
    return std::vector<std::string>{"run",
                                    (dir / "two.toml").string(),
                                    "--quiet",
                                    "--load",
                                    fmt::format("{}", load),
                                    "--duration",
                                    duration,
                                    "--out",
                                    out.string()};
  };
  ASSERT_EQ(run_enmpc(args(300, "0.1"), dir / "first").exit_code, 0);
  const std::string before = slurp(out / "enmpc-manifest.json");
  const auto limit = [] {
    const rlimit small{400 << 10, 400 << 10};  // 400 kB a file: a 0.5 s trace is ~600 kB
    ::setrlimit(RLIMIT_FSIZE, &small);
    ::signal(SIGXFSZ, SIG_IGN);  // write() fails with EFBIG instead of killing
  };
  const Finished f = run_enmpc(args(301, "0.5"), dir / "big", {}, limit);
  EXPECT_EQ(f.exit_code, 1) << f.err;
  EXPECT_EQ(f.lines(), 1) << f.err;
  EXPECT_NE(f.err.find("File too large"), std::string::npos) << f.err;
  double found = 0;
  EXPECT_EQ(set_problem(out, &found), "");
  EXPECT_EQ(found, 300);
  EXPECT_EQ(slurp(out / "enmpc-manifest.json"), before);
  EXPECT_EQ(leftovers(out), std::vector<std::string>{});
  // With SIGXFSZ at its default the process dies mid-write: the same outcome.
  const auto limit_kill = [] {
    const rlimit small{400 << 10, 400 << 10};
    ::setrlimit(RLIMIT_FSIZE, &small);
  };
  const Finished killed = run_enmpc(args(302, "0.5"), dir / "big2", {}, limit_kill);
  EXPECT_EQ(killed.signal, SIGXFSZ);
  EXPECT_EQ(set_problem(out, &found), "");
  EXPECT_EQ(found, 300);
  fs::remove_all(dir);
}

// A full file system (a 4 MB tmpfs): refused up front when the estimate does not fit; when
// space runs out mid-run, the previous set stays. Needs the right to mount (root in CI).
TEST(OutputSet, FullDiskIsRefusedUpFrontOrLeavesThePreviousSet) {
  const fs::path dir = scratch("tmpfs");
  const fs::path disk = dir / "disk";
  fs::create_directories(disk);
  if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=4m") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << ")";
  const fs::path out = disk / "out";
  const auto args = [&](double load, const char* duration) {
    return std::vector<std::string>{"run",        "--quiet", "--load", fmt::format("{}", load),
                                    "--duration", duration,  "--out",  out.string()};
  };
  EXPECT_EQ(run_enmpc(args(300, "0.1"), dir / "first").exit_code, 0);
  // An hour of trace (~4 GB) cannot fit: one line before simulating, nothing changed.
  const auto started = std::chrono::steady_clock::now();
  const Finished refused = run_enmpc(args(301, "3600"), dir / "refused");
  const double refused_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_EQ(refused.lines(), 1) << refused.err;
  EXPECT_NE(refused.err.find("MB free"), std::string::npos) << refused.err;
  EXPECT_LT(refused_s, 10.0);  // refused, not simulated (the hour takes 30 s, minutes in ASan)
  double found = 0;
  EXPECT_EQ(set_problem(out, &found), "");
  EXPECT_EQ(found, 300);
  // 2 s fits the estimate; once the trace is being written (the free-space check passed), a
  // filler takes the rest of the disk.
  Child child(args(302, "2"), dir / "full");
  const auto writing = [&] {
    for (const auto& entry : fs::directory_iterator(disk))
      if (entry.path().filename().string().rfind(".out.enmpc-staging-", 0) == 0 &&
          fs::exists(entry.path() / "trace.csv"))
        return true;
    return false;
  };
  for (int i = 0; i < 5000 && !writing(); ++i)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  {
    std::ofstream filler(disk / "filler", std::ios::binary);
    const std::string block(4 << 10, 'x');
    while (filler.write(block.data(), block.size())) {
    }
  }
  const Finished full = child.wait();
  EXPECT_EQ(full.exit_code, 1) << full.err;
  EXPECT_EQ(full.lines(), 1) << full.err;
  EXPECT_NE(full.err.find("No space left on device"), std::string::npos) << full.err;
  EXPECT_EQ(set_problem(out, &found), "");
  EXPECT_EQ(found, 300);
  EXPECT_EQ(leftovers(out), std::vector<std::string>{});
  fs::remove(disk / "filler");
  EXPECT_EQ(run_enmpc(args(303, "1"), dir / "again").exit_code, 0);
  EXPECT_EQ(set_problem(out, &found), "");
  EXPECT_EQ(found, 303);
  ::umount(disk.c_str());
  fs::remove_all(dir);
}

TEST(OutputSet, StaleFoldersAndFiguresOfAnEarlierRunAreGone) {
  const fs::path dir = scratch("stale");
  write(dir / "two.toml", kTwoControllers);
  write(dir / "one.toml",
        "name = \"one\"\nduration = 0.05\n[[controller]]\ntype = \"enmpc\"\nlabel = \"Solo\"\n");
  const fs::path out = dir / "out";
  ASSERT_EQ(run_enmpc({"run", (dir / "two.toml").string(), "--quiet", "--plot", "--duration",
                       "0.05", "--out", out.string()},
                      dir / "a")
                .exit_code,
            0);
  ASSERT_TRUE(fs::exists(out / "dtc" / "trace.csv"));
  ASSERT_TRUE(fs::exists(out / "figures" / "speed.png"));
  ASSERT_EQ(
      run_enmpc({"run", (dir / "one.toml").string(), "--quiet", "--out", out.string()}, dir / "b")
          .exit_code,
      0);
  EXPECT_FALSE(fs::exists(out / "dtc"));
  EXPECT_FALSE(fs::exists(out / "enmpc"));
  EXPECT_FALSE(fs::exists(out / "figures"));
  EXPECT_TRUE(fs::exists(out / "solo" / "summary.json"));
  EXPECT_EQ(set_problem(out), "");
  // Leftovers of a killed run beside the folder are removed by the next run.
  fs::create_directories(dir / ".out.enmpc-staging-999999-0" / "enmpc");
  write(dir / ".out.enmpc-staging-999999-0" / "enmpc" / "trace.csv", "half");
  ASSERT_EQ(run_enmpc({"run", "--quiet", "--duration", "0.01", "--out", out.string()}, dir / "c")
                .exit_code,
            0);
  EXPECT_EQ(leftovers(out), std::vector<std::string>{});
  fs::remove_all(dir);
}

TEST(OutputSet, AFolderWithFilesEnmpcDidNotWriteIsRefusedNotDeleted) {
  const fs::path dir = scratch("foreign");
  const fs::path out = dir / "mine";
  fs::create_directories(out);
  write(out / "notes.txt", "my notes");
  const Finished f =
      run_enmpc({"run", "--quiet", "--duration", "0.01", "--out", out.string()}, dir / "f");
  EXPECT_EQ(f.exit_code, 2);
  EXPECT_EQ(f.lines(), 1) << f.err;
  EXPECT_NE(f.err.find("notes.txt"), std::string::npos) << f.err;
  EXPECT_EQ(slurp(out / "notes.txt"), "my notes");
  fs::remove_all(dir);
}

TEST(OutputSet, UnwritableOutIsFoundBeforeSimulatingWithTheOsReason) {
  const fs::path dir = scratch("unwritable");
  write(dir / "file", "x");
  const auto started = std::chrono::steady_clock::now();
  const Finished f =
      run_enmpc({"run", "--duration", "3600", "--out", (dir / "file" / "out").string()}, dir / "f");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_EQ(f.exit_code, 2);
  EXPECT_EQ(f.lines(), 1) << f.err;
  EXPECT_NE(f.err.find("Not a directory"), std::string::npos) << f.err;
  EXPECT_EQ(f.out, "");
  // Found before simulating: the hour would take 30 s (minutes under ASan), 100 x this bound's
  // margin over the refusal itself, so a loaded machine cannot trip it.
  EXPECT_LT(seconds, 10.0);
  fs::remove_all(dir);
}

// --- 4: concurrent runs ------------------------------------------------------------------------

TEST(OutputSet, ConcurrentRunsIntoOneFolderNeverMix) {
  const fs::path dir = scratch("concurrent");
  const fs::path out = dir / "out";
  std::vector<Child> children;
  for (int i = 0; i < 4; ++i)
    children.emplace_back(
        std::vector<std::string>{"run", "--quiet", "--duration", "0.5", "--load",
                                 fmt::format("{}", 300 + i), "--out", out.string()},
        dir / fmt::format("c{}", i));
  int ok = 0, refused = 0;
  for (Child& c : children) {
    const Finished f = c.wait();
    if (f.exit_code == 0) ++ok;
    if (f.exit_code == 2) {
      ++refused;
      EXPECT_EQ(f.lines(), 1) << f.err;
      EXPECT_NE(f.err.find("being written by another enmpc run"), std::string::npos) << f.err;
    }
  }
  EXPECT_GE(ok, 1);
  EXPECT_EQ(ok + refused, 4);
  EXPECT_EQ(set_problem(out), "");
  // A run started while another holds the folder is refused.
  // Long enough (about 0.5 s on an idle machine) that it still holds the folder 100 ms later.
  Child first({"run", "--quiet", "--duration", "30", "--out", out.string()}, dir / "long");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const Finished second = run_enmpc({"run", "--quiet", "--out", out.string()}, dir / "second");
  EXPECT_EQ(second.exit_code, 2) << second.err;
  EXPECT_EQ(first.wait().exit_code, 0);
  EXPECT_EQ(set_problem(out), "");
  fs::remove_all(dir);
}

// --- 5, 6: memory and in-range settings --------------------------------------------------------

TEST(Memory, PeakRssDoesNotGrowWithTheDuration) {
  const fs::path dir = scratch("memory");
  const Finished short_run =
      run_enmpc({"run", "--quiet", "--duration", "2", "--out", (dir / "a").string()}, dir / "a");
  const Finished long_run =
      run_enmpc({"run", "--quiet", "--duration", "20", "--out", (dir / "b").string()}, dir / "b");
  ASSERT_EQ(short_run.exit_code, 0);
  ASSERT_EQ(long_run.exit_code, 0);
  std::printf("peak RSS: 2 s run %ld kB, 20 s run %ld kB\n", short_run.max_rss_kb,
              long_run.max_rss_kb);
  EXPECT_LT(long_run.max_rss_kb, short_run.max_rss_kb + 4096);
  EXPECT_LT(long_run.max_rss_kb, 200 * 1024);
  const std::string trace = slurp(dir / "b" / "trace.csv");
  EXPECT_EQ(std::count(trace.begin(), trace.end(), '\n'), 200001);
  fs::remove_all(dir);
}

TEST(Memory, TraceEveryAndNoTrace) {
  const fs::path dir = scratch("every");
  ASSERT_EQ(
      run_enmpc({"run", "--quiet", "--trace-every", "10", "--out", (dir / "a").string()}, dir / "a")
          .exit_code,
      0);
  const std::string every = slurp(dir / "a" / "trace.csv");
  EXPECT_EQ(std::count(every.begin(), every.end(), '\n'), 1 + 1000);
  ASSERT_EQ(run_enmpc({"run", "--quiet", "--no-trace", "--out", (dir / "b").string()}, dir / "b")
                .exit_code,
            0);
  EXPECT_TRUE(fs::exists(dir / "b" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "b" / "trace.csv"));
  EXPECT_FALSE(fs::exists(dir / "b" / "switching.csv"));
  // The summaries agree: thinning the trace changes no figure.
  json a = json::parse(slurp(dir / "a" / "summary.json")),
       b = json::parse(slurp(dir / "b" / "summary.json"));
  a.erase("controller_ns");
  b.erase("controller_ns");
  EXPECT_EQ(a, b);
  fs::remove_all(dir);
}

long rss_kb(pid_t pid) {
  std::ifstream status(fmt::format("/proc/{}/status", pid));
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

// An hour at Ts = 10 us is 360 million steps. Without a
// trace it runs in bounded memory (sampled for 2 s, then stopped); with one, on a disk too
// small for its ~58 GB, it is refused before simulating.
TEST(Memory, HugeRunsRunInBoundedMemoryOrAreRefusedUpFront) {
  const fs::path dir = scratch("huge");
  Child child(
      {"run", "--ts", "1e-5", "--duration", "3600", "--no-trace", "--out", (dir / "out").string()},
      dir / "notrace");
  long peak = 0;
  for (int i = 0; i < 20; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    peak = std::max(peak, rss_kb(child.pid()));
  }
  child.kill(SIGKILL);
  const Finished f = child.wait();
  EXPECT_EQ(f.signal, SIGKILL) << "ended by itself: exit " << f.exit_code << " " << f.err;
  std::printf("--ts 1e-5 --duration 3600 --no-trace: %ld kB resident after 2 s\n", peak);
  EXPECT_GT(peak, 0);
  EXPECT_LT(peak, 200 * 1024);
  EXPECT_FALSE(fs::exists(dir / "out"));  // killed: nothing committed

  const fs::path disk = dir / "disk";
  fs::create_directories(disk);
  if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=16m") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << ")";
  const Finished refused =
      run_enmpc({"run", "--ts", "1e-5", "--duration", "3600", "--out", (disk / "out").string()},
                dir / "refused");
  ::umount(disk.c_str());
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_EQ(refused.lines(), 1) << refused.err;
  EXPECT_NE(refused.err.find("MB free"), std::string::npos) << refused.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace enmpc::test
