// The one golden file, tests/data/golden.json: what the built `enmpc` writes for
//  - "runs"/"run": `enmpc run --quiet`, the default run;
//  - "runs"/"<file>/<folder>": every run of `enmpc run --quiet scenarios/<file>.toml`;
//    each with summary.json less its wall-time field (controller_ns), compared key for key
//    both ways, and the size and FNV-1a of trace.csv and switching.csv;
//  - "bench": `enmpc bench --json --no-lmpc --max-nu 3 --repeats 1`, the nodes per decision
//    (the recorded states replayed);
//  - "anytime": `enmpc bench --anytime --json --anytime-nu 2`, every row less its timings.
// The file is an output, never edited by hand. After a change that is meant to change results,
// regenerate it from the built enmpc and review the diff:
//   bash tools/update_goldens.sh            (build/test; or: bash tools/update_goldens.sh <tree>)
// which runs this binary with ENMPC_UPDATE_GOLDENS=<path of golden.json> (test
// Golden.Update writes it; every other test here then compares against it).

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "sim/file_digest.hpp"

namespace enmpc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSource = ENMPC_SOURCE_DIR;
const fs::path kGolden = kSource / "tests/data/golden.json";

// Wall times (summary.json's controller_ns, the bench's median_ns, p99_ns ...), not results:
// left out of the golden.
bool is_timing(const std::string& key) {
  return key.ends_with("_ns");
}

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / fmt::format("enmpc_golden_{}_{}", name, ::getpid());
}

std::string fnv1a64(const std::string& bytes) {
  sim::Fnv1a64 h;
  h.add(bytes.data(), bytes.size());
  return fmt::format("{:016x}", h.value());
}

std::string join(const std::vector<std::string>& args) {
  std::string text = "enmpc";
  for (const auto& a : args) text += " " + a;
  return text;
}

json run_enmpc_json(const std::vector<std::string>& args, const std::string& name) {
  const test::Finished r = test::run_enmpc(args, scratch(name + "_log"));
  if (r.exit_code != 0) throw std::runtime_error(join(args) + " failed: " + r.err);
  return json::parse(r.out);
}

// One folder of `enmpc run` output: summary less timings, digests of the traces.
json observe_folder(const fs::path& dir) {
  json summary = json::parse(test::slurp(dir / "summary.json"));
  for (auto it = summary.begin(); it != summary.end();)
    it = is_timing(it.key()) ? summary.erase(it) : std::next(it);
  json entry = {{"summary", summary}};
  for (const char* file : {"trace.csv", "switching.csv"}) {
    const std::string text = test::slurp(dir / file);
    entry[file] = {{"bytes", text.size()}, {"fnv1a64", fnv1a64(text)}};
  }
  return entry;
}

// `enmpc run --quiet [file]` keyed as golden.json keys it: "run", or "<file>/<folder>".
json observe_runs(const std::string& stem) {
  const fs::path out = scratch(stem.empty() ? "run" : stem);
  fs::remove_all(out);
  std::vector<std::string> args = {"run", "--quiet"};
  if (!stem.empty()) args.push_back((kSource / "scenarios" / (stem + ".toml")).string());
  args.insert(args.end(), {"--out", out.string()});
  const test::Finished r = test::run_enmpc(args, scratch("run_log"));
  if (r.exit_code != 0) throw std::runtime_error(join(args) + " failed: " + r.err);
  json runs = json::object();
  const std::string command =
      stem.empty() ? "enmpc run --quiet" : "enmpc run --quiet scenarios/" + stem + ".toml";
  if (stem.empty()) {
    runs["run"] = observe_folder(out);
    runs["run"]["command"] = command;
  } else {
    for (const auto& folder : fs::directory_iterator(out)) {
      if (!fs::exists(folder.path() / "summary.json")) continue;
      const std::string key = stem + "/" + folder.path().filename().string();
      runs[key] = observe_folder(folder.path());
      runs[key]["command"] = command;
    }
  }
  fs::remove_all(out);
  return runs;
}

std::vector<std::string> scenario_stems() {
  std::vector<std::string> stems;
  for (const auto& entry : fs::directory_iterator(kSource / "scenarios"))
    if (entry.path().extension() == ".toml") stems.push_back(entry.path().stem().string());
  std::sort(stems.begin(), stems.end());
  return stems;
}

json observe_bench() {
  const std::vector<std::string> args = {"bench", "--json",    "--no-lmpc", "--max-nu",
                                         "3",     "--repeats", "1"};
  json bench = {
      {"command", join(args)}, {"nodes", json::array()}, {"exhaustive_nodes", json::array()}};
  const json out = run_enmpc_json(args, "bench");  // held: the loop must not range over a temporary
  if (out.at("rows").size() != 3) throw std::runtime_error(join(args) + ": not one row per Nu");
  for (const json& row : out.at("rows")) {
    bench["nodes"].push_back(row.at("nodes"));
    bench["exhaustive_nodes"].push_back(row.at("exhaustive_nodes"));
  }
  return bench;
}

json observe_anytime() {
  const std::vector<std::string> args = {"bench", "--anytime", "--json", "--anytime-nu", "2"};
  json anytime = {{"command", join(args)}, {"rows", json::array()}};
  const json out = run_enmpc_json(args, "anytime");
  if (out.at("rows").empty()) throw std::runtime_error(join(args) + ": no rows");
  for (json row : out.at("rows")) {
    for (auto it = row.begin(); it != row.end();)
      it = is_timing(it.key()) ? row.erase(it) : std::next(it);
    anytime["rows"].push_back(row);
  }
  return anytime;
}

json golden() {
  std::ifstream in(kGolden);
  if (!in) throw std::runtime_error(kGolden.string() + " missing: bash tools/update_goldens.sh");
  return json::parse(in);
}

// Every key both ways, each difference named; a key added or dropped fails as a changed value.
void expect_same(const json& actual, const json& expected, const std::string& where) {
  if (actual.is_object() && expected.is_object()) {
    for (const auto& [key, value] : expected.items()) {
      if (!actual.contains(key)) {
        ADD_FAILURE() << where << "." << key << ": in the golden, not written any more";
        continue;
      }
      expect_same(actual[key], value, where + "." + key);
    }
    for (const auto& [key, value] : actual.items())
      if (!expected.contains(key))
        ADD_FAILURE() << where << "." << key << ": written, not in the golden (" << value.dump()
                      << ")";
    return;
  }
  EXPECT_EQ(actual.dump(), expected.dump()) << where;
}

TEST(Golden, Update) {
  const char* path = std::getenv("ENMPC_UPDATE_GOLDENS");
  if (!path || !*path) GTEST_SKIP() << "writes golden.json only with ENMPC_UPDATE_GOLDENS=<path>";
  json runs = observe_runs("");
  for (const std::string& stem : scenario_stems()) runs.update(observe_runs(stem));
  const json all = {{"regenerate", "bash tools/update_goldens.sh"},
                    {"runs", runs},
                    {"bench", observe_bench()},
                    {"anytime", observe_anytime()}};
  const fs::path target = path, staged = target.string() + ".new";
  {
    std::ofstream out(staged);
    out << all.dump(1) << "\n";
    ASSERT_TRUE(out.good()) << staged;
  }
  fs::rename(staged, target);  // a failed run leaves the old file whole
}

class GoldenScenario : public ::testing::TestWithParam<std::string> {};

TEST(Golden, DefaultRun) {
  const json expected = golden().at("runs");
  const json actual = observe_runs("");
  ASSERT_TRUE(expected.contains("run"));
  expect_same(actual["run"], expected["run"], "run");
}

TEST_P(GoldenScenario, EveryRunOfTheFile) {
  const std::string stem = GetParam();
  const json all = golden();  // held: a temporary in the range would be gone in the loop
  json expected = json::object();
  for (const auto& [key, value] : all.at("runs").items())
    if (key.starts_with(stem + "/")) expected[key] = value;
  expect_same(observe_runs(stem), expected, "runs");
}

INSTANTIATE_TEST_SUITE_P(Scenarios, GoldenScenario, ::testing::ValuesIn(scenario_stems()),
                         [](const auto& param_info) { return param_info.param; });

TEST(Golden, EveryRunIsOfTheDefaultOrOfAScenarioFile) {
  const std::vector<std::string> stems = scenario_stems();
  const json all = golden();
  for (const auto& [key, value] : all.at("runs").items()) {
    if (key == "run") continue;
    const std::string stem = key.substr(0, key.find('/'));
    EXPECT_TRUE(std::find(stems.begin(), stems.end(), stem) != stems.end())
        << key << ": no scenarios/" << stem << ".toml (regenerate: bash tools/update_goldens.sh)";
  }
}

TEST(Golden, BenchReplaysTheRecordedStatesWithTheSameDecisions) {
  expect_same(observe_bench(), golden().at("bench"), "bench");
}

TEST(Golden, AnytimeBenchRunsTheSameClosedLoops) {
  expect_same(observe_anytime(), golden().at("anytime"), "anytime");
}

}  // namespace
}  // namespace enmpc
