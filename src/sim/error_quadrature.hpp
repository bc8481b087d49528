#pragma once
// The speed error between the control instants (docs/metrics.md "Continuous-time
// error"): the integral of (v - w)^2 over a control period, from the plant's RK4 sub-step
// states, and the largest |v - w| at those points. Streaming, no storage: the closed loop hands
// each sub-step point over as it is produced.
//
// Quadrature: over each segment of constant switching (n equal sub-steps of dt), composite
// Simpson on the n + 1 points when n is even; when n is odd and >= 3, Simpson over the first
// n - 3 intervals and Simpson's 3/8 rule over the last three; the trapezoid when n = 1. All of
// them are exact for a cubic integrand, so for a speed error linear in time (a quadratic
// (v - w)^2), except the trapezoid (error -dt^3/12 (e^2)''). A segment starts afresh at each
// switching instant, where v has a kink. All weights are positive, so the integral is >= 0.

#include <algorithm>
#include <cmath>

namespace enmpc::sim {

// Weight of point j (0..n) of n equal intervals, in units of the interval length.
constexpr double quadrature_weight(int j, int n) {
  if (n == 1) return 0.5;
  const int simpson = n % 2 == 0 ? n : n - 3;  // intervals under composite Simpson
  double w = 0;
  if (j <= simpson && simpson > 0) {
    if (j == 0 || j == simpson) {
      w += 1.0 / 3.0;
    } else {
      w += j % 2 == 1 ? 4.0 / 3.0 : 2.0 / 3.0;
    }
  }
  if (simpson < n && j >= simpson) w += (j == simpson || j == n) ? 3.0 / 8.0 : 9.0 / 8.0;
  return w;
}

// One control period's continuous-time error and primary current, accumulated point by point.
struct PeriodIntegrals {
  double sum_sq = 0;      // integral of (v - w)^2 over the period so far [(m/s)^2 s]
  double peak = 0;        // largest |v - w| at any point so far [m/s]
  double current_sq = 0;  // integral of |i_s|^2 over the period so far [A^2 s]

  void reset() { *this = {}; }
  // Point j of a segment of n intervals of length dt [s], with speed error e = v - w [m/s].
  void add(double e, int j, int n, double dt) {
    sum_sq += quadrature_weight(j, n) * dt * e * e;
    peak = std::max(peak, std::abs(e));
  }
  // The same with the primary current's magnitude |i_s| [A] at the point.
  void add(double e, double current, int j, int n, double dt) {
    add(e, j, n, dt);
    current_sq += quadrature_weight(j, n) * dt * current * current;
  }
};

}  // namespace enmpc::sim
