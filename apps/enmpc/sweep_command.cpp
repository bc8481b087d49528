#include "sweep_command.hpp"

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "sim/one_line.hpp"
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

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Parses, expands and checks the spec; "" if it can run.
std::string prepare(const SweepOptions& options, sim::SweepSpec& spec, sim::SweepColumns& columns,
                    std::string& hash) {
  std::string error;
  if (!sim::load_sweep_spec(options.spec, spec, error)) return error;
  if (spec.points > sim::kLargeSweep && !options.yes)
    return fmt::format("{}: the sweep has {}{} points, more than {}: pass --yes to run it",
                       options.spec, spec.points > sim::kLargeSweep * 1000 ? "over " : "",
                       spec.points, sim::kLargeSweep);
  if (std::string e = sim::check_points(spec); !e.empty()) return e;
  columns = sim::sweep_columns(spec);
  hash = sim::sweep_hash(spec, columns);
  return {};
}

}  // namespace

void add_sweep_options(CLI::App& command, SweepOptions& o) {
  command.add_option("spec", o.spec, "Sweep spec (TOML, see sweeps/ and docs/SWEEPS.md)");
  command.add_option("--out", o.out, "Folder for results.sqlite, results.csv and traces")
      ->default_str("out/<spec name>");
  command.add_option("--threads", o.threads, "Worker threads, in 1..1024")
      ->default_str("all cores; 1 per rank under MPI")
      ->check(CLI::Range(1, 1024));
  command.add_flag("--resume", o.resume,
                   "Run only the points missing from OUT/results.sqlite (same spec only)");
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
  if (!options.export_dir.empty()) {
    if (!options.spec.empty()) return refuse("--export DIR takes no spec");
    if (std::string e = sim::export_results(options.export_dir); !e.empty()) return refuse(e);
    if (!options.quiet) fmt::print("{}\n", (fs::path(options.export_dir) / "results.csv").string());
    return 0;
  }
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
  const std::string error = prepare(options, spec, columns, hash);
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
  run.out =
      options.out.empty() ? fs::path("out") / sim::folder_name(spec.name) : fs::path(options.out);
  run.trace_every = options.no_trace ? 0 : options.trace_every;
  run.threads = options.threads > 0 ? options.threads
                : mpi               ? 1
                : std::thread::hardware_concurrency()
                    ? static_cast<int>(std::thread::hardware_concurrency())
                    : 1;

  std::unique_ptr<sim::SweepStore> store;
  std::vector<long> todo;
  std::string open_error;
  if (root) {
    const fs::path file = run.out / "results.sqlite";
    if (fs::exists(file) && !options.resume) {
      open_error = fmt::format(
          "{} exists: pass --resume to finish that sweep, or choose another "
          "--out",
          file.string());
    } else {
      std::error_code made;
      fs::create_directories(run.out, made);
      if (made) {
        open_error =
            fmt::format("--out {}: cannot create folder: {}", run.out.string(), made.message());
      } else {
        store = sim::SweepStore::open(file, columns, hash, read_text(options.spec), spec.points,
                                      options.resume, open_error);
        if (store) todo = sim::missing_ids(spec.points, store->stored_ids());
      }
    }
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
  store.reset();
  if (!run_error.empty()) {
    fmt::print(stderr, "enmpc sweep: error: {}\n", sim::one_line(run_error));
    return 1;
  }
  if (std::string e = sim::export_results(run.out); !e.empty()) {
    fmt::print(stderr, "enmpc sweep: error: {}\n", sim::one_line(e));
    return 1;
  }
  if (!options.quiet)
    fmt::print("{} points ({} run now, {} of them failed or invalid) in {} and {}\n", counts.done,
               counts.ran, counts.failed, (run.out / "results.sqlite").string(),
               (run.out / "results.csv").string());
  return 0;
}

}  // namespace enmpc::app
