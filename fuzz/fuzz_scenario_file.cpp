// libFuzzer target: the scenario-file reader (sim::parse_scenario) on arbitrary text, and every
// run it accepts simulated for at most 20 control periods, with metrics, trace and summary
// formatted in memory, so that a setting the reader lets through but the loop cannot take shows.
// Whole files also go through output naming (issue 8): every accepted file's runs get distinct
// folder names of [a-z0-9-] that are not "figures", and its labels and title reach the gnuplot
// script only as strings (its code is that of the same file with plain labels) and the
// comparison CSV only as fields that read back as written.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <set>
#include <vector>

#include "sim/comparison.hpp"
#include "sim/input_limits.hpp"
#include "sim/metrics.hpp"
#include "sim/plot_script.hpp"
#include "sim/scenario_file.hpp"
#include "sim/settings.hpp"
#include "sim/simulation.hpp"
#include "sim/writers.hpp"

#include "../tests/gnuplot_skeleton.hpp"
#include "../tests/rfc4180_reader.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  enmpc::sim::ScenarioFile file;
  std::string error;
  if (!enmpc::sim::parse_scenario(text, "fuzz.toml", file, error)) {
    require(!error.empty() && error.find('\n') == std::string::npos);  // one line
    return 0;
  }
  require(!file.runs.empty());
  {
    std::set<std::string> folders;
    std::vector<enmpc::sim::PlotRun> plotted, plain;
    std::vector<enmpc::sim::ComparisonRow> rows;
    for (std::size_t i = 0; i < file.runs.size(); ++i) {
      const enmpc::sim::Scenario& run = file.runs[i];
      require(enmpc::sim::check_user_text(run.label, enmpc::sim::kMaxLabelBytes).empty());
      const std::string folder = enmpc::sim::folder_name(run.label);
      require(!folder.empty() && folder != "figures");
      require(folder.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") ==
              std::string::npos);
      require(folders.insert(folder).second);  // no two runs share a folder
      plotted.push_back({run.label, folder, run, 1, 1});
      plain.push_back({"L" + std::to_string(i), "f" + std::to_string(i), run, 1, 1});
      rows.push_back({run.label, {}, false});
    }
    require(
        enmpc::test::gnuplot_skeleton(enmpc::sim::plot_script("figures", file.title, plotted)) ==
        enmpc::test::gnuplot_skeleton(enmpc::sim::plot_script("figures", "T", plain)));
    const auto csv = enmpc::test::read_csv(enmpc::sim::comparison_csv(rows));
    require(csv.size() == rows.size() + 1);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      require(csv[i + 1].size() == csv[0].size());
      // A label a spreadsheet would run reads back as text: with a leading ' (csv_text).
      const bool formula = !rows[i].label.empty() &&
                           std::string("=+-@\t\r").find(rows[i].label[0]) != std::string::npos;
      require(csv[i + 1][0] == (formula ? "'" : "") + rows[i].label);
    }
  }
  for (enmpc::sim::Scenario run : file.runs) {
    require(enmpc::sim::validate(run).empty());  // the reader hands out only valid runs
    // Short runs keep the fuzzer fast; ENMPC's Nu > 2 costs 8^Nu (27^Nu on three levels)
    // sequences a step. A schedule given for the larger Nu still has enough steps.
    run.duration = std::min(run.duration, 20 * enmpc::sim::control_period(run));
    if (run.controller.type == "enmpc") {
      const enmpc::sim::NumberSetting* nu = enmpc::sim::find_number("controller.nu", run);
      if (nu && nu->get(run) > 2) run.controller.set("nu", 2.0);
    }
    run.plant_substeps = std::min(run.plant_substeps, 20);
    if (!enmpc::sim::validate(run).empty()) continue;
    enmpc::sim::TraceRecorder rows;
    const enmpc::sim::SimulationResult result = enmpc::sim::simulate(run, &rows);
    require(result.statistics.steps == static_cast<long>(rows.rows.size()));
    require(result.failed == !result.failure.empty());
    const enmpc::sim::Metrics metrics = enmpc::sim::compute_metrics(run, result);
    (void)enmpc::sim::trace_csv(rows.rows);
    (void)enmpc::sim::switching_csv(rows.rows, 1e-3);
    (void)enmpc::sim::summary_json(run, result, metrics).dump();
  }
  return 0;
}
