#pragma once
// The metric table: one row per figure of merit of a run (docs/metrics.md). summary.json, the
// comparison tables, the sweep store's columns, enmpc pareto's axes and Python's result iterate
// it; a new metric is a field of Metrics, its computation in metrics.cpp and one row here.

#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "metrics.hpp"

namespace enmpc::sim {

// Where a metric is read in Metrics: a real number, a count or a yes/no.
using MetricField = std::variant<double Metrics::*, long Metrics::*, bool Metrics::*>;
using MetricValue = std::variant<double, long, bool>;

// A unit that follows the run's machine (MachineEntry::speed_unit, position_unit).
enum class MachineUnit { kNone, kSpeed, kPosition };

struct MetricRow {
  std::string_view key{};  // in summary.json, comparison.csv, the sweep store and pareto's --x
  // "m/s", "1/s", "periods"; empty for a yes/no. For a unit that follows the machine
  // (machine_unit, resolved by metric_unit()) the LIM's.
  std::string_view unit{};
  MachineUnit machine_unit = MachineUnit::kNone;
  std::string_view help{};  // one line
  MetricField field{};
  // NaN is a time that never came, an empty window or a quantity the converter lacks: null
  // in summary.json, "never" (a time that never came) or "–" in comparison.md and empty in CSV
  // ("Never", "Empty window"). A yes/no is null when Metrics::null_reasons names it.
  bool may_be_null = false;
  // Why it is null when Metrics::null_reasons does not say (summary.json's null_reasons).
  std::string_view null_reason{};
  bool in_comparison = false;           // a column of comparison.csv, in table order
  std::string_view markdown_heading{};  // its column in comparison.md; empty: not there
  int markdown_decimals = 0;            // of a real number in comparison.md
  bool lower_is_better = false;         // a figure to minimise: an axis of enmpc pareto
  int montecarlo_rank = 0;              // place in pareto's Monte-Carlo summary; 0: not there
  bool montecarlo_histogram = false;    // a panel of montecarlo.png
};

// Every metric, in the order of comparison.csv's columns first.
std::span<const MetricRow> metric_table();

// The row of `key`, or nullptr.
const MetricRow* find_metric(std::string_view key);

MetricValue metric_value(const MetricRow& row, const Metrics& metrics);

// Why `row` is null in `metrics` ("" when it is not): Metrics::null_reasons, else the row's.
std::string null_reason(const MetricRow& row, const Metrics& metrics);

// Whether `row` is null in `metrics` (NaN, or a yes/no named in null_reasons).
bool is_null(const MetricRow& row, const Metrics& metrics);

// A null time that never came (settling, recovery: the row's own reason applies), not an
// empty window: printed "never".
bool is_never(const MetricRow& row, const Metrics& metrics);

// The row's unit on the machine `machine_type` ("rad/s" for a rotary machine's speed).
std::string metric_unit(const MetricRow& row, std::string_view machine_type);

// Its column heading in comparison.md on that machine ("rms error [rad/s]").
std::string metric_heading(const MetricRow& row, std::string_view machine_type);

// `key [unit]`, or the key alone when it has no unit or no row (an axis label); the unit of
// `machine_type` (the LIM's by default).
std::string metric_label(std::string_view key, std::string_view machine_type = "lim");

}  // namespace enmpc::sim
