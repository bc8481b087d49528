#pragma once
// Independent integrators for the machine tests: an RK4 whose voltage is a function of time
// (the plant's rk4_step holds it), and an adaptive Dormand-Prince RK45 with tight tolerances,
// both over Machine::derivative only.

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <utility>

#include "enmpc/model/machine.hpp"

namespace enmpc::test {

template <typename M, typename VoltageOfTime>
typename M::State rk4_time_varying(const M& machine, typename M::State x, VoltageOfTime voltage,
                                   double load, double t0, double t1, double dt) {
  using S = typename M::State;
  constexpr int n = S::kSize;
  const auto add = [](const std::array<double, n>& a, const std::array<double, n>& d, double h) {
    std::array<double, n> out{};
    for (int i = 0; i < n; ++i) out[i] = a[i] + h * d[i];
    return S::from_array(out);
  };
  const int steps = int(std::ceil((t1 - t0) / dt - 1e-9));
  const double h = (t1 - t0) / steps;
  for (int k = 0; k < steps; ++k) {
    const double t = t0 + k * h;
    const auto a = x.to_array();
    const auto k1 = machine.derivative(x, voltage(t), load).to_array();
    const auto k2 = machine.derivative(add(a, k1, h / 2), voltage(t + h / 2), load).to_array();
    const auto k3 = machine.derivative(add(a, k2, h / 2), voltage(t + h / 2), load).to_array();
    const auto k4 = machine.derivative(add(a, k3, h), voltage(t + h), load).to_array();
    std::array<double, n> next{};
    for (int i = 0; i < n; ++i) next[i] = a[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    x = S::from_array(next);
  }
  return x;
}

/// Dormand-Prince 5(4) with error control (Hairer, Norsett & Wanner, Solving ODEs I, II.5),
/// voltage and load held, from t = 0 to `duration` [s]; relative and absolute tolerance `tol`.
template <typename M>
typename M::State dopri45(const M& machine, typename M::State x, AlphaBeta<double> voltage,
                          double load, double duration, double tol = 1e-11) {
  using S = typename M::State;
  constexpr int n = S::kSize;
  using Vec = std::array<double, n>;
  static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  static constexpr double a21 = 1.0 / 5;
  static constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  static constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  static constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                          a54 = -212.0 / 729;
  static constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                          a64 = 49.0 / 176, a65 = -5103.0 / 18656;
  static constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                          b6 = 11.0 / 84;
  static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                          e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
  (void)c2, (void)c3, (void)c4, (void)c5;
  const auto f = [&](const Vec& y) {
    return machine.derivative(S::from_array(y), voltage, load).to_array();
  };
  const auto comb = [](const Vec& y, double h,
                       std::initializer_list<std::pair<double, Vec>> terms) {
    Vec out = y;
    for (const auto& [c, k] : terms)
      for (int i = 0; i < n; ++i) out[i] += h * c * k[i];
    return out;
  };
  Vec y = x.to_array();
  double t = 0, h = std::min(duration, 1e-6);
  Vec k1 = f(y);
  while (t < duration) {
    if (t + h > duration) h = duration - t;
    const Vec k2 = f(comb(y, h, {{a21, k1}}));
    const Vec k3 = f(comb(y, h, {{a31, k1}, {a32, k2}}));
    const Vec k4 = f(comb(y, h, {{a41, k1}, {a42, k2}, {a43, k3}}));
    const Vec k5 = f(comb(y, h, {{a51, k1}, {a52, k2}, {a53, k3}, {a54, k4}}));
    const Vec k6 = f(comb(y, h, {{a61, k1}, {a62, k2}, {a63, k3}, {a64, k4}, {a65, k5}}));
    const Vec y5 = comb(y, h, {{b1, k1}, {b3, k3}, {b4, k4}, {b5, k5}, {b6, k6}});
    const Vec k7 = f(y5);
    double err = 0;
    for (int i = 0; i < n; ++i) {
      const double e =
          h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
      const double scale = tol + tol * std::max(std::fabs(y[i]), std::fabs(y5[i]));
      err = std::max(err, std::fabs(e) / scale);
    }
    if (err <= 1) {
      t += h;
      y = y5;
      k1 = k7;  // first same as last
    }
    h *= std::clamp(0.9 * std::pow(std::max(err, 1e-10), -0.2), 0.2, 5.0);
  }
  return S::from_array(y);
}

}  // namespace enmpc::test
