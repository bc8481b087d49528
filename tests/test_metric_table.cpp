// The metric table (src/sim/metric_table.cpp) against docs/metrics.md and the outputs that
// follow it: a default run's summary.json, the comparison tables, the sweep store's columns.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sim/comparison.hpp"
#include "sim/metric_table.hpp"
#include "sim/metrics.hpp"
#include "sim/simulation.hpp"
#include "sim/sweep_record.hpp"
#include "sim/sweep_spec.hpp"
#include "sim/writers.hpp"

namespace enmpc::sim {
namespace {

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool is_flag(const MetricRow& row) {
  return std::holds_alternative<bool Metrics::*>(row.field);
}

// The metric keys of a summary.json: what is neither a setting nor the status nor a timing.
std::set<std::string> summary_metric_keys(const nlohmann::json& summary) {
  const nlohmann::json settings = scenario_json(Scenario{});
  std::set<std::string> keys;
  for (auto it = summary.begin(); it != summary.end(); ++it)
    if (!settings.contains(it.key()) && it.key() != "status" && it.key() != "failure" &&
        it.key() != "controller_ns" && it.key() != "null_reasons" && it.key() != "tracking_reason")
      keys.insert(it.key());
  return keys;
}

TEST(MetricTable, RowsAreWellFormed) {
  std::set<std::string_view> keys;
  for (const MetricRow& row : metric_table()) {
    SCOPED_TRACE(std::string(row.key));
    EXPECT_TRUE(keys.insert(row.key).second) << "key twice";
    EXPECT_FALSE(row.help.empty());
    EXPECT_EQ(row.help.find('\n'), std::string_view::npos) << "help is one line";
    EXPECT_EQ(find_metric(row.key), &row);
    if (is_flag(row)) {
      EXPECT_TRUE(row.unit.empty());
      EXPECT_FALSE(row.lower_is_better);
      EXPECT_TRUE(row.markdown_heading.empty());
    } else {
      EXPECT_FALSE(row.unit.empty()) << "every quantity has a unit";
    }
    // A real number is null as NaN, a yes/no when null_reasons names it; a count never is.
    if (row.may_be_null) {
      EXPECT_FALSE(std::holds_alternative<long Metrics::*>(row.field));
    }
    // A unit that follows the machine has the LIM's beside it.
    if (row.machine_unit != MachineUnit::kNone) {
      EXPECT_EQ(row.unit, row.machine_unit == MachineUnit::kSpeed ? "m/s" : "m");
    }
    if (!row.markdown_heading.empty()) {
      EXPECT_TRUE(row.in_comparison);
    }
    if (row.montecarlo_histogram) {
      EXPECT_GT(row.montecarlo_rank, 0);
    }
  }
  EXPECT_EQ(find_metric("no_such_metric"), nullptr);
  EXPECT_EQ(metric_label("rms_speed_error"), "rms_speed_error [m/s]");
  EXPECT_EQ(metric_label("no_such_metric"), "no_such_metric");
  EXPECT_EQ(metric_label("max_reverse_excursion", "induction"), "max_reverse_excursion [rad]");
}

TEST(MetricTable, EveryKeyIsDocumented) {
  const std::string doc = slurp(std::filesystem::path(ENMPC_SOURCE_DIR) / "docs/metrics.md");
  ASSERT_FALSE(doc.empty());
  for (const MetricRow& row : metric_table())
    EXPECT_NE(doc.find(fmt::format("`{}`", row.key)), std::string::npos)
        << row.key << " is not in docs/metrics.md";
}

// A default run's summary.json holds every row and no metric beside the table.
TEST(MetricTable, SummaryJsonIsTheTable) {
  Scenario run;
  const SimulationResult result = simulate(run);
  // As written to summary.json (a NaN becomes null there).
  const nlohmann::json summary =
      nlohmann::json::parse(summary_json(run, result, compute_metrics(run, result)).dump(2));
  ASSERT_EQ(summary["status"], "ok");
  std::set<std::string> rows;
  for (const MetricRow& row : metric_table()) {
    const std::string key(row.key);
    rows.insert(key);
    ASSERT_TRUE(summary.contains(key)) << key;
    const nlohmann::json& v = summary[key];
    switch (row.field.index()) {
      case 0:
        EXPECT_TRUE(v.is_number_float() || (row.may_be_null && v.is_null())) << key;
        break;
      case 1:
        EXPECT_TRUE(v.is_number_integer()) << key;
        break;
      default:
        EXPECT_TRUE(v.is_boolean()) << key;
    }
  }
  EXPECT_EQ(summary_metric_keys(summary), rows);
  // The default run tracks and settles: none of its metrics is null but the neutral point's
  // (the two-level inverter has none) and the losses while the models report no energy flows.
  // Every null metric has its reason in null_reasons, and only those.
  const nlohmann::json& reasons = summary["null_reasons"];
  for (const MetricRow& row : metric_table()) {
    const std::string key(row.key);
    const bool null = summary[key].is_null();
    EXPECT_EQ(reasons.contains(key), null) << key;
    const bool no_ledger =
        null && reasons[key].get<std::string>().find("energy ledger is empty") != std::string::npos;
    EXPECT_EQ(null, row.key == "max_neutral_point_voltage" || no_ledger)
        << key << ": " << (null ? reasons[key].dump() : "");
  }
  EXPECT_EQ(reasons.size(), static_cast<std::size_t>(std::count_if(
                                summary.begin(), summary.end(),
                                [](const nlohmann::json& v) { return v.is_null(); })));
}

TEST(MetricTable, ComparisonColumnsFollowTheTable) {
  std::string header = "controller,status";
  int markdown_columns = 0;
  for (const MetricRow& row : metric_table()) {
    if (row.in_comparison) {
      header += ',';
      header += row.key;
    }
    if (!row.markdown_heading.empty()) ++markdown_columns;
  }
  const std::vector<ComparisonRow> rows = {{"A", Metrics{}, false}, {"B", Metrics{}, true}};
  const std::string csv = comparison_csv(rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), header);
  ScenarioFile file;
  file.name = "t";
  const std::string md = comparison_markdown(file, rows);
  std::istringstream lines(md);
  std::string line;
  std::vector<std::string> table;
  while (std::getline(lines, line))
    if (line.starts_with("|")) table.push_back(line);
  ASSERT_EQ(table.size(), 4u);  // heading, rule, two runs
  for (const std::string& l : table)
    EXPECT_EQ(std::count(l.begin(), l.end(), '|'), markdown_columns + 2) << l;
}

// The store's metric columns are summary.json's numbers, in its (sorted) order.
TEST(MetricTable, SweepColumnsAreSummaryNumbers) {
  SweepSpec spec;
  std::string error;
  ASSERT_TRUE(parse_sweep_spec("[base]\nduration = 0.01\n[[base.controller]]\ntype = \"enmpc\"\n",
                               "spec.toml", spec, error))
      << error;
  std::vector<std::string> metric_columns;
  for (const SweepColumn& c : sweep_columns(spec).columns)
    if (c.role == ColumnRole::kMetric) metric_columns.push_back(c.name);
  std::vector<std::string> numbers;
  const nlohmann::json summary = summary_json(Scenario{}, SimulationResult{}, Metrics{});
  for (const std::string& key : summary_metric_keys(summary))
    if (!summary[key].is_boolean()) numbers.push_back(key);  // a std::set: sorted
  EXPECT_EQ(metric_columns, numbers);
}

}  // namespace
}  // namespace enmpc::sim
