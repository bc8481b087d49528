#pragma once
/// @file
/// The permanent-magnet synchronous machine (machine "pmsm"), surface (Ld = Lq) or interior
/// (Ld < Lq), in the rotor (d, q) frame, amplitude-invariant (the scaling of eq 9):
///   Ld d i_d/dt = v_d - Rs i_d + omega_e Lq i_q
///   Lq d i_q/dt = v_q - Rs i_q - omega_e (Ld i_d + psi_PM)
///   J d omega_m/dt = T_e - B omega_m - T_L,   T_e = (3/2) p (psi_PM i_q + (Ld - Lq) i_d i_q)
///   d theta_e/dt = omega_e = p omega_m
/// (the textbook permanent-magnet ac machine; the same equations as GEM's
/// PermanentMagnetSynchronousMotor). The voltage
/// arrives in alpha-beta and is turned into (d, q) by the rotor angle theta_e; the current a
/// drive measures and the stator flux the estimators estimate are turned back.
/// No flux limit applies (kFluxLimited = false): the magnet sets the flux; the current limit
/// does.

#include <array>
#include <cmath>
#include <numbers>

#include "enmpc/error.hpp"

#include "enmpc/model/lim_state.hpp"
#include "enmpc/model/machine.hpp"

namespace enmpc {

/// x = (i_d, i_q, omega_m, theta_e).
template <typename Scalar>
struct PmsmState {
  Scalar i_d{};      ///< stator current along the magnet axis [A]
  Scalar i_q{};      ///< stator current 90 deg (electrical) ahead of it [A]
  Scalar omega_m{};  ///< mechanical shaft speed [rad/s]
  /// Electrical rotor angle, d axis from alpha [rad]; not wrapped (the loop may wrap it).
  Scalar theta_e{};

  static constexpr int kSize = 4;
  constexpr std::array<Scalar, kSize> to_array() const { return {i_d, i_q, omega_m, theta_e}; }
  static constexpr PmsmState from_array(const std::array<Scalar, kSize>& a) {
    return {a[0], a[1], a[2], a[3]};
  }
  bool is_finite() const {
    return std::isfinite(i_d) && std::isfinite(i_q) && std::isfinite(omega_m) &&
           std::isfinite(theta_e);
  }
};

/// Data of the machine, SI units, amplitude-invariant. Defaults: the surface-magnet machine of
/// the Modelica Standard Library (Modelica.Electrical.Machines.Utilities.ParameterRecords.
/// SM_PermanentMagnetData: p = 2, 50 Hz, Rs = 0.03 ohm, Lssigma = 0.1/(2 pi 50) H,
/// Lmd = Lmq = 0.3/(2 pi 50) H, open-circuit voltage 112.3 V rms per phase at 50 Hz,
/// Jr = 0.29 kg m^2, no friction; nominal 100 V, 100 A rms per phase). interior_pmsm_parameters()
/// gives an interior machine.
template <typename Scalar>
struct PmsmParameters {
  Scalar Rs = Scalar(0.03);                               ///< stator resistance [ohm]
  Scalar Ld = Scalar(0.4 / (2 * std::numbers::pi * 50));  ///< d inductance [H]
  Scalar Lq = Scalar(0.4 / (2 * std::numbers::pi * 50));  ///< q inductance [H]
  /// Magnet flux linkage, peak per phase [Wb] = sqrt(2) 112.3 V / (2 pi 50 Hz).
  Scalar psi_pm = Scalar(std::numbers::sqrt2 * 112.3 / (2 * std::numbers::pi * 50));
  Scalar pole_pairs = Scalar(2);  ///< p [-]
  Scalar J = Scalar(0.29);        ///< rotor inertia [kg m^2]
  Scalar B = Scalar(0);           ///< viscous friction [N m s]

  constexpr bool surface() const { return Ld == Lq; }

  Error validate() const {
    const Scalar all[] = {Rs, Ld, Lq, psi_pm, pole_pairs, J, B};
    for (Scalar value : all)
      if (!std::isfinite(value)) return Error::kPmsmNotFinite;
    if (!(Rs > 0)) return Error::kPmsmNonPositiveResistance;
    if (!(Ld > 0) || !(Lq > 0)) return Error::kPmsmNonPositiveInductance;
    if (!(psi_pm >= 0)) return Error::kPmsmNegativeMagnetFlux;
    if (!(pole_pairs > 0)) return Error::kPmsmNonPositivePolePairs;
    if (!(J > 0)) return Error::kPmsmNonPositiveInertia;
    if (!(B >= 0)) return Error::kPmsmNegativeFriction;
    return Error::kNone;
  }
};

/// The surface machine of the defaults (Modelica Standard Library SM_PermanentMagnetData).
template <typename Scalar>
constexpr PmsmParameters<Scalar> surface_pmsm_parameters() {
  return PmsmParameters<Scalar>{};
}

/// An interior machine: the default PMSM of gym-electric-motor (GEM,
/// permanent_magnet_synchronous_motor.py, after Brosch, Hanke, Wallscheid & Boecker, IEEE
/// Trans. Power Electron. 2020, doi 10.1109/TPEL.2020.3006779): p = 3, Rs = 18 mOhm,
/// Ld = 0.37 mH, Lq = 1.2 mH, psi_PM = 66 mWb, J = 0.03883 kg m^2 (one GEM version prints
/// 0.3883), nominal 240 A, 300 V DC link, 3000 rpm. No friction given: B = 0.
template <typename Scalar>
constexpr PmsmParameters<Scalar> interior_pmsm_parameters() {
  PmsmParameters<Scalar> p;
  p.Rs = Scalar(18e-3);
  p.Ld = Scalar(0.37e-3);
  p.Lq = Scalar(1.2e-3);
  p.psi_pm = Scalar(66e-3);
  p.pole_pairs = Scalar(3);
  p.J = Scalar(0.03883);
  p.B = Scalar(0);
  return p;
}

template <typename ScalarT>
class PmsmMachine {
 public:
  using Scalar = ScalarT;
  using Parameters = PmsmParameters<Scalar>;
  using State = PmsmState<Scalar>;
  static constexpr const char* kName = "pmsm";
  static constexpr bool kFluxLimited = false;

  PmsmMachine() : PmsmMachine(Parameters{}) {}
  explicit PmsmMachine(const Parameters& p) { configure(p); }
  void configure(const Parameters& p) {
    parameters_ = p;
    inverse_ld_ = Scalar(1) / p.Ld;
    inverse_lq_ = Scalar(1) / p.Lq;
    torque_constant_ = Scalar(1.5) * p.pole_pairs;
  }
  const Parameters& parameters() const { return parameters_; }

  /// dx/dt for stator voltage V [V] (alpha-beta) and load torque T_L [N m].
  State derivative(const State& x, AlphaBeta<Scalar> voltage, Scalar load) const {
    const Parameters& p = parameters_;
    const Scalar c = std::cos(x.theta_e), s = std::sin(x.theta_e);
    const Scalar v_d = c * voltage.alpha + s * voltage.beta;  // Park
    const Scalar v_q = -s * voltage.alpha + c * voltage.beta;
    const Scalar omega_e = p.pole_pairs * x.omega_m;
    State dx;
    dx.i_d = (v_d - p.Rs * x.i_d + omega_e * p.Lq * x.i_q) * inverse_ld_;
    dx.i_q = (v_q - p.Rs * x.i_q - omega_e * (p.Ld * x.i_d + p.psi_pm)) * inverse_lq_;
    dx.omega_m = (torque(x) - p.B * x.omega_m - load) / p.J;
    dx.theta_e = omega_e;
    return dx;
  }
  Scalar speed(const State& x) const { return x.omega_m; }
  /// T_e = (3/2) p (psi_PM i_q + (Ld - Lq) i_d i_q) [N m].
  Scalar thrust(const State& x) const { return torque(x); }
  /// Stator current in alpha-beta [A] (inverse Park at theta_e).
  AlphaBeta<Scalar> primary_current(const State& x) const { return to_alpha_beta(x.i_d, x.i_q, x); }
  /// Stator flux psi_s = (Ld i_d + psi_PM, Lq i_q) in alpha-beta [Wb].
  AlphaBeta<Scalar> flux(const State& x) const {
    return to_alpha_beta(parameters_.Ld * x.i_d + parameters_.psi_pm, parameters_.Lq * x.i_q, x);
  }
  Scalar current_magnitude(const State& x) const { return std::hypot(x.i_d, x.i_q); }
  Scalar flux_magnitude(const State& x) const {
    return std::hypot(parameters_.Ld * x.i_d + parameters_.psi_pm, parameters_.Lq * x.i_q);
  }

  /// Power flows in physical three-phase watts (power_flows.hpp): p = (3/2) v.i (Park is
  /// orthonormal, so alpha-beta and d-q products agree) = (3/2) Rs |i|^2 + dW/dt + T_e omega_m
  /// with the dq equations above; dx the derivative at x.
  PowerFlows<Scalar> power_flows(const State& x, AlphaBeta<Scalar> voltage, Scalar,
                                 const State& dx) const {
    const Parameters& p = parameters_;
    constexpr Scalar three_halves = kThreePhasePower<Scalar>;
    const AlphaBeta<Scalar> i = primary_current(x);
    PowerFlows<Scalar> f;
    f.electrical_input = three_halves * (voltage.alpha * i.alpha + voltage.beta * i.beta);
    f.stator_copper = three_halves * p.Rs * (x.i_d * x.i_d + x.i_q * x.i_q);
    f.magnetic_power = three_halves * (p.Ld * x.i_d * dx.i_d + p.Lq * x.i_q * dx.i_q);
    f.mechanical_output = torque(x) * x.omega_m;
    f.friction = p.B * x.omega_m * x.omega_m;
    return f;
  }
  PowerFlows<Scalar> power_flows(const State& x, AlphaBeta<Scalar> voltage, Scalar load) const {
    return power_flows(x, voltage, load, derivative(x, voltage, load));
  }
  /// (3/4)(Ld i_d^2 + Lq i_q^2) [J]: the stator inductances' energy; the magnet's own is
  /// constant and left out.
  Scalar magnetic_energy(const State& x) const {
    return kThreePhasePower<Scalar> *
           (parameters_.Ld * x.i_d * x.i_d + parameters_.Lq * x.i_q * x.i_q) / Scalar(2);
  }
  /// No secondary winding: zero.
  AlphaBeta<Scalar> secondary_current(const State&) const { return {}; }

 private:
  Scalar torque(const State& x) const {
    const Parameters& p = parameters_;
    return torque_constant_ * (p.psi_pm + (p.Ld - p.Lq) * x.i_d) * x.i_q;
  }
  static AlphaBeta<Scalar> to_alpha_beta(Scalar d, Scalar q, const State& x) {
    const Scalar c = std::cos(x.theta_e), s = std::sin(x.theta_e);
    return {c * d - s * q, s * d + c * q};
  }

  Parameters parameters_{};
  Scalar inverse_ld_{}, inverse_lq_{}, torque_constant_{};
};

static_assert(Machine<PmsmMachine<double>>);
static_assert(Machine<PmsmMachine<float>>);
static_assert(HasPowerFlows<PmsmMachine<double>>);

}  // namespace enmpc
