#include "pulse_pattern.hpp"

#include <cmath>
#include <numbers>

namespace enmpc::sim::opp {

double harmonic_amplitude(const PulsePattern& pattern, int n) {
  double sum = 1.0;
  double sign = -1.0;  // (-1)^i
  for (double alpha : pattern.angles) {
    sum += 2.0 * sign * std::cos(n * alpha);
    sign = -sign;
  }
  return 4.0 / (n * std::numbers::pi) * pattern.first_level * sum;
}

}  // namespace enmpc::sim::opp
