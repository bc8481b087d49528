#include "run_command.hpp"

#include <filesystem>
#include <system_error>

#include <fmt/format.h>

#include "sim/metrics.hpp"
#include "sim/simulation.hpp"
#include "sim/writers.hpp"

namespace enmpc::app {

int run_command(const RunOptions& options) {
  const sim::Scenario scenario = scenario_from(options);
  if (std::string error = sim::validate(scenario); !error.empty()) {
    fmt::print(stderr, "enmpc: error: {}\n", error);
    return 2;
  }
  const std::filesystem::path out = options.out;
  std::error_code made;
  std::filesystem::create_directories(out, made);
  if (made) {
    fmt::print(stderr, "enmpc: error: --out {}: cannot create folder: {}\n", out.string(),
               made.message());
    return 2;
  }

  const sim::SimulationResult result = sim::simulate(scenario);
  const sim::Metrics metrics = sim::compute_metrics(scenario, result);
  const nlohmann::json summary = sim::summary_json(scenario, result, metrics);

  // A failed run leaves no trace that could pass for a complete one.
  std::error_code ignored;
  std::filesystem::remove(out / "trace.csv", ignored);
  if (!result.failed) {
    if (std::string e = sim::write_file_atomically(out / "trace.csv", sim::trace_csv(result));
        !e.empty()) {
      fmt::print(stderr, "enmpc: error: {}\n", e);
      return 1;
    }
  }
  if (std::string e = sim::write_file_atomically(out / "summary.json", summary.dump(2) + "\n");
      !e.empty()) {
    fmt::print(stderr, "enmpc: error: {}\n", e);
    return 1;
  }
  if (result.failed) {
    fmt::print(stderr, "enmpc: error: {}; summary.json marks the run as failed\n", result.failure);
    return 1;
  }
  if (!options.quiet) {
    const auto& m = metrics;
    fmt::print("ENMPC, Nu = {}, Vdc = {} V, {:.3f} s simulated\n",
               scenario.controller.control_horizon, scenario.vdc, m.simulated_time);
    fmt::print("  transitions            {:10.0f} /s  (all 3 legs; device {:.0f} Hz)\n",
               m.transitions_per_s, m.device_switching_hz);
    fmt::print("  speed error after ramp {:10.5f} m/s rms, {:.5f} m/s max\n", m.rms_speed_error,
               m.max_speed_error);
    fmt::print("  settling (band {:.4f} m/s) {:8.4f} s from start, {:.4f} s after load step\n",
               m.settle_band, m.settling_time_start, m.settling_time_load);
    fmt::print("  peak flux / current    {:10.4f} Wb (limit {}), {:.2f} A (limit {})\n", m.max_flux,
               scenario.controller.flux_max, m.max_current, scenario.controller.current_max);
    fmt::print("  constraint violations  {:10d}   infeasible steps {}\n", m.constraint_violations,
               m.infeasible_steps);
    fmt::print("  controller step        {:10.0f} ns mean, {:.0f} ns p99, {:.0f} ns max\n",
               m.controller_ns.mean_ns, m.controller_ns.p99_ns, m.controller_ns.max_ns);
    fmt::print("Results: {} and {}\n", (out / "trace.csv").string(),
               (out / "summary.json").string());
  }
  return 0;
}

}  // namespace enmpc::app
