// Determinism: two runs of every scenario of scenarios/ (shortened) give
// byte-identical trace.csv and summary.json, but for the wall-time field controller_ns.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/metrics.hpp"
#include "sim/scenario_file.hpp"
#include "sim/simulation.hpp"
#include "sim/writers.hpp"

namespace enmpc::sim {
namespace {

struct Outputs {
  std::string trace, switching, summary;
};

Outputs run_once(const Scenario& s) {
  TraceRecorder rows;
  const SimulationResult r = simulate(s, &rows);
  const Metrics m = compute_metrics(s, r);
  nlohmann::json summary = summary_json(s, r, m);
  EXPECT_TRUE(summary.contains("controller_ns"));
  summary.erase("controller_ns");  // wall time: the one field allowed to differ
  return {trace_csv(rows.rows), switching_csv(rows.rows, 1e-3), summary.dump(2)};
}

TEST(Determinism, EveryScenarioTwiceGivesIdenticalOutputs) {
  int scenarios = 0, runs = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(ENMPC_SOURCE_DIR) / "scenarios")) {
    if (entry.path().extension() != ".toml") continue;
    ScenarioFile file;
    std::string error;
    ASSERT_TRUE(load_scenario_file(entry.path(), file, error)) << error;
    ++scenarios;
    for (Scenario s : file.runs) {
      s.duration = 0.03;
      ASSERT_EQ(validate(s), "") << entry.path();
      const Outputs first = run_once(s), second = run_once(s);
      EXPECT_GT(first.trace.size(), 1000u);
      EXPECT_EQ(first.trace, second.trace) << entry.path() << " " << s.label;
      EXPECT_EQ(first.switching, second.switching) << entry.path() << " " << s.label;
      EXPECT_EQ(first.summary, second.summary) << entry.path() << " " << s.label;
      ++runs;
    }
  }
  EXPECT_GE(scenarios, 6);
  EXPECT_GE(runs, 10);
}

// The comparison can fail: a reference 1 mm/s higher changes trace and summary.
TEST(Determinism, ADifferentScenarioGivesDifferentOutputs) {
  Scenario a;
  a.duration = 0.03;
  Scenario b = a;
  b.reference = ramp_then_hold(2.001, 0.2);
  const Outputs x = run_once(a), y = run_once(b);
  EXPECT_NE(x.trace, y.trace);
  EXPECT_NE(x.summary, y.summary);
}

}  // namespace
}  // namespace enmpc::sim
