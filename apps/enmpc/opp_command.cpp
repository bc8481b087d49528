#include "opp_command.hpp"

#include <chrono>
#include <filesystem>
#include <vector>

#include <fmt/format.h>

#include "flag_checks.hpp"
#include "sim/one_line.hpp"
#include "sim/opp/harmonic_flux.hpp"
#include "sim/opp/opp_bound.hpp"
#include "sim/opp/opp_search.hpp"
#include "sim/opp/opp_table.hpp"
#include "sim/opp/svpwm_flux.hpp"
#include "sim/writers.hpp"

namespace enmpc::app {
namespace {

constexpr int kMostAngles = 60;

bool ends_with(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() &&
         text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

// m_min, m_min + step, … below 4/π, then 4/π itself (six-step).
std::vector<double> m_grid(const OppOptions& o) {
  std::vector<double> grid;
  for (int j = 0;; ++j) {
    const double m = o.m_min + j * o.m_step;
    if (m >= sim::opp::kSixStepFundamental - 1e-9) break;
    grid.push_back(m);
  }
  grid.push_back(sim::opp::kSixStepFundamental);
  return grid;
}

// The committed table's floor against ideal SVPWM: σ·N of both and SVPWM / OPP.
int compare(const OppOptions& o) {
  std::string text = "| m |";
  std::string rule = "|---|";
  for (double n : o.compare) {
    text += fmt::format(" OPP σ·N, N = {0:g} | SVPWM σ·N, N = {0:g} | SVPWM / OPP, N = {0:g} |", n);
    rule += "---|---|---|";
  }
  text += "\n" + rule + "\n";
  for (const sim::opp::OppTableEntry& e : sim::opp::opp_table_entries()) {
    if (e.switching_angles != 1 || e.modulation_index > sim::opp::kSvpwmLinearLimit) continue;
    const double m = e.modulation_index;
    text += fmt::format("| {:.2f} |", m);
    for (double n : o.compare) {
      const double opp = sim::opp::opp_harmonic_flux(m, n),
                   svpwm = sim::opp::svpwm_harmonic_flux(m, n);
      text += fmt::format(" {:.4f} | {:.4f} | {:.3f} |", opp * n, svpwm * n, svpwm / opp);
    }
    text += "\n";
  }
  fmt::print("{}", text);
  return 0;
}

}  // namespace

void add_opp_options(CLI::App& cmd, OppOptions& o) {
  cmd.add_option("--min-angles", o.min_angles,
                 "Fewest switching angles d per quarter period (pulse number 2d + 1)")
      ->check(integer_check("--min-angles", 1, kMostAngles))
      ->capture_default_str();
  cmd.add_option("--max-angles", o.max_angles, "Most switching angles d per quarter period")
      ->check(integer_check("--max-angles", 1, kMostAngles))
      ->capture_default_str();
  cmd.add_option("--m-min", o.m_min,
                 "First modulation index of the grid (m = u_1 / (Vdc/2), six-step 4/pi), in "
                 "[0.01, 1.2]")
      ->capture_default_str();
  cmd.add_option("--m-step", o.m_step, "Step of the m grid, in [0.001, 0.5]; the grid ends at 4/pi")
      ->capture_default_str();
  cmd.add_option("--out", o.out,
                 "Output file: NAME.inc (the C++ table the library compiles in, "
                 "src/sim/opp/opp_2l_table.inc) or NAME.csv")
      ->capture_default_str();
  cmd.add_flag("--quiet", o.quiet, "No progress lines on stderr");
  cmd.add_option("--compare", o.compare,
                 "Pulse numbers N in [3, 1000]: print sigma*N of the committed OPP table and of "
                 "ideal SVPWM and their ratio on the table's m grid (Markdown), write nothing")
      ->delimiter(',');
}

std::string check_opp_options(const OppOptions& o) {
  for (double n : o.compare)
    if (!(n >= 3 && n <= 1000)) return fmt::format("--compare: N must be in [3, 1000] (got {})", n);
  if (o.max_angles < o.min_angles)
    return fmt::format("--max-angles must be at least --min-angles (got {} < {})", o.max_angles,
                       o.min_angles);
  if (!(o.m_min >= 0.01 && o.m_min <= 1.2))
    return fmt::format("--m-min must be in [0.01, 1.2] (got {})", o.m_min);
  if (!(o.m_step >= 0.001 && o.m_step <= 0.5))
    return fmt::format("--m-step must be in [0.001, 0.5] (got {})", o.m_step);
  if (!ends_with(o.out, ".inc") && !ends_with(o.out, ".csv"))
    return fmt::format("--out must name a .inc or a .csv file (got '{}')", o.out);
  const std::filesystem::path parent = std::filesystem::path(o.out).parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    return fmt::format("--out: folder '{}' does not exist", parent.string());
  if (std::filesystem::is_directory(o.out, ec))
    return fmt::format("--out: '{}' is a folder, not a file", o.out);
  return "";
}

int opp_command(const OppOptions& o) {
  if (std::string e = check_opp_options(o); !e.empty()) {
    fmt::print(stderr, "enmpc opp: error: {}\n", sim::one_line(e));
    return 2;
  }
  if (!o.compare.empty()) return compare(o);
  const std::vector<double> grid = m_grid(o);
  sim::opp::OppSolver solver;
  std::vector<sim::opp::OppTableRow> rows;
  std::vector<sim::opp::OppSolution> fewer;
  const auto start = std::chrono::steady_clock::now();
  for (int d = o.min_angles; d <= o.max_angles; ++d) {
    std::vector<sim::opp::OppSolution> best =
        sim::opp::optimal_pulse_patterns(d, grid, fewer, solver);
    for (std::size_t j = 0; j < grid.size(); ++j) {
      if (!(best[j].flux_distortion >= 0)) {
        fmt::print(stderr, "enmpc opp: error: no pattern converged at d = {}, m = {}\n", d,
                   grid[j]);
        return 1;
      }
      rows.push_back({d, grid[j], best[j]});
    }
    if (!o.quiet)
      fmt::print(stderr, "enmpc opp: d = {:2} (N = {:2}) done, {:.0f} s\n", d, 2 * d + 1,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    fewer = std::move(best);
  }
  const std::string command = fmt::format(
      "enmpc opp --min-angles {} --max-angles {} --m-min {} --m-step {} --out {}", o.min_angles,
      o.max_angles, o.m_min, o.m_step, std::filesystem::path(o.out).filename().string());
  const std::string text = ends_with(o.out, ".inc") ? sim::opp::opp_table_source(rows, command)
                                                    : sim::opp::opp_table_csv(rows);
  if (std::string e = sim::write_file_atomically(o.out, text); !e.empty()) {
    fmt::print(stderr, "enmpc opp: error: {}\n", sim::one_line(e));
    return 1;
  }
  return 0;
}

}  // namespace enmpc::app
