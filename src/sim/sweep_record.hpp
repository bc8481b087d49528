#pragma once
// The columns of a sweep's results table and one point's row. The input columns are the
// flattened settings of summary.json (scenario_json), the metric columns every numeric field
// of summary.json that is not a setting: a metric added to summary.json becomes a column
// without any change here.

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "metrics.hpp"
#include "simulation.hpp"
#include "sweep_spec.hpp"

namespace enmpc::sim {

using Cell = std::variant<std::monostate, std::int64_t, double, std::string>;

enum class ColumnRole { kId, kSample, kAxis, kFactor, kInput, kStatus, kMetric, kTiming };

struct SweepColumn {
  std::string name;
  ColumnRole role;
};

struct SweepColumns {
  std::vector<SweepColumn> columns;
  int index_of(const std::string& name) const;  // -1 if absent
};

// id, sample, axis.<key>..., mc.<parameter>..., inputs..., status, failure, metrics...,
// wall_s and the controller_ns.* timings last.
SweepColumns sweep_columns(const SweepSpec& spec);

// The failure text of a point whose files could not be written (a full disk, a file-size
// limit) begins with this; --resume runs such points again.
inline constexpr const char* kOutputsNotWritten = "outputs not written: ";

// Status of a point: ok, failed (the run diverged, or its files could not be written) or
// invalid (an impossible Monte-Carlo plant, not run).
struct PointRecord {
  long id = 0;
  std::vector<Cell> cells;  // one per column
};

// Runs point `id` (unless invalid) and returns its row; `wall_s` is measured around the run.
// If `points_dir` is not empty the run's trace.csv, switching.csv and summary.json go to
// points_dir/<id>/ (sweep_folder.hpp: staged, then renamed). If they cannot be written the
// point is failed with kOutputsNotWritten and the reason, which also goes to `write_error`.
PointRecord run_point(const SweepSpec& spec, const SweepColumns& columns, long id,
                      const std::string& points_dir, std::string& write_error);

// The row of a point from its simulation (exposed for tests).
PointRecord point_record(const SweepSpec& spec, const SweepColumns& columns,
                         const SweepPoint& point, const SimulationResult& result,
                         const Metrics& metrics, double wall_s);

// A hash of everything that determines the points and the columns (not of the spec's text:
// comments and layout do not matter, a changed base scenario file does) and of the build of
// enmpc (program_version()), as 16 hex digits.
std::string sweep_hash(const SweepSpec& spec, const SweepColumns& columns);

// Cells <-> bytes, for MPI messages (CBOR keeps doubles exact).
std::vector<std::uint8_t> encode_record(const PointRecord& record);
bool decode_record(const std::vector<std::uint8_t>& bytes, PointRecord& record);

}  // namespace enmpc::sim
