// libFuzzer target: the scenario-file reader (sim::parse_scenario) on arbitrary text, and every
// run it accepts simulated for at most 20 control periods, with metrics, trace and summary
// formatted in memory, so that a setting the reader lets through but the loop cannot take shows.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "sim/metrics.hpp"
#include "sim/scenario_file.hpp"
#include "sim/simulation.hpp"
#include "sim/writers.hpp"

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  enmpc::sim::ScenarioFile file;
  std::string error;
  if (!enmpc::sim::parse_scenario(text, "fuzz.toml", file, error)) {
    require(!error.empty() && error.find('\n') == std::string::npos);  // one line
    return 0;
  }
  require(!file.runs.empty());
  for (enmpc::sim::Scenario run : file.runs) {
    require(enmpc::sim::validate(run).empty());  // the reader hands out only valid runs
    // Short runs keep the fuzzer fast; Nu > 2 costs 8^Nu sequences a step.
    run.duration = std::min(run.duration, 20 * enmpc::sim::control_period(run));
    run.controller.control_horizon = std::min(run.controller.control_horizon, 2);
    run.controller.prediction_steps =
        std::max(run.controller.prediction_steps, run.controller.control_horizon);
    run.plant_substeps = std::min(run.plant_substeps, 20);
    if (!enmpc::sim::validate(run).empty()) continue;
    const enmpc::sim::SimulationResult result = enmpc::sim::simulate(run);
    require(result.failed == !result.failure.empty());
    const enmpc::sim::Metrics metrics = enmpc::sim::compute_metrics(run, result);
    (void)enmpc::sim::trace_csv(result);
    (void)enmpc::sim::summary_json(run, result, metrics).dump();
  }
  return 0;
}
