#pragma once
/// @file
/// The converter concept: the switch states a controller chooses among, the primary voltage of
/// each, how switchings are counted, which transitions are forbidden, and any state of the
/// converter's own (a neutral-point voltage). Parameters apart from state, as for machines.
/// Reference model: TwoLevelConverter (two_level_converter.hpp, eqs 8-10, Table 1).

#include <concepts>
#include <cstdint>

#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/model/lim_state.hpp"

namespace enmpc {

/// A converter model C<Scalar>:
///  - kStateCount switch states, indexed 0..kStateCount-1 (SwitchIndex), kLegs legs;
///  - voltage(u, s): primary voltage [V] (alpha-beta) of switch state u in converter state s;
///  - transitions(from, to): the switchings counted for the change (Table 1 for two levels);
///  - allowed(from, to): false for a transition that is forbidden as a hard constraint;
///  - leg_level(u, leg): the leg's output level (0/1 for two levels, -1/0/+1 for three);
///  - advance(s, u, i, dt): the converter's own state after dt [s] with switch state u held and
///    phase currents i [A] (a dc-link neutral point; nothing for two levels);
///  - kInitialState: the switch state at start-up.
template <typename C>
concept Converter = requires(const C c, const typename C::State s, SwitchIndex u,
                             ThreePhase<typename C::Scalar> i, typename C::Scalar dt, int leg) {
  typename C::Scalar;
  typename C::Parameters;
  typename C::State;
  { C::kName } -> std::convertible_to<const char*>;
  { C::kStateCount } -> std::convertible_to<int>;
  { C::kLegs } -> std::convertible_to<int>;
  { C::kInitialState } -> std::convertible_to<SwitchIndex>;
  { c.parameters() } -> std::same_as<const typename C::Parameters&>;
  { c.voltage(u, s) } -> std::same_as<AlphaBeta<typename C::Scalar>>;
  { c.transitions(u, u) } -> std::same_as<int>;
  { c.allowed(u, u) } -> std::same_as<bool>;
  { c.leg_level(u, leg) } -> std::same_as<int>;
  { c.advance(s, u, i, dt) } -> std::same_as<typename C::State>;
};

/// Eq (9)'s scale against physical volts (docs/model.md): eq (9) maps the switch states to
/// alpha-beta voltages 3/2 times the amplitude-invariant Clarke transform of pole voltages
/// +-Vdc/2, so its Vdc is the amplitude of an active vector. A machine drawing
/// p = (3/2) v.i from those voltages is fed power-consistently by a dc link of
/// (3/2) Vdc physical volts: every converter voltage of the code (Vdc, pole voltages, v_np) is
/// on eq (9)'s scale, its physical value is kPhysicalPerEq9 times it [-].
template <typename Scalar>
inline constexpr Scalar kPhysicalPerEq9 = Scalar(1.5);

/// A converter that accounts for its dc side (the energy balance, docs/model.md):
///  - link_voltage(): the physical dc-link voltage [V], (3/2) Vdc;
///  - dc_link_current(u, s, i): the current the dc source delivers into the converter [A] in
///    switch state u with phase currents i [A], so the source delivers link_voltage() x it;
///  - capacitor_energy(s): energy stored in the dc-link capacitors that varies with s [J]
///    (0 for a stiff link without capacitor state);
///  - conduction_loss(u, i): device conduction loss [W] (device_losses.hpp);
///  - switching_energy(from, to, i): device switching energy [J] of the change with phase
///    currents i [A] at that instant.
template <typename C>
concept HasDcLink = Converter<C> && requires(const C c, const typename C::State s, SwitchIndex u,
                                             ThreePhase<typename C::Scalar> i) {
  { c.link_voltage() } -> std::same_as<typename C::Scalar>;
  { c.dc_link_current(u, s, i) } -> std::same_as<typename C::Scalar>;
  { c.capacitor_energy(s) } -> std::same_as<typename C::Scalar>;
  { c.conduction_loss(u, i) } -> std::same_as<typename C::Scalar>;
  { c.switching_energy(u, u, i) } -> std::same_as<typename C::Scalar>;
};

/// A converter with a dc-link neutral point (a three-level NPC): neutral_point_voltage(s) is
/// the deviation [V] the ENMPC cost balances (generic_search.hpp adds Q_np v_np^2).
template <typename C>
concept HasNeutralPoint = Converter<C> && requires(const C c, const typename C::State s) {
  { c.neutral_point_voltage(s) } -> std::same_as<typename C::Scalar>;
};

}  // namespace enmpc
