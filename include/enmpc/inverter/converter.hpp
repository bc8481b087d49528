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

/// A converter with a dc-link neutral point (a three-level NPC): neutral_point_voltage(s) is
/// the deviation [V] the ENMPC cost balances (generic_search.hpp adds Q_np v_np^2).
template <typename C>
concept HasNeutralPoint = Converter<C> && requires(const C c, const typename C::State s) {
  { c.neutral_point_voltage(s) } -> std::same_as<typename C::Scalar>;
};

}  // namespace enmpc
