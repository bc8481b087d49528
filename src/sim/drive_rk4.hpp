#pragma once
// One classical RK4 sub-step of the plant together with the converter's own state (an NPC's
// neutral point), with an optional observer of the four stages for the energy integrals.
//
// The converter's state enters the machine's voltage (voltage(u, c)) and moves with the phase
// currents (advance()), so the two are integrated as one ODE: a neutral point held over the
// sub-step while the capacitors move would not conserve energy (an error of ~Q^2/(4C) per
// sub-step, docs/model.md). advance(c, u, i, h) must be c + h f(u, i) with f linear in i (the
// NPC's dv_np/dt = -i_np/(3C)), so the RK4 combination of the four stage rates is advance()
// with the combined current. For a converter without state the machine's part is
// integrators.hpp's rk4_step expression for expression (the golden file holds it bit for bit).
//
// The observer gets each stage (machine state, converter state, derivative) with its weight
// dt/6 x (1, 2, 2, 1): the RK4 quadrature of any power along the sub-step, consistent with the
// step itself, so a stored energy's exact difference and the integral of its power agree to
// the step's order.

#include <array>
#include <type_traits>

#include "enmpc/inverter/converter.hpp"
#include "enmpc/model/machine.hpp"

namespace enmpc::sim {

struct NoStageObserver {
  template <class X, class S, class D>
  void operator()(const X&, const S&, const D&, double) const {}
};

template <Machine M, Converter C, class Observer = NoStageObserver>
void drive_rk4_step(const M& machine, const C& converter, SwitchIndex u, typename M::State& x,
                    typename C::State& c, typename M::Scalar load, typename M::Scalar dt,
                    Observer&& observe = {}) {
  using Scalar = typename M::Scalar;
  using S = typename M::State;
  constexpr int n = S::kSize;
  constexpr bool stateful = !std::is_empty_v<typename C::State>;
  const Scalar half = dt / Scalar(2);
  const auto shifted = [](const std::array<Scalar, n>& a, const std::array<Scalar, n>& d,
                          Scalar h) {
    std::array<Scalar, n> out{};
    for (int i = 0; i < n; ++i) out[i] = a[i] + h * d[i];
    return S::from_array(out);
  };
  const auto currents = [&](const S& y) { return to_three_phase(machine.primary_current(y)); };
  const Scalar sixth = dt / Scalar(6);
  const auto a = x.to_array();
  const typename C::State c1 = c;
  const S k1 = machine.derivative(x, converter.voltage(u, c1), load);
  observe(x, c1, k1, double(sixth));
  const S y2 = shifted(a, k1.to_array(), half);
  const typename C::State c2 = stateful ? converter.advance(c, u, currents(x), half) : c;
  const S k2 = machine.derivative(y2, converter.voltage(u, c2), load);
  observe(y2, c2, k2, double(2 * sixth));
  const S y3 = shifted(a, k2.to_array(), half);
  const typename C::State c3 = stateful ? converter.advance(c, u, currents(y2), half) : c;
  const S k3 = machine.derivative(y3, converter.voltage(u, c3), load);
  observe(y3, c3, k3, double(2 * sixth));
  const S y4 = shifted(a, k3.to_array(), dt);
  const typename C::State c4 = stateful ? converter.advance(c, u, currents(y3), dt) : c;
  const S k4 = machine.derivative(y4, converter.voltage(u, c4), load);
  observe(y4, c4, k4, double(sixth));
  if constexpr (stateful) {
    const ThreePhase<Scalar> i1 = currents(x), i2 = currents(y2), i3 = currents(y3),
                             i4 = currents(y4);
    const auto combined = [](Scalar p, Scalar q, Scalar r, Scalar s) {
      return (p + 2 * q + 2 * r + s) / Scalar(6);
    };
    c = converter.advance(c, u,
                          {combined(i1.a, i2.a, i3.a, i4.a), combined(i1.b, i2.b, i3.b, i4.b),
                           combined(i1.c, i2.c, i3.c, i4.c)},
                          dt);
  }
  const auto d1 = k1.to_array(), d2 = k2.to_array(), d3 = k3.to_array(), d4 = k4.to_array();
  std::array<Scalar, n> next{};
  for (int i = 0; i < n; ++i) next[i] = a[i] + sixth * (d1[i] + 2 * d2[i] + 2 * d3[i] + d4[i]);
  x = S::from_array(next);
}

}  // namespace enmpc::sim
