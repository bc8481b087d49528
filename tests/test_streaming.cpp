// Streaming: the simulation hands rows to sinks as they come and accumulates its metrics online.
// Run in this process through the library's sinks, the default run and every paper scenario
// (less the LMPC runs) give the summaries and traces `enmpc run` gave when tests/data/golden.json
// was generated (tests/test_golden.cpp; regenerate with bash tools/update_goldens.sh); a
// thinned trace is the rows of the full one; the duration histogram's quantiles are exact.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sim/duration_histogram.hpp"
#include "sim/metrics.hpp"
#include "sim/scenario_file.hpp"
#include "sim/simulation.hpp"
#include "sim/trace_writers.hpp"
#include "sim/writers.hpp"

namespace enmpc::sim {
namespace {

namespace fs = std::filesystem;

std::string fnv1a64(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return fmt::format("{:016x}", h);
}

nlohmann::json golden_runs() {
  std::ifstream in(fs::path(ENMPC_SOURCE_DIR) / "tests/data/golden.json");
  return nlohmann::json::parse(in).at("runs");
}

void expect_as_command_line(const nlohmann::json& expected, const Scenario& run) {
  TraceCsvWriter trace;
  SwitchingCsvWriter switching(1e-3);
  TraceTee tee({&trace, &switching});
  const SimulationResult result = simulate(run, &tee);
  const nlohmann::json summary = summary_json(run, result, compute_metrics(run, result));
  for (const auto& [key, value] : expected.at("summary").items()) {
    ASSERT_TRUE(summary.contains(key)) << run.label << ": " << key;
    EXPECT_EQ(summary[key].dump(), value.dump()) << run.label << ": " << key;
  }
  const std::string trace_text = trace.text(), switching_text = switching.text();
  EXPECT_EQ(trace_text.size(), expected["trace.csv"]["bytes"].get<std::size_t>()) << run.label;
  EXPECT_EQ(fnv1a64(trace_text), expected["trace.csv"]["fnv1a64"]) << run.label;
  EXPECT_EQ(switching_text.size(), expected["switching.csv"]["bytes"].get<std::size_t>());
  EXPECT_EQ(fnv1a64(switching_text), expected["switching.csv"]["fnv1a64"]) << run.label;
}

TEST(Streaming, DefaultRunGivesTheSummaryAndTraceOfTheCommandLine) {
  Scenario s;
  s.name = "run";  // as `enmpc run` names the default experiment
  expect_as_command_line(golden_runs().at("run"), s);
}

TEST(Streaming, EveryPaperScenarioGivesTheSummariesAndTracesOfTheCommandLine) {
  const nlohmann::json expected = golden_runs();
  for (const auto& entry : fs::directory_iterator(fs::path(ENMPC_SOURCE_DIR) / "scenarios")) {
    if (entry.path().extension() != ".toml") continue;
    ScenarioFile file;
    std::string error;
    ASSERT_TRUE(load_scenario_file(entry.path(), file, error)) << error;
    for (const Scenario& run : file.runs) {
      if (run.controller.type == "lmpc") continue;  // pinned through the command line only
      const std::string key = entry.path().stem().string() + "/" + folder_name(run.label);
      ASSERT_TRUE(expected.contains(key)) << key;
      expect_as_command_line(expected[key], run);
    }
  }
}

TEST(Streaming, TraceEveryKeepsEveryNthStep) {
  Scenario s;
  s.duration = 0.01;  // 100 steps
  TraceRecorder all;
  TraceCsvWriter every7(7);
  TraceTee tee({&all, &every7});
  simulate(s, &tee);
  ASSERT_EQ(all.rows.size(), 100u);
  std::vector<TraceRow> kept;
  for (std::size_t k = 0; k < all.rows.size(); k += 7) kept.push_back(all.rows[k]);
  const std::string text = every7.text();
  EXPECT_EQ(text, trace_csv(kept));
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 15);
}

TEST(Streaming, HistogramQuantilesAreExactBelow2048NsAndWithinATenthOfAPercentAbove) {
  DurationHistogram h;
  std::vector<std::int64_t> values;
  std::uint64_t x = 12345;
  for (int i = 0; i < 100000; ++i) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;  // an LCG: reproducible
    const auto v = static_cast<std::int64_t>((x >> 33) % 5'000'000);
    values.push_back(i % 2 ? v : v % 2048);
    h.add(values.back());
  }
  std::sort(values.begin(), values.end());
  for (double q : {0.01, 0.25, 0.5, 0.9, 0.99, 1.0}) {
    const auto exact = static_cast<double>(
        values[static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())) - 1)]);
    EXPECT_LE(h.quantile(q), exact) << q;
    EXPECT_GE(h.quantile(q), exact * (1 - 1.0 / 1024)) << q;
    if (exact < 2048) {
      EXPECT_EQ(h.quantile(q), exact) << q;
    }
  }
  EXPECT_EQ(h.max(), static_cast<double>(values.back()));
}

}  // namespace
}  // namespace enmpc::sim
