#include "comparison.hpp"

#include <cmath>
#include <type_traits>
#include <variant>

#include <fmt/format.h>

#include "metric_table.hpp"
#include "table_text.hpp"
#include "writers.hpp"

namespace enmpc::sim {
namespace {

// A metric that may be null (a continuous-time figure whose window held no period, a time that
// never came: NaN) is "–" in Markdown and an empty CSV field (docs/metrics.md).
bool missing(const MetricRow& row, double x) {
  return row.may_be_null && !std::isfinite(x);
}

std::string markdown_figure(const MetricRow& row, const Metrics& m) {
  return std::visit(
      [&](auto x) -> std::string {
        if constexpr (std::is_same_v<decltype(x), double>) {
          return missing(row, x) ? "–" : fmt::format("{:.{}f}", x, row.markdown_decimals);
        } else {
          return fmt::format("{}", x);
        }
      },
      metric_value(row, m));
}

std::string csv_figure(const MetricRow& row, const Metrics& m) {
  return std::visit(
      [&](auto x) -> std::string {
        if constexpr (std::is_same_v<decltype(x), double>) {
          return missing(row, x) ? "" : fmt::format("{:.9g}", x);
        } else {
          return fmt::format("{}", x);
        }
      },
      metric_value(row, m));
}

}  // namespace

std::string comparison_markdown(const ScenarioFile& file, const std::vector<ComparisonRow>& rows) {
  // Labels and the title are the user's: escaped for Markdown (table_text.hpp).
  std::string text =
      fmt::format("# {}\n\n", markdown_cell(file.title.empty() ? file.name : file.title));
  std::string heading = "| controller |", rule = "|---|";
  int columns = 0;
  for (const MetricRow& row : metric_table())
    if (!row.markdown_heading.empty()) {
      heading += fmt::format(" {} |", row.markdown_heading);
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
    text += fmt::format("| {} |", markdown_cell(r.label) + (m.tracking ? "" : " (did not track)"));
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
