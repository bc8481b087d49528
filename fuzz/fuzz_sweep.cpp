// libFuzzer target: what `enmpc sweep` and `enmpc pareto` read. An input that begins as an SQLite
// file is a results store, read from its bytes with the checks of every open
// (SweepStore::open_bytes): refused in one line, or every row it gives is a point of the sweep
// (id in 0..points-1, one cell per column, no more rows than points) and results.csv reads back
// with one field per column. Anything else is a sweep spec (sim::parse_sweep_spec, at most 64
// points): refused in one line, or it expands to points that agree with the spec, and
// check_points either refuses in one line or its first, middle and last points are valid
// scenarios.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/sweep_record.hpp"
#include "sim/sweep_spec.hpp"
#include "sim/sweep_store.hpp"

#include "../tests/rfc4180_reader.hpp"
#include "fuzz_check.hpp"

namespace {

using namespace enmpc::sim;

constexpr long kMaxPoints = 64;  // points a spec may expand to here (speed)

bool one_line(const std::string& error) {
  return !error.empty() && error.find('\n') == std::string::npos;
}

void store(const std::string& bytes) {
  std::string error;
  std::unique_ptr<SweepStore> s = SweepStore::open_bytes(bytes, "fuzz.sqlite", error);
  if (!s) {
    require(one_line(error));
    return;
  }
  require(s->points() >= 1 && s->points() <= kMaxSweep);
  const std::vector<std::string>& names = s->column_names();
  require(!names.empty() && names[0] == "id");
  std::vector<std::vector<Cell>> rows;
  if (!s->rows(rows, error)) {
    require(one_line(error) && rows.empty());
    return;
  }
  require(static_cast<long>(rows.size()) <= s->points());
  for (const std::vector<Cell>& row : rows) {
    require(row.size() == names.size());
    const auto* id = std::get_if<std::int64_t>(&row[0]);
    require(id && *id >= 0 && *id < s->points());
  }
  std::vector<long> final_ids, rerun;
  if (s->stored_ids(final_ids, rerun, error))
    require(final_ids.size() + rerun.size() == rows.size());
  const auto csv = enmpc::test::read_csv(results_csv(names, rows));
  require(csv.size() == rows.size() + 1);
  for (const auto& line : csv) require(line.size() == names.size());
}

void spec(const std::string& text) {
  SweepSpec spec;
  std::string error;
  // The source sits in sweeps/ (tools/fuzz.sh runs from the repository's root), so that the
  // committed specs' "../scenarios/..." resolve.
  if (!parse_sweep_spec(text, "sweeps/fuzz.toml", spec, error, kMaxPoints)) {
    require(one_line(error));
    return;
  }
  require(spec.points >= 1 && spec.points <= kMaxPoints && !spec.families.empty());
  require(spec.text == text);
  const SweepColumns columns = sweep_columns(spec);
  require(columns.index_of("id") == 0 && columns.index_of("status") > 0 &&
          columns.index_of("failure") > 0 && columns.index_of("label") > 0);
  require(sweep_hash(spec, columns).size() == 16);
  long checked = -1, total = -1;
  const std::string refused = check_points(spec, [&](long c, long t) {
    checked = c;
    total = t;
  });
  if (!refused.empty()) require(one_line(refused));
  require(!refused.empty() || (checked == total && total >= 1));
  for (const long id : {0L, spec.points / 2, spec.points - 1}) {
    const SweepPoint point = sweep_point(spec, id);
    require(point.id == id && point.axis_values.size() == spec.axes.size());
    require(point.family >= 0 && point.family < static_cast<int>(spec.families.size()));
    require(point.sample >= 0 && point.sample < spec.samples_per_design());
    require(point.factors.size() == (spec.montecarlo ? spec.montecarlo->parameters.size() : 0));
    if (refused.empty() && !spec.montecarlo) require(validate(point.scenario).empty());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  if (input.size() >= 16 && std::memcmp(input.data(), "SQLite format 3", 16) == 0) {
    store(input);
  } else {
    spec(input);
  }
  return 0;
}
