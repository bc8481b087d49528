#include "run_writer.hpp"

#include <optional>
#include <system_error>
#include <vector>

#include "mat_writer.hpp"
#include "plugin_registry.hpp"
#include "trace_writers.hpp"
#include "writers.hpp"

namespace enmpc::sim {

RunRecord simulate_into(const Scenario& run, const std::filesystem::path& dir,
                        const TraceOptions& trace, TraceSink* observer) {
  namespace fs = std::filesystem;
  const fs::path trace_path = dir / "trace.csv", switching_path = dir / "switching.csv";
  const fs::path mat_path = dir / "results.mat";
  const bool mat = trace.format == TraceOptions::Format::kMat;
  std::error_code ignored;
  fs::remove(trace_path, ignored);
  fs::remove(switching_path, ignored);
  fs::remove(mat_path, ignored);
  std::optional<ColumnTraceSink> mat_trace;
  RunRecord record;
  try {
    std::optional<TraceCsvWriter> trace_csv;
    std::optional<SwitchingCsvWriter> switching_csv;
    std::vector<TraceSink*> sinks;
    if (trace.enabled && mat) {
      mat_trace.emplace(trace.every, has_neutral_point(run));
      switching_csv.emplace(switching_path, 1e-3);
      sinks = {&*mat_trace, &*switching_csv};
    } else if (trace.enabled) {
      trace_csv.emplace(trace_path, trace.every, has_neutral_point(run));
      switching_csv.emplace(switching_path, 1e-3);
      sinks = {&*trace_csv, &*switching_csv};
    }
    if (observer) sinks.push_back(observer);
    TraceTee tee(sinks);
    record.result = simulate(run, sinks.empty() ? nullptr : &tee);
    if (trace_csv) {
      trace_csv->close();
      record.digests["trace.csv"] = trace_csv->digest();
    }
    if (switching_csv) {
      switching_csv->close();
      record.digests["switching.csv"] = switching_csv->digest();
    }
  } catch (const OutputError& e) {
    record.error = e.what();
    return record;
  }
  record.metrics = compute_metrics(run, record.result);
  if (record.result.failed) {
    record.digests.clear();
    fs::remove(trace_path, ignored);
    fs::remove(switching_path, ignored);
  }
  record.error = write_summary(dir, run, record.result, record.metrics);
  if (record.error.empty() && mat_trace && !record.result.failed)
    record.error =
        write_mat(mat_path, *mat_trace, summary_json(run, record.result, record.metrics));
  return record;
}

}  // namespace enmpc::sim
