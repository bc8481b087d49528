#pragma once
/// @file
/// Settings of the LIM's controllers (ENMPC with the fast search, DTC, FOC) for the rotary
/// induction machine (induction_machine.hpp), which they control through
/// InductionParameters::as_lim_parameters(): speeds in rad/s, "forces" in N m. The LIM's
/// defaults are tuned for a 2.78 kg mover in m/s; these derive the gains from the machine's data
/// and loop bandwidths the same way foc_params.hpp and dtc.hpp document for the LIM.
/// tests/test_machines.cpp runs each in closed loop on Krause's 3-hp machine; the simulator
/// evaluates them on the machine a run configures (tests/test_machine_statements.cpp).

#include "enmpc/control/dtc.hpp"
#include "enmpc/control/enmpc_params.hpp"
#include "enmpc/control/foc_params.hpp"
#include "enmpc/model/induction_machine.hpp"

namespace enmpc {

/// ENMPC: the trade-off formulation (the simulator's default) with
///  * Q = 1e3 per (rad/s)^2: the LIM's 1e6 per (m/s)^2 lets the speed term swamp the flux term
///    over the 1.8 ms horizon and the machine never magnetises (docs/machines.md);
///  * flux reference `rotor_flux` (0.4 Wb ~ the 3-hp machine's rated rotor flux, 180 V / 377
///    rad/s), limits `flux_max` [Wb] and `current_max` [A].
/// Its prediction model is the machine's InductionParameters::as_lim_parameters().
template <typename Scalar>
constexpr EnmpcParams<Scalar> induction_enmpc_params(Scalar rotor_flux = Scalar(0.4),
                                                     Scalar flux_max = Scalar(0.6),
                                                     Scalar current_max = Scalar(30)) {
  EnmpcParams<Scalar> p = tradeoff_params<Scalar>();
  p.Q = Scalar(1e3);
  p.tradeoff_objective()->flux_reference = rotor_flux;
  p.flux_max = flux_max;
  p.current_max = current_max;
  return p;
}

/// FOC: rotor flux `rotor_flux` [Wb]; current PIs by pole-zero cancellation at 2000 rad/s,
/// Kp = sigma Ls omega_c, Ki = (Rs + (1 - sigma) Ls / Tr) omega_c; speed PI with the double pole
/// of J s^2 + (B + Kp) s + Ki at 200 rad/s, Kp = 2 J 200 - B, Ki = J 200^2; torque limit
/// `torque_max` [N m] (about 3x the 14 N m rated torque), current limit `current_max` [A].
template <typename Scalar>
constexpr FocParams<Scalar> induction_foc_params(const InductionParameters<Scalar>& m, Scalar vdc,
                                                 Scalar rotor_flux = Scalar(0.4),
                                                 Scalar torque_max = Scalar(40),
                                                 Scalar current_max = Scalar(30)) {
  FocParams<Scalar> p;
  p.model = m.as_lim_parameters();
  p.vdc = vdc;
  p.rotor_flux_reference = rotor_flux;
  constexpr Scalar speed_pole = Scalar(200), current_pole = Scalar(2000);  // [rad/s]
  const Scalar kp = Scalar(2) * m.J * speed_pole - m.B;
  p.speed_kp = kp > 0 ? kp : Scalar(0);
  p.speed_ki = m.J * speed_pole * speed_pole;
  p.force_max = torque_max;
  p.current_kp = m.sigma() * m.Ls * current_pole;
  p.current_ki = (m.Rs + (Scalar(1) - m.sigma()) * m.Ls / m.Tr()) * current_pole;
  p.current_max = current_max;
  return p;
}

/// DTC: stator-flux reference `stator_flux` [Wb] (0.45 Wb, under the 0.476 Wb of 180 V at
/// 377 rad/s), flux band +-0.01 Wb, torque band +-1 N m, Ts = 50 us; speed PI with the double
/// pole at 100 rad/s; torque limit `torque_max` [N m]. DTC has no current limit: from an
/// unmagnetised start the flux is built with active vectors and the current peaks at ~90 A on
/// the 3-hp machine (tests/test_machines.cpp).
template <typename Scalar>
constexpr DtcParams<Scalar> induction_dtc_params(const InductionParameters<Scalar>& m, Scalar vdc,
                                                 Scalar stator_flux = Scalar(0.45),
                                                 Scalar torque_max = Scalar(40)) {
  DtcParams<Scalar> p;
  p.model = m.as_lim_parameters();
  p.vdc = vdc;
  p.Ts = Scalar(50e-6);
  p.flux_reference = stator_flux;
  p.flux_band = Scalar(0.01);
  p.force_band = Scalar(1);
  constexpr Scalar speed_pole = Scalar(100);  // [rad/s]
  const Scalar kp = Scalar(2) * m.J * speed_pole - m.B;
  p.speed_kp = kp > 0 ? kp : Scalar(0);
  p.speed_ki = m.J * speed_pole * speed_pole;
  p.force_max = torque_max;
  return p;
}

}  // namespace enmpc
