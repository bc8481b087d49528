#include "opp_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "harmonic_flux.hpp"
#include "opp_table.hpp"
#include "pulse_pattern.hpp"
#include "svpwm_flux.hpp"

namespace enmpc::sim::opp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The table as σ[d - 1][j] on its m grid, each row the floor over fewer angles.
struct FloorTable {
  std::vector<double> m;
  std::vector<std::vector<double>> sigma;
};

const FloorTable& floor_table() {
  static const FloorTable table = [] {
    FloorTable t;
    for (const OppTableEntry& e : opp_table_entries()) {
      if (e.switching_angles == 1) t.m.push_back(e.modulation_index);
      if (static_cast<int>(t.sigma.size()) < e.switching_angles) t.sigma.emplace_back();
      t.sigma[e.switching_angles - 1].push_back(e.flux_distortion);
    }
    for (std::size_t d = 1; d < t.sigma.size(); ++d)
      for (std::size_t j = 0; j < t.m.size() && j < t.sigma[d].size(); ++j)
        t.sigma[d][j] = std::min(t.sigma[d][j], t.sigma[d - 1][j]);
    return t;
  }();
  return table;
}

// σ of row d (1-based) at m, linear between grid points.
double at_m(const FloorTable& t, std::size_t d, double m) {
  const std::vector<double>& row = t.sigma[d - 1];
  const auto upper = std::upper_bound(t.m.begin(), t.m.end(), m);
  std::size_t j = upper == t.m.begin() ? 0 : static_cast<std::size_t>(upper - t.m.begin()) - 1;
  j = std::min(j, t.m.size() - 2);
  const double s = (m - t.m[j]) / (t.m[j + 1] - t.m[j]);
  return row[j] + s * (row[j + 1] - row[j]);
}

// log σ linear in log N between (n0, s0) and (n1, s1).
double power_law(double n, double n0, double s0, double n1, double s1) {
  const double s = std::log(n / n0) / std::log(n1 / n0);
  return std::exp(std::log(s0) + s * (std::log(s1) - std::log(s0)));
}

}  // namespace

std::string flux_bound_domain_error(bool svpwm, double m, double n) {
  if (!std::isfinite(m) || !std::isfinite(n))
    return fmt::format("m and N must be finite (got m = {}, N = {})", m, n);
  if (svpwm) {
    if (!(m > 0 && m <= kSvpwmLinearLimit))
      return fmt::format("SVPWM's m must be in (0, 2/sqrt(3)] (got {})", m);
    if (!(n >= 1)) return fmt::format("SVPWM's pulse number must be at least 1 (got {})", n);
    return "";
  }
  const FloorTable& t = floor_table();
  if (t.m.size() < 2) return "the OPP table is empty (regenerate it: tools/update_opp_table.sh)";
  if (!(m >= t.m.front() && m <= t.m.back()))
    return fmt::format("the OPP's m must be in [{}, 4/pi] (got {})", t.m.front(), m);
  if (!(n >= 3))
    return fmt::format(
        "the OPP's pulse number must be at least 3 (got {}): below, only six-step exists", n);
  return "";
}

namespace {

// The committed table alone (see opp_harmonic_flux).
double table_harmonic_flux(double m, double n) {
  const FloorTable& t = floor_table();
  const std::size_t most = t.sigma.size();
  const double largest = pulse_number(static_cast<int>(most));
  if (n >= largest) return at_m(t, most, m) * largest / n;           // σ ∝ 1/N beyond the table
  const auto d = static_cast<std::size_t>(std::floor((n - 1) / 2));  // 2d + 1 ≤ N < 2d + 3
  const double n0 = pulse_number(static_cast<int>(d));
  if (n == n0) return at_m(t, d, m);
  return power_law(n, n0, at_m(t, d, m), n0 + 2, at_m(t, d + 1, m));
}

}  // namespace

double opp_harmonic_flux(double m, double n) {
  if (!flux_bound_domain_error(false, m, n).empty()) return kNaN;
  const double table = table_harmonic_flux(m, n);
  // Ideal SVPWM is a pattern of the same pulse number too: where the table's multi-start found
  // nothing better (large N at low m, docs/opp.md) the floor is SVPWM's, never above it.
  const double svpwm = svpwm_harmonic_flux(m, n);
  return std::isfinite(svpwm) ? std::min(table, svpwm) : table;
}

double svpwm_harmonic_flux(double m, double n) {
  if (!flux_bound_domain_error(true, m, n).empty()) return kNaN;
  const double n0 = std::floor(n);
  const double s0 = svpwm_flux_distortion(m, static_cast<int>(n0));
  if (n == n0) return s0;
  return power_law(n, n0, s0, n0 + 1, svpwm_flux_distortion(m, static_cast<int>(n0) + 1));
}

double harmonic_current_rms(double sigma, double vdc, double omega1, double leakage) {
  return (vdc / 2) * kSixStepFundamental * sigma / (std::numbers::sqrt2 * omega1 * leakage);
}

double opp_harmonic_current(double m, double n, double vdc, double omega1, double leakage) {
  return harmonic_current_rms(opp_harmonic_flux(m, n), vdc, omega1, leakage);
}

double svpwm_harmonic_current(double m, double n, double vdc, double omega1, double leakage) {
  return harmonic_current_rms(svpwm_harmonic_flux(m, n), vdc, omega1, leakage);
}

}  // namespace enmpc::sim::opp
