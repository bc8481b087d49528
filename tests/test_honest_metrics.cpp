// Metrics that never look perfect when they are not (docs/metrics.md "Tracking verdict",
// "Empty window", "Never"), and units and limits that follow the machine in summary.json and
// the comparison tables: runs through the library, judged against what their settings imply.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/comparison.hpp"
#include "sim/metric_table.hpp"
#include "sim/metrics.hpp"
#include "sim/overrides.hpp"
#include "sim/plugin_registry.hpp"
#include "sim/simulation.hpp"
#include "sim/writers.hpp"

namespace enmpc::sim {
namespace {

using nlohmann::json;

Scenario on_machine(const std::string& type) {
  Scenario s;
  select_machine(s, type);
  return s;
}

// `key=value` settings applied as `--set` applies them.
Scenario with(Scenario s, const std::vector<std::pair<std::string, std::string>>& settings) {
  std::vector<Scenario> runs = {s};
  for (const auto& [key, value] : settings) {
    const std::string error = apply_setting_text(runs, key, value, "--set " + key);
    EXPECT_EQ(error, "") << key;
  }
  return runs[0];
}

struct Outcome {
  Metrics metrics;
  json summary;
};

Outcome run(const Scenario& s) {
  const SimulationResult result = simulate(s);
  EXPECT_FALSE(result.failed) << result.failure;
  Outcome r{compute_metrics(s, result), {}};
  r.summary = json::parse(summary_json(s, result, r.metrics).dump());
  return r;
}

// The field of column `key` in the first row of a comparison.csv (no quoted fields there).
std::string csv_field_of(const std::string& csv, const std::string& key) {
  const auto split = [](const std::string& line) {
    std::vector<std::string> fields;
    std::size_t from = 0;
    for (std::size_t comma; (comma = line.find(',', from)) != std::string::npos; from = comma + 1)
      fields.push_back(line.substr(from, comma - from));
    fields.push_back(line.substr(from));
    return fields;
  };
  const std::size_t end = csv.find('\n');
  const std::vector<std::string> head = split(csv.substr(0, end));
  const std::vector<std::string> row =
      split(csv.substr(end + 1, csv.find('\n', end + 1) - end - 1));
  for (std::size_t i = 0; i < head.size() && i < row.size(); ++i)
    if (head[i] == key) return row[i];
  return "(no column " + key + ")";
}

// The figures of the evaluation window and of the load step.
const char* const kWindowKeys[] = {
    "rms_speed_error",       "max_speed_error", "ripple_rms", "rms_speed_error_continuous",
    "ripple_rms_continuous", "rms_current",     "tracking"};
const char* const kLoadKeys[] = {"load_dip", "load_dip_continuous", "load_recovery_time",
                                 "settling_time_load"};

// The induction machine's ramp ends at 0.5 s and its load steps at 0.7 s: a 0.3 s run has
// neither window, and no figure of them may read 0 (a perfect result).
TEST(HonestMetrics, AnEmptyEvaluationWindowIsNullWithItsReasonNeverZero) {
  Scenario s = on_machine("induction");
  s.duration = 0.3;
  const Outcome r = run(s);
  for (const char* key : kWindowKeys) {
    SCOPED_TRACE(key);
    EXPECT_TRUE(r.summary[key].is_null()) << r.summary[key];
    ASSERT_TRUE(r.summary["null_reasons"].contains(key));
    EXPECT_NE(r.summary["null_reasons"][key].get<std::string>().find("evaluation window is empty"),
              std::string::npos);
  }
  for (const char* key : kLoadKeys) {
    SCOPED_TRACE(key);
    EXPECT_TRUE(r.summary[key].is_null()) << r.summary[key];
    EXPECT_NE(r.summary["null_reasons"][key].get<std::string>().find("before the load step"),
              std::string::npos);
  }
  EXPECT_FALSE(r.metrics.tracking) << "not shown to track";
  // An empty window is no "never": comparison.md has "–" there, no "never" for the load.
  const std::string md = comparison_markdown(ScenarioFile{}, {{"short", r.metrics, false}});
  EXPECT_NE(md.find("tracking n/a"), std::string::npos) << md;
  const std::string csv = comparison_csv({{"short", r.metrics, false}});
  EXPECT_EQ(csv_field_of(csv, "rms_speed_error"), "") << csv;
  EXPECT_EQ(csv_field_of(csv, "max_speed_error"), "") << csv;
  EXPECT_EQ(csv_field_of(csv, "tracking"), "") << csv;

  // The same machine over its whole experiment: every one of them is a number.
  const Outcome whole = run(on_machine("induction"));
  for (const char* key : kWindowKeys) EXPECT_FALSE(whole.summary[key].is_null()) << key;
  for (const char* key : kLoadKeys) EXPECT_FALSE(whole.summary[key].is_null()) << key;
  EXPECT_EQ(whole.summary["tracking"], true);
}

// 1500 typed as rpm but read as rad/s: the drive reaches nothing like it (about 1460 rad/s of
// error), and the inverter switched all along.
TEST(HonestMetrics, AReferenceTheDriveDoesNotReachIsNotTracking) {
  const Outcome r = run(with(on_machine("induction"), {{"reference.speed", "1500"}}));
  EXPECT_GT(r.metrics.transitions_per_s, 0);
  EXPECT_FALSE(r.metrics.inverter_idle);
  EXPECT_GT(r.metrics.rms_speed_error, 1000);
  EXPECT_EQ(r.summary["tracking"], false);
  EXPECT_NE(r.summary["tracking_reason"].get<std::string>().find("tracking band"),
            std::string::npos);
  EXPECT_NE(r.summary["tracking_reason"].get<std::string>().find("rad/s"), std::string::npos);
  EXPECT_DOUBLE_EQ(r.summary["analysis"]["tracking_band"], 300.0);  // 20 % of 1500 rad/s
}

// The band is a setting: the default run's largest error after the ramp is 0.0178 m/s, within
// the default 0.4 m/s (20 % of 2 m/s) and outside a 0.01 m/s band given with --set.
TEST(HonestMetrics, TheTrackingBandIsASetting) {
  const Outcome wide = run(Scenario{});
  EXPECT_DOUBLE_EQ(wide.metrics.tracking_band, 0.4);
  EXPECT_EQ(wide.summary["tracking"], true);
  EXPECT_FALSE(wide.summary.contains("tracking_reason"));
  const Outcome narrow = run(with(Scenario{}, {{"analysis.tracking_band", "0.01"}}));
  EXPECT_GT(narrow.metrics.max_speed_error, 0.01);
  EXPECT_EQ(narrow.summary["tracking"], false);
  EXPECT_DOUBLE_EQ(narrow.summary["analysis"]["tracking_band"], 0.01);
}

// P_j = 1e5 keeps ENMPC at the zero vectors while the 350 N load pushes the mover back to
// about -8 m/s; its error after the ramp is small, so only the reverse travel tells.
TEST(HonestMetrics, AMoverThatRollsBackDoesNotTrack) {
  const Outcome r = run(with(Scenario{}, {{"controller.pj", "100000"}}));
  EXPECT_LT(r.metrics.rms_speed_error, 0.01);
  EXPECT_LT(r.metrics.min_speed, -2.0);
  EXPECT_GT(r.metrics.max_reverse_excursion, 0.02);
  EXPECT_EQ(r.summary["tracking"], false);
  EXPECT_NE(r.summary["tracking_reason"].get<std::string>().find("backwards"), std::string::npos);
  const std::string md = comparison_markdown(ScenarioFile{}, {{"Pj 1e5", r.metrics, false}});
  EXPECT_NE(md.find("Pj 1e5 (did not track)"), std::string::npos) << md;
  EXPECT_NE(md.find("min speed [m/s]"), std::string::npos) << md;
  EXPECT_NE(md.find("reverse travel [m]"), std::string::npos) << md;
  // A limit of 1 m lets the same run track.
  const Outcome allowed =
      run(with(Scenario{}, {{"controller.pj", "100000"}, {"analysis.reverse_travel_max", "1"}}));
  EXPECT_EQ(allowed.summary["tracking"], true);
}

// A time that never came is null in summary.json and "never" in comparison.md, an empty CSV
// field; a number is printed as one.
TEST(HonestMetrics, NeverIsNullAndPrintsNever) {
  Metrics never;
  never.settling_time_start = kNever;
  never.settling_time_load = 0.0123;
  const std::string md = comparison_markdown(ScenarioFile{}, {{"A", never, false}});
  EXPECT_NE(md.find("| never | 0.0123 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("-1"), std::string::npos) << md;
  const std::string csv = comparison_csv({{"A", never, false}});
  EXPECT_NE(csv.find(",,0.0123,"), std::string::npos) << csv;
  // The PMSM's ENMPC holds an offset (docs/machines.md) larger than a 3 mrad/s settling band:
  // it never settles there.
  const Outcome r = run(with(on_machine("pmsm"), {{"metrics.settle_band", "0.003"}}));
  EXPECT_TRUE(r.summary["settling_time_start"].is_null());
  EXPECT_NE(r.summary["null_reasons"]["settling_time_start"].get<std::string>().find("never"),
            std::string::npos);
}

// Units and limits follow the machine: a PMSM comparison is in rad/s and rad, its flux has no
// limit in summary.json; the LIM keeps m/s, m and its 0.45 Wb.
TEST(HonestMetrics, UnitsAndLimitsFollowTheMachine) {
  Scenario pmsm = on_machine("pmsm");
  pmsm.duration = 0.25;
  const Outcome p = run(pmsm);
  EXPECT_TRUE(p.summary["limits"]["flux_max"].is_null());
  EXPECT_EQ(p.summary["limits"]["current_max"], 300.0);
  const std::string md = comparison_markdown(ScenarioFile{}, {{"ENMPC", p.metrics, false}});
  const std::string heading = md.substr(
      md.find("| controller"), md.find('\n', md.find("| controller")) - md.find("| controller"));
  EXPECT_NE(heading.find("rms error [rad/s]"), std::string::npos) << heading;
  EXPECT_NE(heading.find("reverse travel [rad]"), std::string::npos) << heading;
  EXPECT_EQ(heading.find("m/s"), std::string::npos) << heading;
  EXPECT_EQ(metric_label("rms_speed_error", "pmsm"), "rms_speed_error [rad/s]");

  Scenario lim;
  lim.duration = 0.25;
  const Outcome l = run(lim);
  EXPECT_EQ(l.summary["limits"]["flux_max"], 0.45);
  const std::string lim_md = comparison_markdown(ScenarioFile{}, {{"ENMPC", l.metrics, false}});
  EXPECT_NE(lim_md.find("rms error [m/s]"), std::string::npos);
  EXPECT_EQ(lim_md.find("rad"), std::string::npos);
  // Both in one table: each heading names both units.
  const std::string both =
      comparison_markdown(ScenarioFile{}, {{"LIM", l.metrics, false}, {"PMSM", p.metrics, false}});
  EXPECT_NE(both.find("rms error [m/s or rad/s]"), std::string::npos) << both;
  EXPECT_NE(both.find("PMSM (pmsm)"), std::string::npos) << both;
}

}  // namespace
}  // namespace enmpc::sim
