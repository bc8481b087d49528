#pragma once
// The harmonic flux of a quarter- and half-wave symmetric two-level pattern, summed over every
// harmonic exactly (docs/opp.md). With b_n = 4/(nπ)·f·c_n, c_n = Σ_k w_k cos nα_k (α_0 = 0,
// w_0 = 1, w_k = 2(-1)^k), the squared harmonic flux of the line-to-neutral voltage
//   J = Σ_{n ≥ 5, gcd(n, 6) = 1} (b_n / n)²   [(Vdc/2 / ω1)²]
// (even harmonics vanish by half-wave symmetry, triplen ones in the line-to-neutral voltage of
// a star-connected load) becomes, with cos a cos b = (cos(a-b) + cos(a+b))/2,
//   J = 8/π² Σ_{k,l} w_k w_l [S(α_k - α_l) + S(α_k + α_l)],  S(x) = Σ_{n ≥ 5, gcd(n,6)=1}
//   cos(nx)/n⁴,
// and S has a closed form: Σ_{n≥1} cos(nx)/n⁴ is a Bernoulli polynomial of x, and the sum over
// n coprime to 6 follows by inclusion-exclusion over the multiples of 2, 3 and 6.

#include <vector>

#include "pulse_pattern.hpp"

namespace enmpc::sim::opp {

// S(x), S'(x), S''(x): Σ over n ≥ 5 coprime to 6 of cos(nx)/n⁴ and its derivatives.
double flux_kernel(double x);
double flux_kernel_slope(double x);
double flux_kernel_curvature(double x);

// J of the switching angles (the first level does not change it) [(Vdc/2 / ω1)²].
double harmonic_flux_squared(const std::vector<double>& angles);
// J, its gradient (size d) and, if `hessian` is not null, its Hessian (d × d, row-major).
double harmonic_flux_squared(const std::vector<double>& angles, double* gradient, double* hessian);

// The harmonic flux distortion σ = sqrt(J) / (4/π): the harmonic flux (rms) per unit of the
// fundamental flux (rms) of six-step operation, so six-step's own σ = 4.64 %.
double flux_distortion(const PulsePattern& pattern);

constexpr double kSixStepFundamental = 1.2732395447351628;  // 4/π, b_1 of six-step

}  // namespace enmpc::sim::opp
