#include "svpwm_flux.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "carrier_pwm.hpp"
#include "harmonic_flux.hpp"

namespace enmpc::sim::opp {

double svpwm_flux_distortion(double m, int carrier_ratio) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTwoPi = 2 * kPi;
  const auto kind = CarrierReference::kSpaceVector;
  std::vector<double> edges{0.0, kTwoPi};
  for (int leg = 0; leg < 3; ++leg) {
    const std::vector<double> roots =
        carrier_crossings(kind, m, leg * kTwoPi / 3, carrier_ratio, 1, 0.0, kTwoPi);
    edges.insert(edges.end(), roots.begin(), roots.end());
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  // v_a on every segment, its level read at the segment's midpoint.
  std::vector<double> level(edges.size() - 1);
  double dc = 0;
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    const double mid = 0.5 * (edges[k] + edges[k + 1]);
    double pole[3];
    for (int leg = 0; leg < 3; ++leg)
      pole[leg] =
          carrier_reference(kind, m, leg * kTwoPi / 3, mid) > carrier_value(carrier_ratio, 1, mid)
              ? 1.0
              : -1.0;
    level[k] = pole[0] - (pole[0] + pole[1] + pole[2]) / 3;
    dc += level[k] * (edges[k + 1] - edges[k]);
  }
  dc /= kTwoPi;
  // ψ(θ) = ∫_0^θ (v - dc): ∫ψ, ∫ψ² per linear segment, and v's fundamental (cos and sin parts).
  double psi = 0, integral = 0, square = 0, cos_part = 0, sin_part = 0;
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    const double h = edges[k + 1] - edges[k], slope = level[k] - dc;
    const double end = psi + slope * h;
    integral += 0.5 * (psi + end) * h;
    square += (psi * psi + psi * end + end * end) * h / 3;
    cos_part += level[k] * (std::sin(edges[k + 1]) - std::sin(edges[k])) / kPi;
    sin_part += level[k] * (std::cos(edges[k]) - std::cos(edges[k + 1])) / kPi;
    psi = end;
  }
  const double mean = integral / kTwoPi;
  // The flux's fundamental has v's amplitude (∫ of a unit-frequency wave): its mean square is
  // half the square of that amplitude.
  const double harmonic_mean_square =
      square / kTwoPi - mean * mean - 0.5 * (cos_part * cos_part + sin_part * sin_part);
  // Σ (u_n/n)² = 2 · mean square; σ = sqrt of that per unit of 4/π.
  return std::sqrt(std::max(0.0, 2 * harmonic_mean_square)) / kSixStepFundamental;
}

}  // namespace enmpc::sim::opp
