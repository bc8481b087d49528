#include "harmonic_flux.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace enmpc::sim::opp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// y = x - π reduced to [-π, π): Σ_{n≥1} cos(nx)/n⁴ = -Σ (-1)^{n+1} cos(ny)/n⁴, and the
// alternating series is η(4) - π²y²/24 + y⁴/48 on |y| ≤ π (integrate Σ (-1)^{n+1} cos(ny)/n² =
// π²/12 - y²/4 twice; η(4) = 7π⁴/720). The form in y keeps the terms below 4.1 in magnitude.
double centred(double x) {
  double y = std::fmod(x, kTwoPi);
  if (y < 0) y += kTwoPi;
  return y - kPi;
}
double cosine_sum(double x) {  // Σ_{n≥1} cos(nx)/n⁴
  const double y = centred(x), y2 = y * y;
  return -(7.0 * kPi * kPi * kPi * kPi / 720.0 - kPi * kPi * y2 / 24.0 + y2 * y2 / 48.0);
}
double cosine_sum_slope(double x) {  // d/dx: -Σ sin(nx)/n³
  const double y = centred(x);
  return kPi * kPi * y / 12.0 - y * y * y / 12.0;
}
double cosine_sum_curvature(double x) {  // d²/dx²: -Σ cos(nx)/n²
  const double y = centred(x);
  return kPi * kPi / 12.0 - y * y / 4.0;
}

}  // namespace

// Inclusion-exclusion: n coprime to 6 = all n, minus the even ones (n = 2j: C(2x)/2⁴), minus
// the odd multiples of 3 (n = 3j, j odd: (C(3x) - C(6x)/2⁴)/3⁴); then without n = 1.
double flux_kernel(double x) {
  return cosine_sum(x) - cosine_sum(2 * x) / 16.0 - cosine_sum(3 * x) / 81.0 +
         cosine_sum(6 * x) / 1296.0 - std::cos(x);
}
double flux_kernel_slope(double x) {
  return cosine_sum_slope(x) - cosine_sum_slope(2 * x) / 8.0 - cosine_sum_slope(3 * x) / 27.0 +
         cosine_sum_slope(6 * x) / 216.0 + std::sin(x);
}
double flux_kernel_curvature(double x) {
  return cosine_sum_curvature(x) - cosine_sum_curvature(2 * x) / 4.0 -
         cosine_sum_curvature(3 * x) / 9.0 + cosine_sum_curvature(6 * x) / 36.0 + std::cos(x);
}

double harmonic_flux_squared(const std::vector<double>& angles) {
  return harmonic_flux_squared(angles, nullptr, nullptr);
}

double harmonic_flux_squared(const std::vector<double>& angles, double* gradient, double* hessian) {
  const int d = static_cast<int>(angles.size());
  const auto alpha = [&](int k) { return k == 0 ? 0.0 : angles[k - 1]; };
  const auto weight = [](int k) { return k == 0 ? 1.0 : (k % 2 == 0 ? 2.0 : -2.0); };
  constexpr double kScale = 8.0 / (kPi * kPi);
  double sum = 0;
  for (int k = 0; k <= d; ++k)
    for (int l = 0; l <= d; ++l)
      sum += weight(k) * weight(l) *
             (flux_kernel(alpha(k) - alpha(l)) + flux_kernel(alpha(k) + alpha(l)));
  if (gradient) {
    // ∂J/∂α_p = 16/π² w_p Σ_l w_l [S'(α_p - α_l) + S'(α_p + α_l)] (S' is odd).
    for (int p = 1; p <= d; ++p) {
      double g = 0;
      for (int l = 0; l <= d; ++l)
        g += weight(l) *
             (flux_kernel_slope(alpha(p) - alpha(l)) + flux_kernel_slope(alpha(p) + alpha(l)));
      gradient[p - 1] = 2 * kScale * weight(p) * g;
    }
  }
  if (hessian) {
    for (int p = 1; p <= d; ++p)
      for (int q = 1; q <= d; ++q) {
        double h = 0;
        if (p == q) {
          for (int l = 0; l <= d; ++l)
            if (l != p)
              h += weight(l) * (flux_kernel_curvature(alpha(p) - alpha(l)) +
                                flux_kernel_curvature(alpha(p) + alpha(l)));
          h += 2 * weight(p) * flux_kernel_curvature(2 * alpha(p));
          h *= weight(p);
        } else {
          h = weight(p) * weight(q) *
              (flux_kernel_curvature(alpha(p) + alpha(q)) -
               flux_kernel_curvature(alpha(p) - alpha(q)));
        }
        hessian[(p - 1) * d + (q - 1)] = 2 * kScale * h;
      }
  }
  return kScale * sum;
}

double flux_distortion(const PulsePattern& pattern) {
  return std::sqrt(std::max(0.0, harmonic_flux_squared(pattern.angles))) / kSixStepFundamental;
}

}  // namespace enmpc::sim::opp
