#pragma once
// A two-level pulse pattern with quarter- and half-wave symmetry (docs/opp.md): the pole
// voltage u(θ) in units of Vdc/2 is ±1, odd (u(-θ) = -u(θ)), symmetric about π/2
// (u(π - θ) = u(θ)) and half-wave antisymmetric (u(θ + π) = -u(θ)). It is fixed by its level on
// (0, α1) and the switching angles 0 < α1 < … < αd < π/2 of one quarter period, at each of
// which the level toggles.

#include <vector>

namespace enmpc::sim::opp {

struct PulsePattern {
  int first_level = 1;         // u on (0, α1): +1 or -1
  std::vector<double> angles;  // α1 … αd [rad], ascending, in [0, π/2]
};

// The pulse number N = f_sw / f1 of d switching angles per quarter period: per fundamental
// period a leg switches at the 4d angles and at θ = 0 and π (where the odd symmetry makes the
// level change), 4d + 2 transitions, so each device turns on and off 2d + 1 times.
constexpr int pulse_number(int switching_angles) {
  return 2 * switching_angles + 1;
}

// The pole voltage's sine coefficient b_n (u = Σ b_n sin nθ, odd n) in units of Vdc/2:
// b_n = 4/(nπ) · first_level · (1 + 2 Σ_i (-1)^i cos nα_i).
double harmonic_amplitude(const PulsePattern& pattern, int n);

// The modulation index m = b_1 (six-step: 4/π).
inline double modulation_index(const PulsePattern& pattern) {
  return harmonic_amplitude(pattern, 1);
}

}  // namespace enmpc::sim::opp
