// Optimal pulse patterns and the ideal-SVPWM curve (docs/opp.md) against independent
// references: the six-step value 4.64 %, the Fourier series summed numerically with its tail
// bound, a pure-inductance load simulated sample by sample, the committed table's constraints,
// and the optimiser run again on a sample of the table.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "sim/opp/harmonic_flux.hpp"
#include "sim/opp/opp_bound.hpp"
#include "sim/opp/opp_search.hpp"
#include "sim/opp/opp_table.hpp"
#include "sim/opp/pulse_pattern.hpp"
#include "sim/opp/svpwm_flux.hpp"

namespace {

using namespace enmpc::sim::opp;
constexpr double kPi = std::numbers::pi;

// The pole voltage [Vdc/2] of a pattern at θ, folded onto (0, π/2) by its symmetries.
double pole(const PulsePattern& p, double theta) {
  theta = std::fmod(theta, 2 * kPi);
  if (theta < 0) theta += 2 * kPi;
  double sign = 1;
  if (theta >= kPi) {
    theta -= kPi;
    sign = -1;
  }
  if (theta > kPi / 2) theta = kPi - theta;
  const auto toggles =
      std::count_if(p.angles.begin(), p.angles.end(), [&](double a) { return a < theta; });
  return sign * p.first_level * (toggles % 2 == 0 ? 1 : -1);
}

// Harmonic phase current (rms) [A] of a star-connected inductance L [H] fed with the three
// pole voltages vdc/2 · pole_k(θ) at f1 [Hz], simulated with `samples` forward-Euler steps per
// period: i_a = ∫ v_an / L dt, v_an = u_a - (u_a + u_b + u_c)/3; mean and fundamental removed.
template <class Pole>
double simulated_harmonic_current(Pole pole_voltage, double vdc, double f1, double L, int samples) {
  const double dt = 1.0 / (f1 * samples);
  std::vector<double> current(static_cast<std::size_t>(samples));
  double i = 0;
  for (int k = 0; k < samples; ++k) {
    const double theta = 2 * kPi * (k + 0.5) / samples;
    double u[3];
    for (int leg = 0; leg < 3; ++leg) u[leg] = vdc / 2 * pole_voltage(leg, theta);
    i += (u[0] - (u[0] + u[1] + u[2]) / 3) / L * dt;
    current[static_cast<std::size_t>(k)] = i;
  }
  double mean = 0, square = 0, c = 0, s = 0;
  for (int k = 0; k < samples; ++k) {
    const double theta = 2 * kPi * (k + 1.0) / samples, v = current[static_cast<std::size_t>(k)];
    mean += v;
    square += v * v;
    c += v * std::cos(theta);
    s += v * std::sin(theta);
  }
  mean /= samples;
  square /= samples;
  c *= 2.0 / samples;
  s *= 2.0 / samples;
  return std::sqrt(square - mean * mean - 0.5 * (c * c + s * s));
}

const OppTableEntry* table_entry(int d, double m) {
  for (const OppTableEntry& e : opp_table_entries())
    if (e.switching_angles == d && std::abs(e.modulation_index - m) < 1e-9) return &e;
  return nullptr;
}

TEST(Opp, SixStepHarmonicFluxIs4Point64Percent) {
  // Six-step: b_n = 4/(nπ); σ = sqrt(Σ_{n≥5, gcd(n,6)=1} n⁻⁴) = 0.04638 (Holtz's reference).
  EXPECT_NEAR(flux_distortion({1, {}}), 0.0464, 5e-5);
  EXPECT_NEAR(flux_distortion({1, {}}), 0.046380, 1e-6);
  // Every angle at π/2 is six-step too (the table's rows at m = 4/π).
  EXPECT_NEAR(flux_distortion({1, std::vector<double>(7, kPi / 2)}), 0.046380, 1e-6);
}

TEST(Opp, ClosedFormEqualsTheSeriesWithinItsTailBound) {
  const std::vector<PulsePattern> patterns{
      {1, {0.3}},
      {1, {0.2, 0.5, 0.9}},
      {-1, {0.05, 0.4, 0.41, 1.2, 1.5}},
      {1, {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5}}};
  for (const PulsePattern& p : patterns) {
    const int n_max = 30001;
    double series = 0;
    for (int n = 5; n <= n_max; n += 2)
      if (n % 3 != 0) series += std::pow(harmonic_amplitude(p, n) / n, 2);
    // |b_n| ≤ 4(2d + 1)/(nπ): the tail is below (4(2d+1)/π)² Σ_{n > n_max} n⁻⁴ < that/(3 n_max³).
    const double d = static_cast<double>(p.angles.size());
    const double tail = std::pow(4 * (2 * d + 1) / kPi, 2) / (3 * std::pow(n_max, 3.0));
    const double closed = harmonic_flux_squared(p.angles);
    EXPECT_GE(closed, series - 1e-15);
    EXPECT_LE(closed, series + tail + 1e-15);
  }
}

TEST(Opp, GradientAndHessianMatchDifferences) {
  const std::vector<double> a{0.15, 0.4, 0.7, 1.1, 1.3};
  const std::size_t d = a.size();
  std::vector<double> g(d), h(d * d), g2(d);
  harmonic_flux_squared(a, g.data(), h.data());
  const double step = 1e-6;
  for (std::size_t i = 0; i < d; ++i) {
    std::vector<double> up = a, down = a;
    up[i] += step;
    down[i] -= step;
    EXPECT_NEAR(g[i], (harmonic_flux_squared(up) - harmonic_flux_squared(down)) / (2 * step), 1e-7);
    std::vector<double> gu(d), gd(d);
    harmonic_flux_squared(up, gu.data(), nullptr);
    harmonic_flux_squared(down, gd.data(), nullptr);
    for (std::size_t j = 0; j < d; ++j)
      EXPECT_NEAR(h[i * d + j], (gu[j] - gd[j]) / (2 * step), 1e-6);
  }
}

TEST(Opp, PulseNumberCountsDeviceCyclesPerPeriod) {
  // N = 2d + 1: 4d + 2 level changes of a leg per fundamental period, two per device cycle.
  const PulsePattern p{1, {0.2, 0.5, 0.9, 1.3}};
  const int samples = 1 << 16;
  int changes = 0;
  for (int k = 0; k < samples; ++k)
    changes += pole(p, 2 * kPi * (k + 0.5) / samples) != pole(p, 2 * kPi * (k + 1.5) / samples);
  EXPECT_EQ(changes, 4 * 4 + 2);
  EXPECT_EQ(changes / 2, pulse_number(4));
}

TEST(Opp, TableAnglesSatisfyTheConstraintsAndGiveTheirM) {
  const auto entries = opp_table_entries();
  ASSERT_FALSE(entries.empty()) << "regenerate with tools/update_opp_table.sh";
  int most = 0;
  for (const OppTableEntry& e : entries) {
    most = std::max(most, e.switching_angles);
    const PulsePattern p = opp_table_pattern(e);
    ASSERT_EQ(static_cast<int>(p.angles.size()), e.switching_angles);
    EXPECT_TRUE(p.first_level == 1 || p.first_level == -1);
    EXPECT_GE(p.angles.front(), 0.0);
    EXPECT_LE(p.angles.back(), kPi / 2);
    for (std::size_t i = 1; i < p.angles.size(); ++i) EXPECT_LE(p.angles[i - 1], p.angles[i]);
    EXPECT_NEAR(modulation_index(p), e.modulation_index, 1e-9) << "d " << e.switching_angles;
    EXPECT_NEAR(flux_distortion(p), e.flux_distortion, 1e-12);
  }
  EXPECT_GE(most, 30);
}

// The multi-start again, for a few d over the table's whole m grid (the continuation needs the
// grid), seeded with the table's own d - 1 row: it must find the committed σ.
TEST(Opp, OptimiserReproducesTheTableSample) {
  std::vector<double> grid;
  for (const OppTableEntry& e : opp_table_entries())
    if (e.switching_angles == 1) grid.push_back(e.modulation_index);
  ASSERT_GE(grid.size(), 10u);
  OppSolver solver;
  for (int d : {1, 2, 5}) {
    std::vector<OppSolution> fewer;
    if (d > 1)
      for (double m : grid) fewer.push_back({opp_table_pattern(*table_entry(d - 1, m)), 0.0});
    for (OppSolution& f : fewer) f.flux_distortion = flux_distortion(f.pattern);
    const std::vector<OppSolution> found = optimal_pulse_patterns(d, grid, fewer, solver);
    for (std::size_t j = 0; j < grid.size(); ++j) {
      const OppTableEntry* e = table_entry(d, grid[j]);
      ASSERT_NE(e, nullptr);
      EXPECT_NEAR(found[j].flux_distortion, e->flux_distortion, 1e-7 * e->flux_distortion)
          << "d " << d << ", m " << grid[j];
    }
  }
}

TEST(Opp, LookupIsTheTableFloorAndRefusesOutsideItsDomain) {
  const OppTableEntry* e = table_entry(5, 0.5);
  ASSERT_NE(e, nullptr);
  EXPECT_LE(opp_harmonic_flux(0.5, 11), e->flux_distortion + 1e-15);
  // Between pulse numbers: between the neighbours, and non-increasing in N.
  double last = opp_harmonic_flux(0.5, 3);
  for (double n = 3.25; n <= 80; n += 0.25) {
    const double s = opp_harmonic_flux(0.5, n);
    EXPECT_LE(s, last + 1e-15) << n;
    last = s;
  }
  EXPECT_TRUE(std::isnan(opp_harmonic_flux(0.5, 2.5)));
  EXPECT_TRUE(std::isnan(opp_harmonic_flux(1.3, 11)));
  EXPECT_TRUE(std::isnan(opp_harmonic_flux(0.01, 11)));
  EXPECT_NE(flux_bound_domain_error(false, 0.5, 2.5).find("at least 3"), std::string::npos);
  EXPECT_TRUE(std::isnan(svpwm_harmonic_flux(1.2, 11)));
  EXPECT_EQ(flux_bound_domain_error(true, 0.5, 11), "");
}

// Ideal SVPWM against the OPP at equal device switching frequency: the literature's σ·N of
// SVPWM is 1.07–1.14 × the OPP's at high pulse numbers. Checked at N = 15 and 31 in the middle
// of the linear range; at N ≥ 41 and m < 0.5 the committed table is not that good (docs/opp.md,
// "The optimisation": the multi-start misses the global optimum there).
TEST(Opp, SvpwmIs7To14PercentAboveTheOpp) {
  for (double n : {15.0, 31.0})
    for (double m : {0.5, 0.6}) {
      const double ratio = svpwm_harmonic_flux(m, n) / opp_harmonic_flux(m, n);
      EXPECT_GE(ratio, 1.07) << "N " << n << ", m " << m;
      EXPECT_LE(ratio, 1.14) << "N " << n << ", m " << m;
    }
}

TEST(Opp, HarmonicCurrentBoundMatchesAnInductorSimulation) {
  const double vdc = 600, f1 = 50, L = 4e-3;
  for (auto [d, m] : {std::pair{3, 0.5}, std::pair{8, 1.0}, std::pair{15, 0.3}}) {
    const OppTableEntry* e = table_entry(d, m);
    ASSERT_NE(e, nullptr);
    const PulsePattern p = opp_table_pattern(*e);
    const double simulated = simulated_harmonic_current(
        [&](int leg, double theta) { return pole(p, theta - leg * 2 * kPi / 3); }, vdc, f1, L,
        1 << 21);
    const double bound = harmonic_current_rms(e->flux_distortion, vdc, 2 * kPi * f1, L);
    EXPECT_NEAR(bound, simulated, 2e-3 * simulated) << "d " << d << ", m " << m;
    EXPECT_LE(opp_harmonic_current(m, pulse_number(d), vdc, 2 * kPi * f1, L), bound * (1 + 1e-12));
  }
}

TEST(Opp, SvpwmHarmonicCurrentMatchesAnInductorSimulation) {
  const double vdc = 600, f1 = 20, L = 4e-3;
  for (auto [n, m] : {std::pair{9, 0.6}, std::pair{31, 1.0}, std::pair{50, 0.3}}) {
    // Naturally sampled SVPWM, written here from its definition: the min-max zero sequence on
    // the three sines, compared with one triangle (zero at θ = 0, rising) sample by sample.
    const auto leg_voltage = [m = m, n = n](int leg, double theta) {
      double r[3];
      for (int k = 0; k < 3; ++k) r[k] = m * std::sin(theta - k * 2 * kPi / 3);
      const double zero = -(std::max({r[0], r[1], r[2]}) + std::min({r[0], r[1], r[2]})) / 2;
      double phase = std::fmod(theta * n / (2 * kPi), 1.0);
      const double carrier =
          phase < 0.25 ? 4 * phase : (phase < 0.75 ? 2 - 4 * phase : 4 * phase - 4);
      return r[leg] + zero > carrier ? 1.0 : -1.0;
    };
    const double simulated = simulated_harmonic_current(leg_voltage, vdc, f1, L, 1 << 22);
    const double bound = svpwm_harmonic_current(m, n, vdc, 2 * kPi * f1, L);
    EXPECT_NEAR(bound, simulated, 3e-3 * simulated) << "N " << n << ", m " << m;
  }
}

}  // namespace
