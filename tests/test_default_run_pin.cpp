// Issue 12: the one closed loop (src/sim/closed_loop.hpp) replaced three loops and the machine
// and converter became plug-ins. None of it may change a result. tests/data/default_run_golden.json
// holds what main printed at 5029672, before the refactor:
//  - `enmpc run --quiet`: summary.json without its one wall-time field (controller_ns), and the
//    size, FNV-1a and SHA-256 (for sha256sum) of trace.csv and switching.csv; the summary less
//    the ENMPC keys that left with the plug-ins (the rejected experiments' and the trade-off
//    objective's, which a paper run does not read) and with max_neutral_point_voltage (null);
//  - `enmpc bench --json --no-lmpc --max-nu 3 --repeats 1`: the nodes per decision (the recorded
//    states replayed; timings left out);
//  - `enmpc bench --anytime --json --anytime-nu 2`: every row without its timings.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "sim/file_digest.hpp"

namespace enmpc {
namespace {

namespace fs = std::filesystem;

nlohmann::json golden() {
  return nlohmann::json::parse(
      test::slurp(fs::path(ENMPC_SOURCE_DIR) / "tests/data/default_run_golden.json"));
}

fs::path log(const std::string& name) {
  return fs::temp_directory_path() / fmt::format("enmpc_pin_{}_{}", name, ::getpid());
}

std::string fnv1a64(const std::string& bytes) {
  sim::Fnv1a64 h;
  h.add(bytes.data(), bytes.size());
  return fmt::format("{:016x}", h.value());
}

TEST(DefaultRunPin, RunWritesTheSummaryAndTracesOfBeforeTheRefactor) {
  const fs::path out = fs::temp_directory_path() / fmt::format("enmpc_pin_{}", ::getpid());
  fs::remove_all(out);
  const test::Finished r = test::run_enmpc({"run", "--quiet", "--out", out.string()}, log("run"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json expected = golden();
  nlohmann::json summary = nlohmann::json::parse(test::slurp(out / "summary.json"));
  ASSERT_TRUE(summary.contains("controller_ns"));
  summary.erase("controller_ns");  // wall time: the one field that differs between runs
  // Every key, both ways: a key added or dropped fails as a changed value does.
  EXPECT_EQ(summary.dump(1), expected["summary"].dump(1));
  for (const char* file : {"trace.csv", "switching.csv"}) {
    const std::string text = test::slurp(out / file);
    EXPECT_EQ(text.size(), expected[file]["bytes"].get<std::size_t>()) << file;
    EXPECT_EQ(fnv1a64(text), expected[file]["fnv1a64"].get<std::string>()) << file;
  }
  fs::remove_all(out);
}

TEST(DefaultRunPin, BenchReplaysTheRecordedStatesWithTheSameDecisions) {
  const nlohmann::json expected = golden();
  const test::Finished r = test::run_enmpc(
      {"bench", "--json", "--no-lmpc", "--max-nu", "3", "--repeats", "1"}, log("bench"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json rows = nlohmann::json::parse(r.out).at("rows");
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i]["nodes"].dump(), expected["bench"]["nodes"][i].dump()) << "Nu " << i + 1;
    EXPECT_EQ(rows[i]["exhaustive_nodes"].dump(), expected["bench"]["exhaustive_nodes"][i].dump());
  }
}

TEST(DefaultRunPin, AnytimeBenchRunsTheClosedLoopsOfBefore) {
  const nlohmann::json expected = golden();
  const test::Finished r =
      test::run_enmpc({"bench", "--anytime", "--json", "--anytime-nu", "2"}, log("anytime"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json rows = nlohmann::json::parse(r.out).at("rows");
  ASSERT_EQ(rows.size(), expected["anytime"]["rows"].size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (const auto& [key, value] : expected["anytime"]["rows"][i].items())
      EXPECT_EQ(rows[i].at(key).dump(), value.dump()) << "row " << i << ": " << key;
}

}  // namespace
}  // namespace enmpc
