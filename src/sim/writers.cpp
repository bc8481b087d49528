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
#include "metric_table.hpp"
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
  // The flux limit does not apply to a machine whose magnet sets its flux (kFluxLimited false).
  const MachineEntry* machine = find_machine(s.machine.type);
  const nlohmann::json flux_max =
      machine == nullptr || machine->flux_limited ? nlohmann::json(limits.flux_max) : nullptr;
  return {
      {"name", s.name},
      {"label", s.label},
      {"plant", plant_json(s)},
      {"vdc", s.vdc},
      {"machine", machine_json(s)},
      {"converter", converter_json(s)},
      {"limits", {{"flux_max", flux_max}, {"current_max", limits.current_max}}},
      {"controller", controller ? controller->settings_json(s) : nlohmann::json{}},
      {"reference_breakpoints", breakpoints_json(s.reference.points())},
      {"load", {{"initial", s.load.initial()}, {"steps", breakpoints_json(s.load.steps())}}},
      {"duration", s.duration},
      {"plant_substeps", s.plant_substeps},
      {"settle_band", s.settle_band},
      {"settle_window", s.settle_window},
      {"analysis",
       {{"steady_from", steady_window(s).from},
        {"steady_until", steady_window(s).until},
        {"tracking_band", tracking_band(s)},
        {"reverse_travel_max", s.analysis.reverse_travel_max}}},
  };
}

nlohmann::json timing_json(const TimingStats& t) {
  return {{"mean", t.mean_ns}, {"p50", t.p50_ns}, {"p99", t.p99_ns}, {"max", t.max_ns}};
}

nlohmann::json summary_json(const Scenario& scenario, const SimulationResult& result,
                            const Metrics& m) {
  nlohmann::json j = scenario_json(scenario);
  j["status"] = result.failed ? "failed" : "ok";
  if (result.failed) j["failure"] = result.failure;
  // A NaN (a row that may be null) is written as null by nlohmann::json.
  nlohmann::json reasons = nlohmann::json::object();
  for (const MetricRow& row : metric_table()) {
    std::visit([&](auto value) { j[std::string(row.key)] = value; }, metric_value(row, m));
    if (std::string why = null_reason(row, m); !why.empty()) {
      j[std::string(row.key)] = nullptr;
      reasons[std::string(row.key)] = why;
    }
  }
  j["null_reasons"] = reasons;  // why each null metric is null
  if (!m.tracking_reason.empty()) j["tracking_reason"] = m.tracking_reason;
  // The only field that differs between identical runs: the wall time of controller steps.
  j["controller_ns"] = timing_json(m.controller_ns);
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
