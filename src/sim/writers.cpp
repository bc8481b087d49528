#include "writers.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>

#include <fmt/format.h>

#include "controller_table.hpp"
#include "plugin_registry.hpp"

namespace enmpc::sim {

namespace {

nlohmann::json breakpoints_json(const std::vector<Breakpoint>& points) {
  nlohmann::json list = nlohmann::json::array();
  for (const Breakpoint& b : points) list.push_back({b.t, b.value});
  return list;
}

}  // namespace

nlohmann::json scenario_json(const Scenario& s) {
  const ControllerEntry* controller = find_controller(s.controller.type);
  const DriveLimits limits = effective_limits(s);
  return {
      {"name", s.name},
      {"label", s.label},
      {"plant", plant_json(s)},
      {"vdc", s.vdc},
      {"machine", machine_json(s)},
      {"converter", converter_json(s)},
      {"limits", {{"flux_max", limits.flux_max}, {"current_max", limits.current_max}}},
      {"controller", controller ? controller->settings_json(s) : nlohmann::json{}},
      {"reference_breakpoints", breakpoints_json(s.reference.points())},
      {"load", {{"initial", s.load.initial()}, {"steps", breakpoints_json(s.load.steps())}}},
      {"duration", s.duration},
      {"plant_substeps", s.plant_substeps},
      {"settle_band", s.settle_band},
      {"settle_window", s.settle_window},
  };
}

nlohmann::json summary_json(const Scenario& scenario, const SimulationResult& result,
                            const Metrics& m) {
  nlohmann::json j = scenario_json(scenario);
  j["status"] = result.failed ? "failed" : "ok";
  j["tracking"] = m.tracking;
  if (result.failed) j["failure"] = result.failure;
  j["simulated_time"] = m.simulated_time;
  j["transitions_per_s"] = m.transitions_per_s;
  j["state_changes_per_s"] = m.state_changes_per_s;
  j["device_switching_hz"] = m.device_switching_hz;
  j["rms_speed_error"] = m.rms_speed_error;
  j["max_speed_error"] = m.max_speed_error;
  j["error_evaluation_start"] = m.evaluation_start;
  j["settling_time_start"] = m.settling_time_start;
  j["settling_time_load"] = m.settling_time_load;
  j["ripple_rms"] = m.ripple_rms;
  j["load_dip"] = m.load_dip;
  j["load_recovery_time"] = m.load_recovery_time;
  // NaN when the window holds no period: nlohmann::json writes it as null.
  j["rms_speed_error_continuous"] = m.rms_speed_error_continuous;
  j["ripple_rms_continuous"] = m.ripple_rms_continuous;
  j["load_dip_continuous"] = m.load_dip_continuous;
  j["rms_current"] = m.rms_current;
  j["max_flux"] = m.max_flux;
  j["max_current"] = m.max_current;
  j["max_neutral_point_voltage"] = m.max_neutral_point_voltage;
  j["max_flux_estimate_error"] = m.max_flux_estimate_error;
  j["constraint_violations"] = m.constraint_violations;
  j["infeasible_steps"] = m.infeasible_steps;
  j["fault_steps"] = m.fault_steps;
  j["budget_exhausted_steps"] = m.budget_exhausted_steps;
  j["solver_failures"] = m.solver_failures;
  j["nodes_per_step"] = m.nodes_per_step;
  // The only field that differs between identical runs: the wall time of controller steps.
  j["controller_ns"] = {{"mean", m.controller_ns.mean_ns},
                        {"p50", m.controller_ns.p50_ns},
                        {"p99", m.controller_ns.p99_ns},
                        {"max", m.controller_ns.max_ns}};
  return j;
}

std::string write_summary(const std::filesystem::path& dir, const Scenario& run,
                          const SimulationResult& result, const Metrics& metrics) {
  return write_file_atomically(dir / "summary.json",
                               summary_json(run, result, metrics).dump(2) + "\n");
}

std::string folder_name(const std::string& label) {
  std::string name;
  for (char c : label) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      name += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (!name.empty() && name.back() != '-') {
      name += '-';
    }
  }
  while (!name.empty() && name.back() == '-') name.pop_back();
  return name.empty() ? "run" : name;
}

std::string write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  // A temporary of this process's own (O_EXCL: created here, never an existing file or a
  // link someone planted), renamed over `path` (rename replaces a link, never follows it).
  static std::atomic<unsigned> counter{0};
  std::filesystem::path temporary;
  int fd = -1;
  for (int attempt = 0; fd < 0 && attempt < 100; ++attempt) {
    temporary = path.parent_path() /
                fmt::format(".{}.{}-{}.partial", path.filename().string(), ::getpid(), counter++);
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) return fmt::format("cannot write {}: {}", path.string(), std::strerror(errno));
  const char* data = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = n < 0 ? errno : EIO;
      ::close(fd);
      ::unlink(temporary.c_str());
      return fmt::format("cannot write {}: {}", path.string(), std::strerror(e));
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(temporary.c_str());
    return fmt::format("cannot write {}: {}", path.string(), std::strerror(e));
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(temporary.c_str());
    return fmt::format("cannot rename {} to {}: {}", temporary.string(), path.string(),
                       std::strerror(e));
  }
  return {};
}

}  // namespace enmpc::sim
