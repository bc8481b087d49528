#pragma once
/// @file
/// Where a machine's electrical input power goes at one instant, in physical three-phase watts
/// (docs/model.md states the alpha-beta convention): the energy balance of the whole drive and
/// the loss figures of docs/metrics.md are built on it.

namespace enmpc {

template <typename Scalar>
struct PowerFlows {
  Scalar electrical_input{};   ///< p = sum over the phases of v_x i_x [W]
  Scalar stator_copper{};      ///< primary copper loss [W]
  Scalar secondary_copper{};   ///< secondary (reaction plate, rotor) copper loss [W]
  Scalar other_loss{};         ///< any further loss the model has (end-effect eddy currents) [W]
  Scalar magnetic_power{};     ///< d/dt of the stored magnetic energy [W]
  Scalar mechanical_output{};  ///< electromagnetic force x speed (torque x shaft speed) [W]
  Scalar friction{};           ///< viscous friction loss, part of mechanical_output [W]
};

}  // namespace enmpc
