#pragma once
/// @file
/// The machine concept: what the search, the estimators, the baselines and the simulator need
/// to know of a motor. Parameters are apart from state (Drake's System/Context split): a
/// machine object holds only what its parameters fix (coefficients), configure() retunes it
/// online, and every call takes the state explicitly.
///
/// A model is a class template M<Scalar>, instantiated for double (plant, host controller) and
/// float (microcontroller). Reference models: LimMachine (lim_machine.hpp, eqs 1-7).

#include <array>
#include <concepts>

#include "enmpc/model/lim_state.hpp"
#include "enmpc/model/power_flows.hpp"

namespace enmpc {

/// A state of kSize components with componentwise access for the generic integrators.
template <typename S, typename Scalar>
concept MachineStateOf = requires(const S s, std::array<Scalar, S::kSize> a) {
  { S::kSize } -> std::convertible_to<int>;
  { s.to_array() } -> std::same_as<std::array<Scalar, S::kSize>>;
  { S::from_array(a) } -> std::same_as<S>;
  { s.is_finite() } -> std::same_as<bool>;
};

/// A machine model:
///  - derivative(x, V, load): dx/dt for primary voltage V [V] (alpha-beta) and load force [N]
///    or torque [N m];
///  - speed(x): the controlled speed, mover [m/s] or mechanical shaft [rad/s];
///  - thrust(x): electromagnetic force [N] or torque [N m];
///  - primary_current(x): stator / primary current [A] (alpha-beta), what a drive measures;
///  - flux(x): the flux the estimators estimate [Wb] (secondary flux of an induction machine,
///    stator flux of a PMSM);
///  - current_magnitude(x), flux_magnitude(x): the limited quantities, checked against the
///    drive's limits (kFluxLimited false: the flux limit does not apply, e.g. a PMSM).
template <typename M>
concept Machine = requires(const M m, const typename M::State x, typename M::Scalar load,
                           AlphaBeta<typename M::Scalar> voltage, const typename M::Parameters p) {
  typename M::Scalar;
  typename M::Parameters;
  typename M::State;
  requires MachineStateOf<typename M::State, typename M::Scalar>;
  { M::kName } -> std::convertible_to<const char*>;
  { M::kFluxLimited } -> std::convertible_to<bool>;
  { m.parameters() } -> std::same_as<const typename M::Parameters&>;
  { m.derivative(x, voltage, load) } -> std::same_as<typename M::State>;
  { m.speed(x) } -> std::same_as<typename M::Scalar>;
  { m.thrust(x) } -> std::same_as<typename M::Scalar>;
  { m.primary_current(x) } -> std::same_as<AlphaBeta<typename M::Scalar>>;
  { m.flux(x) } -> std::same_as<AlphaBeta<typename M::Scalar>>;
  { m.current_magnitude(x) } -> std::same_as<typename M::Scalar>;
  { m.flux_magnitude(x) } -> std::same_as<typename M::Scalar>;
};

/// A machine that accounts for its power (power_flows.hpp), optional:
///  - power_flows(x, V, load): where the electrical input goes at state x, in physical
///    three-phase watts; power_flows(x, V, load, dx) the same given the derivative dx at x;
///  - magnetic_energy(x): the stored magnetic energy [J] whose time derivative is
///    magnetic_power (a constant magnet energy excluded);
///  - secondary_current(x): secondary / rotor current [A] (alpha-beta), zero for a PMSM.
template <typename M>
concept HasPowerFlows = Machine<M> &&
    requires(const M m, const typename M::State x, typename M::Scalar load,
             AlphaBeta<typename M::Scalar> voltage) {
  { m.power_flows(x, voltage, load) } -> std::same_as<PowerFlows<typename M::Scalar>>;
  { m.power_flows(x, voltage, load, x) } -> std::same_as<PowerFlows<typename M::Scalar>>;
  { m.magnetic_energy(x) } -> std::same_as<typename M::Scalar>;
  { m.secondary_current(x) } -> std::same_as<AlphaBeta<typename M::Scalar>>;
};

}  // namespace enmpc
