// `enmpc sweep` and `enmpc pareto` used as a hostile or careless user would (docs/HARDENING.md,
// "Sweep folders and stores"): a sweep's folder is a locked result set that never overwrites or
// follows what it did not write; a store is trusted only after its checks; "never" is no
// number; user text stays text; every error before simulating is one line, exit 2, nothing
// written. One test or more per defect class, each seen failing against the build before the
// fixes (ENMPC_TEST_EXECUTABLE=<that build>).

#include <gtest/gtest.h>

#include <grp.h>
#include <sqlite3.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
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
      fs::temp_directory_path() / fmt::format("enmpc_swrel_{}_{}", ::getpid(), name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A spec of `points` ENMPC points over controller.pj; `extra` is added to [base].
std::string spec_text(int points, double duration = 0.03, const std::string& extra = "",
                      const std::string& name = "s") {
  std::string values;
  for (int i = 0; i < points; ++i) values += fmt::format("{}{}", i ? ", " : "", 1 + i);
  return fmt::format(
      "name = \"{}\"\n[base]\nduration = {}\n{}\n[[base.controller]]\ntype = \"enmpc\"\n"
      "label = \"ENMPC\"\n[[axis]]\nkey = \"controller.pj\"\nvalues = [{}]\n",
      name, duration, extra, values);
}

fs::path spec_file(const fs::path& dir, const std::string& text, const std::string& name = "s") {
  const fs::path path = dir / (name + ".toml");
  write(path, text);
  return path;
}

Finished enmpc(const std::vector<std::string>& args, const fs::path& stem,
               const std::function<void()>& in_child = {}) {
  return run_enmpc(args, stem, {}, in_child);
}

// results.csv as rows of fields (CRLF line ends).
std::vector<std::vector<std::string>> table(const fs::path& csv) {
  std::vector<std::vector<std::string>> rows = read_csv(slurp(csv));
  for (auto& row : rows)
    if (!row.empty() && !row.back().empty() && row.back().back() == '\r') row.back().pop_back();
  return rows;
}

// The field `column` of every data row.
std::vector<std::string> column(const std::vector<std::vector<std::string>>& rows,
                                const std::string& name) {
  std::vector<std::string> out;
  if (rows.empty()) return out;
  const auto at = std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin();
  for (std::size_t r = 1; r < rows.size(); ++r)
    out.push_back(static_cast<std::size_t>(at) < rows[r].size() ? rows[r][at] : "?");
  return out;
}

// Runs SQL on a store as another program would (to damage or forge it).
void sql(const fs::path& store, const std::string& statements) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(store.c_str(), &db), SQLITE_OK);
  char* message = nullptr;
  EXPECT_EQ(sqlite3_exec(db, statements.c_str(), nullptr, nullptr, &message), SQLITE_OK)
      << (message ? message : "");
  sqlite3_free(message);
  sqlite3_close(db);
}

// One column of a store's points, as text ("" for NULL), ordered by id.
std::vector<std::string> stored(const fs::path& store, const std::string& name) {
  std::vector<std::string> values;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(store.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* s = nullptr;
    const std::string query = "SELECT \"" + name + "\" FROM points ORDER BY id";
    sqlite3_prepare_v2(db, query.c_str(), -1, &s, nullptr);
    while (sqlite3_step(s) == SQLITE_ROW) {
      const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
      values.emplace_back(text ? text : "");
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return values;
}

// A finished sweep of `points` points (no traces unless `flags` ask) in dir/name.
fs::path finished_sweep(const fs::path& dir, const std::string& name, int points,
                        double duration = 0.03, const std::vector<std::string>& flags = {}) {
  const fs::path spec = spec_file(dir, spec_text(points, duration));
  std::vector<std::string> args = {"sweep", spec.string(),        "--quiet", "--threads", "2",
                                   "--out", (dir / name).string()};
  if (flags.empty()) args.push_back("--no-trace");
  args.insert(args.end(), flags.begin(), flags.end());
  const Finished f = enmpc(args, dir / (name + "_log"));
  EXPECT_EQ(f.exit_code, 0) << f.err;
  return dir / name;
}

std::vector<std::string> partial_files(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.path().extension() == ".partial") found.push_back(entry.path().string());
  return found;
}

// In a child: runs as nobody when root (permission bits bind), so that read-only and
// unreadable folders are what they are for a user.
void as_user() {
  if (::geteuid() != 0) return;
  ::setgroups(0, nullptr);
  if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(126);
}

void expect_one_line(const Finished& f, int code, const std::string& needle,
                     const std::string& context) {
  EXPECT_EQ(f.exit_code, code) << context << ": " << f.err;
  EXPECT_EQ(f.lines(), 1) << context << ": " << f.err;
  EXPECT_NE(f.err.find(needle), std::string::npos) << context << ": " << f.err;
  EXPECT_EQ(f.err.find("filesystem error"), std::string::npos) << context << ": " << f.err;
}

// --- 1: a point whose files cannot be written is failed, and --resume runs it again --------

TEST(SweepOutputs, APointWhoseFilesCannotBeWrittenIsFailedAndResumeRunsItAgain) {
  const fs::path dir = scratch("unwritable");
  // 0.2 s: a trace of ~300 kB each, beyond a file-size limit of 128 kB that the store keeps.
  const fs::path spec = spec_file(dir, spec_text(3, 0.2));
  const fs::path out = dir / "out";
  const std::vector<std::string> args = {"sweep",     spec.string(), "--quiet",
                                         "--threads", "1",           "--trace-every",
                                         "1",         "--out",       out.string()};
  const Finished limited = enmpc(args, dir / "limited", [] {
    const rlimit small{128 << 10, 128 << 10};
    ::setrlimit(RLIMIT_FSIZE, &small);
    ::signal(SIGXFSZ, SIG_IGN);  // write() fails with EFBIG
  });
  expect_one_line(limited, 1, "File too large", "limited");
  const fs::path store = out / "results.sqlite";
  ASSERT_EQ(stored(store, "status").size(), 3u);
  for (const std::string& s : stored(store, "status")) EXPECT_EQ(s, "failed");
  for (const std::string& s : stored(store, "failure"))
    EXPECT_EQ(s.rfind("outputs not written: ", 0), 0u) << s;
  for (const std::string& s : stored(store, "transitions_per_s")) EXPECT_EQ(s, "");
  EXPECT_EQ(table(out / "results.csv").size(), 4u);  // exported all the same
  // Without the limit, --resume runs exactly those points again.
  std::vector<std::string> resume = args;
  resume.push_back("--resume");
  const Finished again = enmpc(resume, dir / "again");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto after = table(out / "results.csv");
  ASSERT_EQ(after.size(), 4u);
  for (const std::string& s : column(after, "status")) EXPECT_EQ(s, "ok");
  for (int id = 0; id < 3; ++id)
    EXPECT_GT(fs::file_size(out / "points" / std::to_string(id) / "trace.csv"), 100000u);
  EXPECT_EQ(partial_files(out), std::vector<std::string>{});
  fs::remove_all(dir);
}

// --- 2: a damaged store is refused, never read as a shorter table --------------------------

TEST(SweepStore, ADamagedStoreIsRefusedNeverReadAsAShorterTable) {
  const fs::path dir = scratch("damaged");
  const fs::path good = finished_sweep(dir, "good", 38, 0.01);
  const std::string csv = slurp(good / "results.csv");
  const std::string store = slurp(good / "results.sqlite");
  ASSERT_GT(store.size(), 7u * 4096) << "the store must span the zeroed page";
  const fs::path spec = dir / "s.toml";
  // One zeroed page (dd if=/dev/zero bs=4096 seek=5 count=1 conv=notrunc).
  const fs::path bad = dir / "bad";
  fs::copy(good, bad, fs::copy_options::recursive);
  {
    std::fstream f(bad / "results.sqlite", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(5 * 4096);
    const std::string zeros(4096, '\0');
    f.write(zeros.data(), zeros.size());
  }
  expect_one_line(enmpc({"sweep", "--export", bad.string()}, dir / "export"), 2, "damaged",
                  "export");
  EXPECT_EQ(slurp(bad / "results.csv"), csv);
  expect_one_line(enmpc({"pareto", bad.string()}, dir / "pareto"), 2, "damaged", "pareto");
  EXPECT_FALSE(fs::exists(bad / "pareto.csv"));
  expect_one_line(enmpc({"sweep", spec.string(), "--resume", "--no-trace", "--out", bad.string()},
                        dir / "resume"),
                  2, "damaged", "resume");
  EXPECT_EQ(slurp(bad / "results.csv"), csv);
  // Random byte flips: each store is refused in one line or read whole, never shorter.
  std::mt19937 random(21);
  int refused = 0;
  for (int trial = 0; trial < 16; ++trial) {
    std::string flipped = store;
    for (int k = 0; k < 8; ++k)
      flipped[std::uniform_int_distribution<std::size_t>(100, flipped.size() - 1)(random)] ^=
          static_cast<char>(1 << std::uniform_int_distribution<int>(0, 7)(random));
    write(bad / "results.sqlite", flipped);
    const Finished f = enmpc({"sweep", "--export", bad.string()}, dir / "flip");
    if (f.exit_code == 0) {
      EXPECT_EQ(table(bad / "results.csv").size(), 39u) << "trial " << trial;
    } else {
      ++refused;
      EXPECT_EQ(f.exit_code, 2) << "trial " << trial << ": " << f.err;
      EXPECT_EQ(f.lines(), 1) << f.err;
    }
  }
  std::printf("byte flips: %d of 16 stores refused, the others read whole\n", refused);
  fs::remove_all(dir);
}

// --- 3: rows outside 0..points-1, another build's store, objects a sweep never makes -------

TEST(SweepStore, RowsOutsideThePointsAnotherBuildsStoreAndForeignObjectsAreRefused) {
  const fs::path dir = scratch("forged");
  const fs::path good = finished_sweep(dir, "good", 4);
  const fs::path spec = dir / "s.toml";
  const auto resume = [&](const fs::path& out, const std::string& stem) {
    return enmpc({"sweep", spec.string(), "--resume", "--no-trace", "--out", out.string()},
                 dir / stem);
  };
  for (const auto& [name, statement, needle] : std::vector<std::array<std::string, 3>>{
           {"row40", "INSERT INTO points (id, status, label) VALUES (40, 'ok', 'x')",
            "outside the sweep's points 0..3"},
           {"negative", "INSERT INTO points (id, status, label) VALUES (-1, 'ok', 'x')",
            "outside the sweep's points 0..3"},
           {"status", "UPDATE points SET status = 'fine' WHERE id = 2", "damaged"},
           {"trigger", "CREATE TRIGGER t AFTER INSERT ON points BEGIN DELETE FROM points; END",
            "holds the trigger 't'"},
           {"points", "UPDATE meta SET value = 'x' WHERE key = 'points'", "point count"}}) {
    const fs::path out = dir / name;
    fs::copy(good, out, fs::copy_options::recursive);
    sql(out / "results.sqlite", statement);
    const std::string csv = slurp(out / "results.csv");
    expect_one_line(resume(out, name), 2, needle, name + " resume");
    expect_one_line(enmpc({"sweep", "--export", out.string()}, dir / (name + "_export")), 2, needle,
                    name + " export");
    EXPECT_EQ(slurp(out / "results.csv"), csv) << name;
  }
  // Another build's store: read, exported, never resumed.
  const fs::path other = dir / "other";
  fs::copy(good, other, fs::copy_options::recursive);
  sql(other / "results.sqlite",
      "UPDATE meta SET value = 'enmpc 0.0.1 (build 00)' WHERE key = 'version'");
  expect_one_line(resume(other, "other"), 2, "was made by enmpc 0.0.1 (build 00)", "other build");
  EXPECT_EQ(enmpc({"sweep", "--export", other.string()}, dir / "other_export").exit_code, 0);
  fs::remove_all(dir);
}

// --- 5: "never" is null, and no front or percentile takes it for a time ---------------------

TEST(NeverSettled, IsNullAndLeftOutOfFrontsAndPercentiles) {
  const fs::path dir = scratch("never");
  // Pj = 1e6: the inverter never switches, the speed never settles.
  const Finished run =
      enmpc({"run", "--quiet", "--pj", "1e6", "--duration", "0.3", "--out", (dir / "run").string()},
            dir / "run");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json summary = json::parse(slurp(dir / "run" / "summary.json"));
  EXPECT_TRUE(summary["settling_time_start"].is_null()) << summary["settling_time_start"];

  const std::string load = "[base.load]\ninitial = 350.0\nsteps = [[0.25, 500.0]]\n";
  const fs::path spec =
      spec_file(dir, "[base]\nduration = 0.3\n" + load +
                         "[[base.controller]]\ntype = \"enmpc\"\nlabel = \"ENMPC\"\n"
                         "[[axis]]\nkey = \"controller.pj\"\nvalues = [1, 1e6]\n");
  const fs::path out = dir / "sweep";
  ASSERT_EQ(
      enmpc({"sweep", spec.string(), "--quiet", "--no-trace", "--out", out.string()}, dir / "sw")
          .exit_code,
      0);
  const auto rows = table(out / "results.csv");
  EXPECT_EQ(column(rows, "settling_time_start")[1], "");  // the Pj = 1e6 point
  const Finished pareto = enmpc(
      {"pareto", out.string(), "--quiet", "--x", "settling_time_start", "--y", "rms_speed_error"},
      dir / "pareto");
  ASSERT_EQ(pareto.exit_code, 0) << pareto.err;
  const auto front = table(out / "pareto.csv");
  ASSERT_GE(front.size(), 2u);
  for (const std::string& id : column(front, "id")) EXPECT_EQ(id, "0");
  for (const std::string& x : column(front, "settling_time_start")) EXPECT_GE(std::stod(x), 0);

  // Monte-Carlo percentiles of the settling time after the load step count only the times
  // that came.
  const fs::path mc_spec = spec_file(dir,
                                     "[base]\nduration = 0.3\n" + load +
                                         "[[base.controller]]\ntype = \"enmpc\"\nlabel = "
                                         "\"ENMPC\"\n[[axis]]\nkey = \"controller.pj\"\nvalues "
                                         "= [1, 1e6]\n[montecarlo]\nsamples = 2\nspread = 0.01\n",
                                     "mc");
  const fs::path mc = dir / "mc";
  ASSERT_EQ(
      enmpc({"sweep", mc_spec.string(), "--quiet", "--no-trace", "--out", mc.string()}, dir / "m")
          .exit_code,
      0);
  long settled = 0;
  for (const std::string& t : column(table(mc / "results.csv"), "settling_time_load")) {
    if (!t.empty()) {
      EXPECT_GE(std::stod(t), 0) << t;
      ++settled;
    }
  }
  ASSERT_EQ(enmpc({"pareto", mc.string(), "--quiet"}, dir / "mcp").exit_code, 0);
  bool found = false;
  for (const auto& row : table(mc / "montecarlo.csv"))
    if (row.size() == 7 && row[1] == "settling_time_load") {
      found = true;
      EXPECT_EQ(row[2], std::to_string(settled));
      for (int q = 3; q < 7; ++q)
        if (!row[q].empty()) {
          EXPECT_GE(std::stod(row[q]), 0) << row[q];
        }
    }
  EXPECT_TRUE(found);
  fs::remove_all(dir);
}

// --- 8: the sweep's folder is a result set ---------------------------------------------------

TEST(SweepFolder, NeverOverwritesDeletesOrFollowsWhatItDidNotWrite) {
  const fs::path dir = scratch("folder");
  const fs::path spec = spec_file(dir, spec_text(2));
  const auto sweep = [&](const fs::path& out, const std::string& stem,
                         const std::vector<std::string>& more = {}) {
    std::vector<std::string> args = {"sweep", spec.string(), "--quiet", "--out", out.string()};
    args.insert(args.end(), more.begin(), more.end());
    return enmpc(args, dir / stem);
  };
  // A folder of the user's: a results.csv, a points/0/trace.csv of their own.
  fs::create_directories(dir / "mine" / "points" / "0");
  write(dir / "mine" / "results.csv", "my table");
  write(dir / "mine" / "points" / "0" / "trace.csv", "my trace");
  expect_one_line(sweep(dir / "mine", "mine"), 2, "not part of an enmpc sweep", "user files");
  EXPECT_EQ(slurp(dir / "mine" / "results.csv"), "my table");
  EXPECT_EQ(slurp(dir / "mine" / "points" / "0" / "trace.csv"), "my trace");

  // A sweep's own folder with a link planted as points/0, or a file as points: refused, and
  // what the link points to stays untouched.
  const fs::path out = dir / "out";
  ASSERT_EQ(sweep(out, "first", {"--trace-every", "1"}).exit_code, 0);
  sql(out / "results.sqlite", "DELETE FROM points WHERE id = 0");  // so that 0 runs again
  fs::create_directories(dir / "victim");
  fs::remove_all(out / "points" / "0");
  fs::create_directory_symlink(dir / "victim", out / "points" / "0");
  expect_one_line(sweep(out, "link", {"--resume", "--trace-every", "1"}), 2, "points/0",
                  "planted link");
  EXPECT_TRUE(fs::is_empty(dir / "victim"));
  fs::remove(out / "points" / "0");
  fs::remove_all(out / "points");
  write(out / "points", "a file");
  expect_one_line(sweep(out, "file", {"--resume", "--trace-every", "1"}), 2, "'points'",
                  "points is a file");
  EXPECT_EQ(slurp(out / "points"), "a file");

  // /, ., .. and the current folder are no sweep's folder.
  const auto in_dir = [&] { (void)!::chdir((dir / "mine").c_str()); };
  for (const std::string& bad :
       {std::string("/"), std::string("."), std::string(".."), (dir / "mine").string()}) {
    const Finished f =
        enmpc({"sweep", spec.string(), "--quiet", "--out", bad}, dir / "bad", in_dir);
    EXPECT_EQ(f.exit_code, 2) << bad << ": " << f.err;
    EXPECT_EQ(f.lines(), 1) << f.err;
  }
  EXPECT_EQ(slurp(dir / "mine" / "results.csv"), "my table");

  // Another kind of set is not a sweep's folder, and a sweep's folder is not run's.
  ASSERT_EQ(enmpc({"run", "--quiet", "--duration", "0.01", "--out", (dir / "runset").string()},
                  dir / "run")
                .exit_code,
            0);
  expect_one_line(sweep(dir / "runset", "into_run"), 2, "result set of an enmpc run", "run set");
  ASSERT_EQ(sweep(dir / "sweepset", "sweepset").exit_code, 0);
  const std::string csv = slurp(dir / "sweepset" / "results.csv");
  expect_one_line(
      enmpc({"run", "--quiet", "--duration", "0.01", "--out", (dir / "sweepset").string()},
            dir / "run2"),
      2, "folder of an enmpc sweep", "sweep set");
  EXPECT_EQ(slurp(dir / "sweepset" / "results.csv"), csv);

  // Names that sanitise to nothing or to `run` do not default to out/run.
  const fs::path cwd = scratch("folder_cwd");
  const auto in_cwd = [&] { (void)!::chdir(cwd.c_str()); };
  const fs::path bang = spec_file(dir, spec_text(1, 0.01, "", "!!!"), "bang");
  const fs::path named_run = spec_file(dir, spec_text(1, 0.01, "", "Run"), "named_run");
  ASSERT_EQ(enmpc({"sweep", bang.string(), "--quiet"}, dir / "bang", in_cwd).exit_code, 0);
  ASSERT_EQ(enmpc({"sweep", named_run.string(), "--quiet"}, dir / "named", in_cwd).exit_code, 0);
  EXPECT_FALSE(fs::exists(cwd / "out" / "run"));
  EXPECT_TRUE(fs::exists(cwd / "out" / "sweep" / "results.sqlite"));
  EXPECT_TRUE(fs::exists(cwd / "out" / "sweep-run" / "results.sqlite"));
  fs::remove_all(cwd);
  fs::remove_all(dir);
}

// --- 9: one process at a time --------------------------------------------------------------

TEST(SweepFolder, TwoSweepsOrAResumeBesideARunningSweepAreRefused) {
  const fs::path dir = scratch("concurrent");
  // Long enough to be running still when the others start; stopped once they have been refused.
  const fs::path spec = spec_file(dir, spec_text(40, 2.0));
  const fs::path out = dir / "out";
  const std::vector<std::string> args = {"sweep", spec.string(), "--quiet", "--threads",
                                         "1",     "--no-trace",  "--out",   out.string()};
  Child first(args, dir / "first");
  for (int i = 0; i < 1000 && !fs::exists(out / "results.sqlite"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::vector<std::string> resume = args;
  resume.push_back("--resume");
  expect_one_line(enmpc(resume, dir / "resume"), 2, "being written by another enmpc run",
                  "resume beside");
  expect_one_line(enmpc(args, dir / "second"), 2, "being written by another enmpc run", "second");
  expect_one_line(enmpc({"pareto", out.string()}, dir / "pareto"), 2,
                  "being written by another enmpc run", "pareto beside");
  first.kill(SIGKILL);
  first.wait();
  // What it stored is whole, and resumable.
  ASSERT_EQ(enmpc({"sweep", "--export", out.string()}, dir / "killed").exit_code, 0);
  EXPECT_LT(table(out / "results.csv").size(), 41u);

  // Four started at once into a new folder: one sweeps, the others are refused in one line
  // (by the lock while it sweeps, by its store once it has finished).
  const fs::path four = dir / "four";
  const std::vector<std::string> four_args = {
      "sweep",   spec_file(dir, spec_text(4, 0.05), "four").string(),
      "--quiet", "--no-trace",
      "--out",   four.string()};
  std::vector<Child> children;
  for (int i = 0; i < 4; ++i) children.emplace_back(four_args, dir / fmt::format("c{}", i));
  int ok = 0;
  for (Child& c : children) {
    const Finished f = c.wait();
    ok += f.exit_code == 0;
    if (f.exit_code != 0) {
      EXPECT_EQ(f.exit_code, 2) << f.err;
      EXPECT_EQ(f.lines(), 1) << f.err;
    }
  }
  EXPECT_EQ(ok, 1);
  ASSERT_EQ(enmpc({"sweep", "--export", four.string()}, dir / "export").exit_code, 0);
  EXPECT_EQ(table(four / "results.csv").size(), 5u);
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find("enmpc-staging"), std::string::npos)
        << entry.path();
  fs::remove_all(dir);
}

// --- 10: pareto never follows links planted in the folder -----------------------------------

TEST(Pareto, NeverWritesThroughLinksPlantedInTheFolder) {
  const fs::path dir = scratch("links");
  const fs::path out = finished_sweep(dir, "out", 3, 0.3);
  const std::vector<std::string> planted = {
      "gnuplot.log", "pareto.csv.partial", "pareto.svg.partial", "pareto.png.partial",
      "pareto.csv",  "pareto_front_0.dat", "pareto.gp"};
  for (std::size_t i = 0; i < planted.size(); ++i) {
    write(dir / fmt::format("victim{}", i), "keep");
    fs::create_symlink(dir / fmt::format("victim{}", i), out / planted[i]);
  }
  const Finished f = enmpc({"pareto", out.string(), "--quiet"}, dir / "pareto");
  EXPECT_EQ(f.exit_code, 0) << f.err;
  for (std::size_t i = 0; i < planted.size(); ++i)
    EXPECT_EQ(slurp(dir / fmt::format("victim{}", i)), "keep") << planted[i];
  EXPECT_FALSE(fs::is_symlink(out / "pareto.csv"));
  EXPECT_GT(fs::file_size(out / "pareto.png"), 1000u);
  fs::remove_all(dir);
}

// --- 11: cells a spreadsheet would run are text; no control character reaches a terminal ----

TEST(UserText, FormulaCellsStayTextAndControlCharactersNeverReachTheTerminal) {
  const fs::path dir = scratch("text");
  const std::vector<std::string> labels = {"=HYPERLINK(\"http://x\")", "+1", "-2", "@SUM(A1)"};
  std::string scenario = "name = \"t\"\nduration = 0.01\n";
  for (const std::string& l : labels)
    scenario += fmt::format("[[controller]]\ntype = \"enmpc\"\nlabel = '{}'\n", l);
  write(dir / "t.toml", scenario);
  ASSERT_EQ(enmpc({"run", (dir / "t.toml").string(), "--quiet", "--out", (dir / "run").string()},
                  dir / "run")
                .exit_code,
            0);
  const auto comparison = table(dir / "run" / "comparison.csv");
  ASSERT_EQ(comparison.size(), 1 + labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) EXPECT_EQ(comparison[1 + i][0], "'" + labels[i]);

  std::string spec = "[base]\nduration = 0.3\n";
  for (const char* l : {"=1+1", "@x"})
    spec += fmt::format("[[base.controller]]\ntype = \"enmpc\"\nlabel = '{}'\n", l);
  spec += "[[axis]]\nkey = \"controller.pj\"\nvalues = [1, 10]\n";
  const fs::path out = dir / "sweep";
  ASSERT_EQ(enmpc({"sweep", spec_file(dir, spec).string(), "--quiet", "--no-trace", "--out",
                   out.string()},
                  dir / "sweep")
                .exit_code,
            0);
  for (const std::string& label : column(table(out / "results.csv"), "label"))
    EXPECT_TRUE(label == "'=1+1" || label == "'@x") << label;
  ASSERT_EQ(enmpc({"pareto", out.string(), "--quiet"}, dir / "pareto").exit_code, 0);
  for (const std::string& family : column(table(out / "pareto.csv"), "family"))
    EXPECT_TRUE(family == "'=1+1" || family == "'@x") << family;

  // A label with terminal controls, forged into the store: pareto prints none of them.
  sql(out / "results.sqlite",
      "UPDATE points SET label = 'red' || char(27) || '[31m' || char(7) || char(155) || 'x'");
  const Finished shown = enmpc({"pareto", out.string()}, dir / "shown");
  EXPECT_EQ(shown.exit_code, 0) << shown.err;
  for (const std::string& text : {shown.out, shown.err}) {
    EXPECT_EQ(text.find('\x1b'), std::string::npos) << text;
    EXPECT_EQ(text.find('\x07'), std::string::npos) << text;
    EXPECT_EQ(text.find("\xc2\x9b"), std::string::npos) << text;
  }
  fs::remove_all(dir);
}

// --- 13: no recursion that grows with the user's text ---------------------------------------

TEST(Pareto, AMetricNameOf30000CharactersIsRefusedInOneLine) {
  const fs::path dir = scratch("long_name");
  const fs::path out = finished_sweep(dir, "out", 2);
  const Finished f = enmpc({"pareto", out.string(), "--x", std::string(30000, 'a')}, dir / "p");
  EXPECT_EQ(f.signal, 0);
  expect_one_line(f, 2, "not a metric of this sweep", "--x");
  const Finished g = enmpc({"pareto", out.string(), "--y", std::string(30000, '+')}, dir / "q");
  expect_one_line(g, 2, "letters, digits", "--y");
  fs::remove_all(dir);
}

// --- 14: specs are read like scenario files --------------------------------------------------

TEST(SweepSpecs, OnlyRegularFilesOfBoundedSizeAreRead) {
  const fs::path dir = scratch("specs");
  const fs::path fifo = dir / "fifo.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  fs::create_directories(dir / "folder.toml");
  write(dir / "big.toml", "# " + std::string(2 << 20, 'x') + "\n" + spec_text(1));
  for (const auto& [path, needle] : std::vector<std::pair<std::string, std::string>>{
           {fifo.string(), "not a regular file"},
           {"/dev/zero", "not a regular file"},
           {(dir / "folder.toml").string(), "is a folder"},
           {(dir / "big.toml").string(), "may have at most 1048576 bytes"}}) {
    bool timed_out = false;
    const Finished f = Child({"sweep", path, "--out", (dir / "out").string()}, dir / "log")
                           .wait_for(20, &timed_out);
    EXPECT_FALSE(timed_out) << path;
    expect_one_line(f, 2, needle, path);
    EXPECT_FALSE(fs::exists(dir / "out")) << path;
  }
  fs::remove_all(dir);
}

// --- 15: sizes before samples; a long check shows its progress -------------------------------

TEST(SweepSizes, AreCheckedBeforeAnythingIsDrawnAndALongCheckShowsProgress) {
  const fs::path dir = scratch("sizes");
  const fs::path lhs = spec_file(dir,
                                 "mode = \"lhs\"\nsamples = 20000000\n[base]\nduration = 0.01\n"
                                 "[[base.controller]]\ntype = \"enmpc\"\n[[axis]]\nkey = "
                                 "\"controller.pj\"\nrange = [1, 10]\n",
                                 "lhs");
  const Finished f = enmpc({"sweep", lhs.string(), "--out", (dir / "out").string()}, dir / "lhs");
  expect_one_line(f, 2, "pass --yes", "lhs");
  std::printf("2e7 LHS samples refused with %ld kB peak RSS\n", f.max_rss_kb);
  EXPECT_LT(f.max_rss_kb, 150 * 1024);  // drawn first, they took 1.27 GB
  EXPECT_FALSE(fs::exists(dir / "out"));

  // 999,950,884 points with --yes: the check of every point shows its progress.
  const fs::path grid =
      spec_file(dir,
                "[base]\nduration = 0.01\n[[base.controller]]\ntype = \"enmpc\"\n[[axis]]\n"
                "key = \"vdc\"\nlinspace = [100, 500, 31622]\n[[axis]]\nkey = \"controller.pj\"\n"
                "linspace = [0.001, 1, 31622]\n",
                "grid");
  Child child({"sweep", grid.string(), "--yes", "--out", (dir / "out").string()}, dir / "grid");
  bool shown = false;
  for (int i = 0; i < 200 && !shown; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    shown = slurp(dir / "grid.err").find("checking: ") != std::string::npos;
  }
  child.kill();
  child.wait();
  EXPECT_TRUE(shown) << slurp(dir / "grid.err");
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

// --- 16: every error before simulating: one line naming the path, exit 2, nothing written ----

TEST(SweepErrors, AreOneLineNamingThePathAndWriteNothing) {
  const fs::path dir = scratch("errors");
  const fs::path spec = spec_file(dir, spec_text(2));
  // An over-long name and a link loop, for sweep, export and pareto.
  const std::string long_name = (dir / std::string(300, 'a') / "out").string();
  fs::create_directory_symlink(dir / "loop", dir / "loop");
  for (const std::string& path : {long_name, (dir / "loop" / "out").string()}) {
    expect_one_line(enmpc({"sweep", spec.string(), "--out", path}, dir / "e1"), 2, path, "sweep");
    expect_one_line(enmpc({"sweep", "--export", path}, dir / "e2"), 2, path, "export");
    expect_one_line(enmpc({"pareto", path}, dir / "e3"), 2, path, "pareto");
  }
  // Unreadable parent folder (as a user: root reads everything).
  fs::create_directories(dir / "closed");
  fs::permissions(dir / "closed", fs::perms::owner_all);
  fs::permissions(dir, fs::perms::all);
  expect_one_line(enmpc({"sweep", spec.string(), "--out", (dir / "closed" / "out").string()},
                        dir / "e4", as_user),
                  2, "Permission denied", "closed parent");

  // A read-only sweep folder: pareto and export say so before anything; a read-only store is
  // refused by --resume before a point runs.
  const fs::path ro = finished_sweep(dir, "ro", 2);
  const std::string csv = slurp(ro / "results.csv");
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                          fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  const std::string cannot = "cannot write " + ro.string();
  expect_one_line(enmpc({"pareto", ro.string()}, dir / "e5", as_user), 2,
                  "cannot write in " + ro.string(), "read-only pareto");
  expect_one_line(enmpc({"sweep", "--export", ro.string()}, dir / "e6", as_user), 2, cannot,
                  "read-only export");
  EXPECT_EQ(slurp(ro / "results.csv"), csv);
  fs::permissions(ro, fs::perms::all);
  fs::permissions(ro / "results.sqlite",
                  fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  sql(ro / "results.sqlite", "DELETE FROM points WHERE id = 1");
  fs::permissions(ro / "results.sqlite",
                  fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  expect_one_line(enmpc({"sweep", spec.string(), "--resume", "--no-trace", "--out", ro.string()},
                        dir / "e7", as_user),
                  2, "read-only", "read-only store");

  // A refused --resume leaves an empty store file as it was: no database, no log beside it.
  const fs::path empty = finished_sweep(dir, "empty", 2);
  fs::resize_file(empty / "results.sqlite", 0);
  expect_one_line(enmpc({"sweep", spec.string(), "--resume", "--no-trace", "--out", empty.string()},
                        dir / "e8"),
                  2, "an empty file", "empty store");
  EXPECT_EQ(fs::file_size(empty / "results.sqlite"), 0u);
  EXPECT_FALSE(fs::exists(empty / "results.sqlite-wal"));
  EXPECT_FALSE(fs::exists(empty / "results.sqlite-shm"));

  // 0.02 s: no error window after the 0.2 s ramp, so rms_speed_error is null for every point
  // (docs/metrics.md "Empty window"): nothing to draw against it, one line, nothing written.
  // A metric that is zero everywhere (no violations) is drawn on linear axes, no *.partial left.
  const fs::path zero = finished_sweep(dir, "zero", 2, 0.02);
  expect_one_line(enmpc({"pareto", zero.string()}, dir / "e9n"), 2, "rms_speed_error",
                  "empty error window");
  EXPECT_FALSE(fs::exists(zero / "pareto.png"));
  const Finished p = enmpc({"pareto", zero.string(), "--y", "constraint_violations"}, dir / "e9");
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("linear axes"), std::string::npos) << p.out;
  EXPECT_EQ(partial_files(zero), std::vector<std::string>{});
  EXPECT_TRUE(fs::exists(zero / "pareto.png"));

  // `run --out A/B` inside the set A: refused, naming A; A stays a set.
  const fs::path a = dir / "A";
  ASSERT_EQ(
      enmpc({"run", "--quiet", "--duration", "0.01", "--out", a.string()}, dir / "a").exit_code, 0);
  expect_one_line(
      enmpc({"run", "--quiet", "--duration", "0.01", "--out", (a / "B").string()}, dir / "ab"), 2,
      "is inside " + a.string(), "run inside a set");
  EXPECT_FALSE(fs::exists(a / ".B.enmpc-lock"));
  EXPECT_FALSE(fs::exists(a / "B"));
  EXPECT_EQ(
      enmpc({"run", "--quiet", "--duration", "0.01", "--out", a.string()}, dir / "a2").exit_code,
      0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace enmpc::test
