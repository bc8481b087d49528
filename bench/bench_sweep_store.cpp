// The cost of the results store of `enmpc sweep`: one point's row inserted in its own
// transaction (WAL, synchronous=NORMAL), the row of a real run of the sweep's columns.

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>

#include "sim/sweep_record.hpp"
#include "sim/sweep_spec.hpp"
#include "sim/sweep_store.hpp"

namespace {

using namespace enmpc::sim;

void BM_StoreInsertPerPoint(benchmark::State& state) {
  SweepSpec spec;
  std::string error;
  parse_sweep_spec(
      "[base]\nduration = 0.01\n[[base.controller]]\ntype = \"enmpc\"\n[[axis]]\n"
      "key = \"controller.pj\"\nlogspace = [1e-3, 1e3, 1000000]\n",
      "bench.toml", spec, error);
  const SweepColumns columns = sweep_columns(spec);
  std::string ignored;
  PointRecord row = run_point(spec, columns, 0, "", ignored);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("enmpc_bench_store_" + std::to_string(::getpid()) + ".sqlite");
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
  const std::string hash = sweep_hash(spec, columns);
  error = SweepStore::create(path, columns, hash, "", spec.points);
  auto store = SweepStore::open_resume(path, columns, hash, spec.points, error);
  if (!store) {
    state.SkipWithError(error.c_str());
    return;
  }
  long id = 0;
  for (auto _ : state) {
    row.id = id;
    row.cells[0] = static_cast<std::int64_t>(id++);
    if (!store->insert(row, error)) state.SkipWithError(error.c_str());
  }
  store.reset();
  state.counters["bytes_per_1000_points"] =
      static_cast<double>(std::filesystem::file_size(path)) * 1000.0 / static_cast<double>(id);
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
}
BENCHMARK(BM_StoreInsertPerPoint)->Unit(benchmark::kMicrosecond)->Iterations(5000);

}  // namespace

BENCHMARK_MAIN();
