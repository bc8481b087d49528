#include "comparison.hpp"

#include <cmath>

#include <fmt/format.h>

#include "table_text.hpp"
#include "writers.hpp"

namespace enmpc::sim {
namespace {

// A continuous-time figure (NaN when its window held no period) or a time that never came
// (kNever, NaN too): "–" in Markdown and an empty CSV field (docs/metrics.md).
std::string markdown_figure(double x, int decimals = 5) {
  return std::isfinite(x) ? fmt::format("{:.{}f}", x, decimals) : "–";
}
std::string csv_figure(double x) {
  return std::isfinite(x) ? fmt::format("{:.9g}", x) : "";
}

}  // namespace

std::string comparison_markdown(const ScenarioFile& file, const std::vector<ComparisonRow>& rows) {
  // Labels and the title are the user's: escaped for Markdown (table_text.hpp).
  std::string text =
      fmt::format("# {}\n\n", markdown_cell(file.title.empty() ? file.name : file.title));
  text +=
      "| controller | transitions/s | device Hz | rms error [m/s] | max error [m/s] | settle "
      "start [s] | settle load [s] | max flux [Wb] | max current [A] | violations | infeasible | "
      "ripple rms [m/s] | load dip [m/s] | load recovery [s] | rms error continuous [m/s] | ripple "
      "rms continuous [m/s] | load dip continuous [m/s] | rms current [A] |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ComparisonRow& r : rows) {
    const Metrics& m = r.metrics;
    if (r.failed) {
      text +=
          fmt::format("| {} | failed | | | | | | | | | | | | | | | | |\n", markdown_cell(r.label));
      continue;
    }
    text += fmt::format(
        "| {} | {:.0f} | {:.0f} | {:.5f} | {:.5f} | {} | {} | {:.3f} | {:.1f} | {} | {} "
        "| {:.5f} | {:.5f} | {} | {} | {} | {} | {} |\n",
        markdown_cell(r.label) + (m.tracking ? "" : " (did not track)"), m.transitions_per_s,
        m.device_switching_hz, m.rms_speed_error, m.max_speed_error,
        markdown_figure(m.settling_time_start, 4), markdown_figure(m.settling_time_load, 4),
        m.max_flux, m.max_current, m.constraint_violations, m.infeasible_steps, m.ripple_rms,
        m.load_dip, markdown_figure(m.load_recovery_time, 4),
        markdown_figure(m.rms_speed_error_continuous), markdown_figure(m.ripple_rms_continuous),
        markdown_figure(m.load_dip_continuous), markdown_figure(m.rms_current, 2));
  }
  return text;
}

std::string comparison_csv(const std::vector<ComparisonRow>& rows) {
  std::string text =
      "controller,status,transitions_per_s,device_switching_hz,rms_speed_error,max_speed_error,"
      "settling_time_start,settling_time_load,max_flux,max_current,constraint_violations,"
      "infeasible_steps,tracking,ripple_rms,load_dip,load_recovery_time,rms_speed_error_continuous,"
      "ripple_rms_continuous,load_dip_continuous,rms_current\n";
  for (const ComparisonRow& r : rows) {
    const Metrics& m = r.metrics;
    text += fmt::format(
        "{},{},{:.9g},{:.9g},{:.9g},{:.9g},{},{},{:.9g},{:.9g},{},{},{},{:.9g},{:.9g},{},{},{},{},{"
        "}"
        "\n",
        csv_text(r.label), r.failed ? "failed" : "ok", m.transitions_per_s, m.device_switching_hz,
        m.rms_speed_error, m.max_speed_error, csv_figure(m.settling_time_start),
        csv_figure(m.settling_time_load), m.max_flux, m.max_current, m.constraint_violations,
        m.infeasible_steps, m.tracking, m.ripple_rms, m.load_dip, csv_figure(m.load_recovery_time),
        csv_figure(m.rms_speed_error_continuous), csv_figure(m.ripple_rms_continuous),
        csv_figure(m.load_dip_continuous), csv_figure(m.rms_current));
  }
  return text;
}

std::string write_comparison(const std::filesystem::path& dir, const ScenarioFile& file,
                             const std::vector<ComparisonRow>& rows) {
  if (std::string e = write_file_atomically(dir / "comparison.md", comparison_markdown(file, rows));
      !e.empty())
    return e;
  return write_file_atomically(dir / "comparison.csv", comparison_csv(rows));
}

}  // namespace enmpc::sim
