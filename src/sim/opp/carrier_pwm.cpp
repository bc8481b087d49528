#include "carrier_pwm.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace enmpc::sim::opp {
namespace {
constexpr double kPi = std::numbers::pi;
}

double carrier_reference(CarrierReference kind, double m, double shift, double theta) {
  const double a = m * std::sin(theta - shift);
  if (kind == CarrierReference::kSine) return a;
  double high = a, low = a;
  for (int k = 1; k < 3; ++k) {
    const double other = m * std::sin(theta - shift - k * 2 * kPi / 3);
    high = std::max(high, other);
    low = std::min(low, other);
  }
  return a - (high + low) / 2;  // min-max injection: the SVPWM of the six sectors
}

double carrier_value(double carrier_ratio, int polarity, double theta) {
  double phase = std::fmod(theta * carrier_ratio / (2 * kPi), 1.0);
  if (phase < 0) phase += 1.0;
  const double triangle = phase < 0.25 ? 4 * phase : (phase < 0.75 ? 2 - 4 * phase : 4 * phase - 4);
  return polarity * triangle;
}

std::vector<double> carrier_crossings(CarrierReference kind, double m, double shift,
                                      double carrier_ratio, int polarity, double theta_begin,
                                      double theta_end) {
  const auto difference = [&](double theta) {
    return carrier_reference(kind, m, shift, theta) - carrier_value(carrier_ratio, polarity, theta);
  };
  std::vector<double> roots;
  // The carrier's linear pieces end at its extremes (2j + 1)π/(2N).
  const double piece = kPi / carrier_ratio;
  std::vector<double> edges{theta_begin};
  for (double e = std::ceil((theta_begin - piece / 2) / piece) * piece + piece / 2; e < theta_end;
       e += piece)
    if (e > theta_begin) edges.push_back(e);
  edges.push_back(theta_end);
  constexpr int kSplits = 8;
  for (std::size_t i = 0; i + 1 < edges.size(); ++i)
    for (int s = 0; s < kSplits; ++s) {
      double a = edges[i] + (edges[i + 1] - edges[i]) * s / kSplits;
      double b = edges[i] + (edges[i + 1] - edges[i]) * (s + 1) / kSplits;
      double fa = difference(a), fb = difference(b);
      if (fb == 0) {  // a root on a split point: once, and not at the window's end
        if (b < theta_end) roots.push_back(b);
        continue;
      }
      if (fa == 0 || (fa < 0) == (fb < 0)) continue;
      for (int it = 0; it < 200 && b - a > 1e-15; ++it) {
        const double c = 0.5 * (a + b), fc = difference(c);
        if ((fc < 0) == (fa < 0)) {
          a = c;
          fa = fc;
        } else {
          b = c;
        }
      }
      roots.push_back(0.5 * (a + b));
    }
  return roots;
}

}  // namespace enmpc::sim::opp
