#pragma once
/// @file
/// Forward Euler (the controller's prediction, Section II-A) and classical RK4 (the plant) for
/// any Machine. For the LIM they evaluate the expressions of lim_dynamics.hpp's euler_step and
/// rk4_step in the same order, so the results agree bit for bit.

#include <array>

#include "enmpc/model/machine.hpp"

namespace enmpc {

/// One forward-Euler step of length dt [s]: x + dt f(x, V, load).
template <Machine M>
constexpr typename M::State euler_step(const M& machine, const typename M::State& x,
                                       AlphaBeta<typename M::Scalar> voltage,
                                       typename M::Scalar load, typename M::Scalar dt) {
  using S = typename M::State;
  const auto a = x.to_array();
  const auto d = machine.derivative(x, voltage, load).to_array();
  std::array<typename M::Scalar, S::kSize> next{};
  for (int i = 0; i < S::kSize; ++i) next[i] = a[i] + dt * d[i];
  return S::from_array(next);
}

/// One classical fourth-order Runge-Kutta step of length dt [s] with V and load held.
template <Machine M>
constexpr typename M::State rk4_step(const M& machine, const typename M::State& x,
                                     AlphaBeta<typename M::Scalar> voltage, typename M::Scalar load,
                                     typename M::Scalar dt) {
  using Scalar = typename M::Scalar;
  using S = typename M::State;
  constexpr int n = S::kSize;
  const Scalar half = dt / Scalar(2);
  const auto shifted = [](const std::array<Scalar, n>& a, const std::array<Scalar, n>& d,
                          Scalar h) {
    std::array<Scalar, n> out{};
    for (int i = 0; i < n; ++i) out[i] = a[i] + h * d[i];
    return S::from_array(out);
  };
  const auto a = x.to_array();
  const auto k1 = machine.derivative(x, voltage, load).to_array();
  const auto k2 = machine.derivative(shifted(a, k1, half), voltage, load).to_array();
  const auto k3 = machine.derivative(shifted(a, k2, half), voltage, load).to_array();
  const auto k4 = machine.derivative(shifted(a, k3, dt), voltage, load).to_array();
  const Scalar sixth = dt / Scalar(6);
  std::array<Scalar, n> next{};
  for (int i = 0; i < n; ++i) next[i] = a[i] + sixth * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return S::from_array(next);
}

}  // namespace enmpc
