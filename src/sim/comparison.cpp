#include "comparison.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <variant>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "metric_table.hpp"
#include "table_text.hpp"
#include "writers.hpp"

namespace enmpc::sim {
namespace {

// A null metric (a time that never came, a window that held no period, a quantity the
// converter lacks) is "never" (the time) or "–" in Markdown and an empty CSV field
// (docs/metrics.md).
std::string markdown_figure(const MetricRow& row, const Metrics& m) {
  if (is_null(row, m)) return is_never(row, m) ? "never" : "–";
  return std::visit(
      [&](auto x) -> std::string {
        if constexpr (std::is_same_v<decltype(x), double>) {
          return fmt::format("{:.{}f}", x, row.markdown_decimals);
        } else {
          return fmt::format("{}", x);
        }
      },
      metric_value(row, m));
}

std::string csv_figure(const MetricRow& row, const Metrics& m) {
  if (is_null(row, m)) return "";
  return std::visit(
      [&](auto x) -> std::string {
        if constexpr (std::is_same_v<decltype(x), double>) {
          return fmt::format("{:.9g}", x);
        } else {
          return fmt::format("{}", x);
        }
      },
      metric_value(row, m));
}

// The runs' one machine, or "" if they differ (then a heading lists each unit and each label
// names its machine).
std::string shared_machine(const std::vector<ComparisonRow>& rows) {
  if (rows.empty()) return "lim";
  for (const ComparisonRow& r : rows)
    if (r.metrics.machine != rows.front().metrics.machine) return {};
  return rows.front().metrics.machine;
}

std::string heading_of(const MetricRow& row, const std::string& machine,
                       const std::vector<ComparisonRow>& rows) {
  if (!machine.empty() || row.machine_unit == MachineUnit::kNone)
    return metric_heading(row, machine.empty() ? "lim" : machine);
  std::vector<std::string> units;
  for (const ComparisonRow& r : rows) {
    const std::string unit = metric_unit(row, r.metrics.machine);
    if (std::find(units.begin(), units.end(), unit) == units.end()) units.push_back(unit);
  }
  return fmt::format("{} [{}]", row.markdown_heading, fmt::join(units, " or "));
}

// What comparison.md says beside a label: why the run's figures are not a tracking result.
std::string tracking_note(const Metrics& m) {
  if (const MetricRow* row = find_metric("tracking"); row && is_null(*row, m))
    return " (tracking n/a: empty evaluation window)";
  return m.tracking ? "" : " (did not track)";
}

}  // namespace

std::string comparison_markdown(const ScenarioFile& file, const std::vector<ComparisonRow>& rows) {
  // Labels and the title are the user's: escaped for Markdown (table_text.hpp).
  std::string text =
      fmt::format("# {}\n\n", markdown_cell(file.title.empty() ? file.name : file.title));
  std::string heading = "| controller |", rule = "|---|";
  int columns = 0;
  const std::string machine = shared_machine(rows);
  for (const MetricRow& row : metric_table())
    if (!row.markdown_heading.empty()) {
      heading += fmt::format(" {} |", heading_of(row, machine, rows));
      rule += "---|";
      ++columns;
    }
  text += heading + "\n" + rule + "\n";
  for (const ComparisonRow& r : rows) {
    const Metrics& m = r.metrics;
    if (r.failed) {
      text += fmt::format("| {} | failed |", markdown_cell(r.label));
      for (int c = 1; c < columns; ++c) text += " |";
      text += "\n";
      continue;
    }
    std::string label = markdown_cell(r.label) + tracking_note(m);
    if (machine.empty()) label += fmt::format(" ({})", markdown_cell(m.machine));
    text += fmt::format("| {} |", label);
    for (const MetricRow& row : metric_table())
      if (!row.markdown_heading.empty()) text += fmt::format(" {} |", markdown_figure(row, m));
    text += "\n";
  }
  return text;
}

std::string comparison_csv(const std::vector<ComparisonRow>& rows) {
  std::string text = "controller,status";
  for (const MetricRow& row : metric_table())
    if (row.in_comparison) text += fmt::format(",{}", row.key);
  text += "\n";
  for (const ComparisonRow& r : rows) {
    text += fmt::format("{},{}", csv_text(r.label), r.failed ? "failed" : "ok");
    for (const MetricRow& row : metric_table())
      if (row.in_comparison) text += fmt::format(",{}", csv_figure(row, r.metrics));
    text += "\n";
  }
  return text;
}

std::string write_comparison(const std::filesystem::path& dir, const ScenarioFile& file,
                             const std::vector<ComparisonRow>& rows) {
  if (std::string e = write_file_atomically(dir / "comparison.md", comparison_markdown(file, rows));
      !e.empty())
    return e;
  return write_file_atomically(dir / "comparison.csv", comparison_csv(rows));
}

}  // namespace enmpc::sim
