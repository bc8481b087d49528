#include "sweep_command.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "sim/one_line.hpp"
#include "sim/sweep_folder.hpp"
#include "sim/sweep_mpi.hpp"
#include "sim/sweep_runner.hpp"
#include "sim/sweep_spec.hpp"
#include "sim/sweep_store.hpp"
#include "sim/writers.hpp"
#include "sweep_progress.hpp"

namespace enmpc::app {
namespace {

namespace fs = std::filesystem;

int refuse(const std::string& what) {
  fmt::print(stderr, "enmpc sweep: error: {}\n", sim::one_line(what));
  return 2;
}

// Parses, expands and checks the spec; "" if it can run. A long check shows its progress.
std::string prepare(const SweepOptions& options, bool quiet, sim::SweepSpec& spec,
                    sim::SweepColumns& columns, std::string& hash) {
  std::string error;
  // The size is checked before any random or Latin-hypercube sample is drawn.
  if (!sim::load_sweep_spec(options.spec, spec, error,
                            options.yes ? sim::kMaxSweep : sim::kLargeSweep))
    return error;
  ProgressLine line("checking", quiet, std::chrono::seconds(1));
  const auto started = std::chrono::steady_clock::now();
  bool shown = false;
  const std::string e = sim::check_points(spec, [&](long checked, long to_check) {
    const bool final = checked == to_check;
    // Quick checks print nothing; from a second on, a progress line.
    if (!shown && (final || std::chrono::steady_clock::now() - started < std::chrono::seconds(1)))
      return;
    shown = true;
    line.update(static_cast<double>(checked), static_cast<double>(to_check),
                static_cast<double>(checked), "points", "", final);
  });
  if (!e.empty()) return e;
  columns = sim::sweep_columns(spec);
  hash = sim::sweep_hash(spec, columns);
  return {};
}

// The default --out: out/<name>, but never the sets of `enmpc run` (out/run) or `reproduce`.
fs::path default_out(const std::string& name) {
  const bool named = std::any_of(
      name.begin(), name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)); });
  std::string folder = named ? sim::folder_name(name) : "sweep";
  if (folder == "run" || folder == "reproduce") folder = "sweep-" + folder;
  return fs::path("out") / folder;
}

int export_only(const SweepOptions& options) {
  if (!options.spec.empty()) return refuse("--export DIR takes no spec");
  sim::SweepFolder folder;
  if (std::string e = folder.open(options.export_dir, "--export " + options.export_dir,
                                  sim::SweepFolder::Use::kRead);
      !e.empty())
    return refuse(e);
  folder.remove_leftovers();
  if (std::string e = sim::export_results(folder.path()); !e.empty()) return refuse(e);
  if (!options.quiet) fmt::print("{}\n", (fs::path(options.export_dir) / "results.csv").string());
  return 0;
}

}  // namespace

void add_sweep_options(CLI::App& command, SweepOptions& o) {
  command.add_option("spec", o.spec, "Sweep spec (TOML, see sweeps/ and docs/SWEEPS.md)");
  command
      .add_option("--out", o.out,
                  "Folder of the sweep (results.sqlite, results.csv, points/): new, empty or "
                  "this sweep's; locked while it runs")
      ->default_str("out/<spec name>");
  command.add_option("--threads", o.threads, "Worker threads, in 1..1024")
      ->default_str("all cores; 1 per rank under MPI")
      ->check(CLI::Range(1, 1024));
  command.add_flag("--resume", o.resume,
                   "Run only the points missing from OUT/results.sqlite and those whose files "
                   "could not be written (same spec and build of enmpc only)");
  auto* every = command
                    .add_option("--trace-every", o.trace_every,
                                "Write trace.csv, switching.csv and summary.json of every "
                                "N-th point (id % N == 0) into OUT/points/<id>/, in 1..1e9")
                    ->check(CLI::Range(1L, 1'000'000'000L))
                    ->capture_default_str();
  command.add_flag("--no-trace", o.no_trace, "Write no trace files at all")->excludes(every);
  command.add_flag("--quiet", o.quiet, "No progress line; only errors");
  command.add_flag("--yes", o.yes, "Run a sweep of more than 1,000,000 points");
  command.add_option("--export", o.export_dir,
                     "Only write DIR/results.csv from DIR/results.sqlite (no spec needed)");
}

int sweep_command(const SweepOptions& options) {
  if (!options.export_dir.empty()) return export_only(options);
  if (options.spec.empty()) return refuse("a sweep spec is required (enmpc sweep SPEC.toml)");

  if (!sim::mpi_available() && sim::launcher_ranks() > 1)
    // Every rank would run the whole sweep into the same store.
    return refuse(
        "this enmpc was built without MPI (ENMPC_WITH_MPI=OFF): run it without mpirun/srun, or "
        "rebuild with libopenmpi-dev installed");
  std::optional<sim::MpiSession> mpi;
  if (sim::mpi_launched()) mpi.emplace();
  const bool root = !mpi || mpi->rank() == 0;

  sim::SweepSpec spec;
  sim::SweepColumns columns;
  std::string hash;
  const std::string error = prepare(options, options.quiet || !root, spec, columns, hash);
  if (mpi) {
    // Every rank expands the spec itself; they must agree on it.
    const std::string root_hash = mpi->broadcast(hash);
    if (!mpi->all(error.empty() && hash == root_hash)) {
      if (!root) return 2;
      return refuse(error.empty() ? "another rank could not read the spec or its scenario, or "
                                    "expanded it differently (the files must be the same on "
                                    "every machine)"
                                  : error);
    }
  } else if (!error.empty()) {
    return refuse(error);
  }

  sim::SweepRunOptions run;
  run.out = options.out.empty() ? default_out(spec.name) : fs::path(options.out);
  run.trace_every = options.no_trace ? 0 : options.trace_every;
  run.threads = options.threads > 0 ? options.threads
                : mpi               ? 1
                : std::thread::hardware_concurrency()
                    ? static_cast<int>(std::thread::hardware_concurrency())
                    : 1;

  // The folder is held (locked) until the sweep has ended; everything is checked before a
  // point runs (sim/sweep_folder.hpp, sim/sweep_store.hpp).
  sim::SweepFolder folder;
  std::unique_ptr<sim::SweepStore> store;
  std::vector<long> todo;
  std::string open_error;
  if (root) {
    open_error =
        folder.open(run.out, "--out " + run.out.string(),
                    options.resume ? sim::SweepFolder::Use::kResume : sim::SweepFolder::Use::kNew);
    if (open_error.empty() && !folder.has_store())
      open_error = folder.create(columns, hash, spec.text, spec.points);
    if (open_error.empty())
      store = sim::SweepStore::open_resume(folder.store(), columns, hash, spec.points, open_error);
    std::vector<long> final_ids, rerun;
    if (store && store->stored_ids(final_ids, rerun, open_error))
      todo = sim::missing_ids(spec.points, final_ids);
    const bool traces = std::any_of(todo.begin(), todo.end(),
                                    [&](long id) { return !sim::trace_dir_of(run, id).empty(); });
    if (open_error.empty() && traces) open_error = folder.make_points_folder();
  }
  if (mpi && !mpi->all(open_error.empty())) {
    if (!root) return 2;
  }
  if (!open_error.empty()) return refuse(open_error);

  if (!root) {
    sim::mpi_worker_loop(spec, columns, run);
    return 0;
  }

  std::unique_ptr<sim::RemoteWorkers> remote = mpi ? sim::mpi_workers(*mpi) : nullptr;
  sim::SweepCounts counts;
  counts.total = spec.points;
  counts.done = spec.points - static_cast<long>(todo.size());
  const long before = counts.done;
  ProgressLine line("sweep", options.quiet);
  const std::string run_error =
      sim::run_sweep(spec, columns, *store, todo, run, remote.get(), counts,
                     [&](const sim::SweepCounts& c, bool final) {
                       line.update(static_cast<double>(c.done), static_cast<double>(c.total),
                                   static_cast<double>(c.done - before), "points",
                                   fmt::format("{} failed", c.failed), final);
                     });
  store->finish();
  store.reset();
  // results.csv is written even when points failed to write their files: their rows are there.
  long rows = 0;
  std::string export_error = sim::export_results(folder.path(), &rows);
  if (run_error.empty() && export_error.empty() && rows != spec.points)
    export_error = fmt::format("{} holds {} rows for the sweep's {} points",
                               folder.store().string(), rows, spec.points);
  if (const std::string& e = run_error.empty() ? export_error : run_error; !e.empty()) {
    fmt::print(stderr, "enmpc sweep: error: {}\n", sim::one_line(e));
    return 1;
  }
  if (!options.quiet)
    fmt::print("{} points ({} run now, {} of them failed or invalid) in {} and {}\n", rows,
               counts.ran, counts.failed, (run.out / "results.sqlite").string(),
               (run.out / "results.csv").string());
  return 0;
}

}  // namespace enmpc::app
