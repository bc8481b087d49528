#pragma once
/// @file
/// Where a machine's electrical input power goes at one instant, in physical three-phase watts
/// (docs/model.md states the alpha-beta convention): the energy balance of the whole drive and
/// the loss figures of docs/metrics.md are built on it.
///
/// Every alpha-beta quantity is amplitude-invariant (the length of the vector is the amplitude
/// of the balanced phase quantities), so the power of the three phases is
///   p = (3/2) (v_alpha i_alpha + v_beta i_beta),
/// and a machine's terms satisfy, at every instant,
///   electrical_input = stator_copper + secondary_copper + other_loss + magnetic_power
///                      + mechanical_output + quasi_static_gap.

namespace enmpc {

/// (3/2): three-phase power per amplitude-invariant alpha-beta product v.i [-].
template <typename Scalar>
inline constexpr Scalar kThreePhasePower = Scalar(1.5);

template <typename Scalar>
struct PowerFlows {
  Scalar electrical_input{};   ///< p = sum over the phases of v_x i_x [W]
  Scalar stator_copper{};      ///< primary copper loss [W]
  Scalar secondary_copper{};   ///< secondary (reaction plate, rotor) copper loss [W]
  Scalar other_loss{};         ///< any further loss the model has (end-effect eddy currents) [W]
  Scalar magnetic_power{};     ///< d/dt of the stored magnetic energy [W]
  Scalar mechanical_output{};  ///< electromagnetic force x speed (torque x shaft speed) [W]
  Scalar friction{};           ///< viscous friction loss, part of mechanical_output [W]
  /// Power a quasi-static model leaves unaccounted [W]: the end-effect model takes f(Q(v)) as
  /// constant within a derivative, so the stored energy's change with speed,
  /// -(dW/dv)(dv/dt), appears in no equation; 0 for every other machine.
  Scalar quasi_static_gap{};
};

}  // namespace enmpc
