#pragma once
/// @file
/// Field-oriented control of the PMSM (pmsm_machine.hpp) with space-vector PWM: the FOC
/// baseline of a permanent-magnet drive (the textbook scheme: i_d* = 0 or maximum torque per
/// ampere, PI current loops in the rotor frame with decoupling; docs/machines.md). The rotor
/// angle comes from a position sensor.
///
/// Once per carrier period Tc, at its start:
///   T*   = PI_speed(w - omega_m)                          (torque limit, anti-windup)
///   surface (Ld = Lq), or mtpa off:  i_d* = 0,  i_q* = T* / ((3/2) p psi_PM)
///   interior with MTPA (Ld < Lq): the minimum-current solution of
///        T* = (3/2) p (psi_PM - dL i_d) i_q,  i_d = psi_PM/(2 dL) - sqrt(psi_PM^2/(4 dL^2) +
///        i_q^2) (dL = Lq - Ld; the second equation is dT/d(angle) = 0 at fixed |i|), solved by a
///        few fixed-point sweeps from i_q = T*/((3/2) p psi_PM)
///   |i*| <= current_max (i_d* first, i_q* the rest)
///   v_d = PI_d(i_d* - i_d) - omega_e Lq i_q*,   v_q = PI_q(i_q* - i_q) + omega_e (Ld i_d* +
///   psi_PM) V* = inverse Park of (v_d, v_q) at theta_e + omega_e Tc/2 (the middle of the period)
///   pattern = space_vector_pwm(V*, Vdc, Tc)
/// Gains from bandwidths: current PIs by pole-zero cancellation, Kp = L omega_c, Ki = Rs omega_c
/// (each axis its own L); the speed PI places the double pole of J s^2 + (B + Kp) s + Ki at
/// omega_s: Kp = 2 J omega_s - B, Ki = J omega_s^2. The current PIs are limited to the linear
/// range sqrt(3)/2 Vdc, d axis first. No field weakening: above base speed the q loop saturates.

#include <cmath>
#include <cstdint>
#include <numbers>

#include "enmpc/error.hpp"

#include "enmpc/control/controller.hpp"
#include "enmpc/control/pi_controller.hpp"
#include "enmpc/inverter/space_vector_pwm.hpp"
#include "enmpc/inverter/switching_pattern.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "enmpc/model/pmsm_machine.hpp"

namespace enmpc {

template <typename Scalar>
struct PmsmFocParams {
  PmsmParameters<Scalar> model{};           ///< nominal motor model (surface machine defaults)
  Scalar vdc = Scalar(400);                 ///< DC-link voltage [V] (eq 9 scaling)
  Scalar carrier_frequency = Scalar(5000);  ///< PWM carrier and sampling frequency [Hz]
  Scalar current_bandwidth = Scalar(2000);  ///< omega_c of the d/q current loops [rad/s]
  /// omega_s of the speed loop [rad/s]; a tenth of the current loop's.
  Scalar speed_bandwidth = Scalar(200);
  Scalar torque_max = Scalar(400);   ///< |T*| limit [N m] (about twice nominal, default machine)
  Scalar current_max = Scalar(300);  ///< |i*| limit [A] (peak, about 2x the 141 A nominal)
  bool mtpa = true;                  ///< MTPA on an interior machine (Ld < Lq); else i_d* = 0

  constexpr Scalar carrier_period() const { return Scalar(1) / carrier_frequency; }

  Error validate() const {
    const auto finite_pos = [](Scalar x) { return std::isfinite(x) && x > 0; };
    if (model.validate() != Error::kNone) return Error::kPmsmFocModel;
    if (!(model.psi_pm > 0)) return Error::kPmsmFocNoMagnet;
    if (!finite_pos(vdc)) return Error::kPmsmFocNonPositiveVdc;
    if (!finite_pos(carrier_frequency) || !finite_pos(carrier_period()))
      return Error::kPmsmFocNonPositiveCarrier;
    if (!finite_pos(current_bandwidth) || !finite_pos(speed_bandwidth))
      return Error::kPmsmFocNonPositiveBandwidth;
    if (!finite_pos(torque_max) || !finite_pos(current_max)) return Error::kPmsmFocNonPositiveLimit;
    return Error::kNone;
  }
};

/// What the PMSM's FOC decided (its pattern: the SVPWM switch states over the coming carrier
/// period), with the internal signals for traces.
template <typename Scalar>
struct PmsmFocDecision : Decision<Scalar> {
  AlphaBeta<Scalar> voltage_command{};      ///< V* before the modulator [V]
  AlphaBeta<Scalar> voltage_applied{};      ///< the pattern's average voltage [V]
  Scalar torque_reference{};                ///< T* [N m]
  Scalar i_d_reference{}, i_q_reference{};  ///< [A]
  Scalar i_d{}, i_q{};                      ///< measured, rotor frame [A]
  bool overmodulated = false;               ///< V* was outside the hexagon and was scaled
};

template <typename ScalarType>
class PmsmFoc {
 public:
  using Scalar = ScalarType;
  /// It measures the stator current at the start of the period, the shaft speed and the rotor
  /// angle (a position sensor): the PMSM state itself; it reads w(k).
  using Input = Measurement<Scalar, PmsmState<Scalar>, typename TwoLevelConverter<Scalar>::State>;
  using Output = PmsmFocDecision<Scalar>;

  PmsmFoc() = default;
  explicit PmsmFoc(const PmsmFocParams<Scalar>& params) { configure(params); }

  Error configure(const PmsmFocParams<Scalar>& params) {
    params_ = params;
    error_ = params.validate();
    if (error_ != Error::kNone) return error_;
    const PmsmParameters<Scalar>& m = params.model;
    machine_ = PmsmMachine<Scalar>(m);
    period_ = params.carrier_period();
    voltage_max_ = std::numbers::sqrt3_v<Scalar> / Scalar(2) * params.vdc;
    torque_per_iq_ = Scalar(1.5) * m.pole_pairs * m.psi_pm;
    saliency_ = m.Lq - m.Ld;

    PiParams<Scalar> speed;
    speed.kp = std::fmax(Scalar(2) * m.J * params.speed_bandwidth - m.B, Scalar(0));
    speed.ki = m.J * params.speed_bandwidth * params.speed_bandwidth;
    speed.output_min = -params.torque_max;
    speed.output_max = params.torque_max;
    speed_loop_.configure(speed);
    PiParams<Scalar> current;
    current.ki = m.Rs * params.current_bandwidth;
    current.output_min = -voltage_max_;
    current.output_max = voltage_max_;
    current.kp = m.Ld * params.current_bandwidth;
    d_loop_.configure(current);
    current.kp = m.Lq * params.current_bandwidth;
    q_loop_.configure(current);
    reset();
    return error_;
  }

  void reset() {
    speed_loop_.reset();
    d_loop_.reset();
    q_loop_.reset();
    fault_steps_ = 0;
  }

  PmsmFocDecision<Scalar> step(const Input& input) {
    PmsmFocDecision<Scalar> decision;
    if (error_ != Error::kNone || !input.measured.is_finite() || !std::isfinite(input.w[0]))
      return fault();
    const PmsmParameters<Scalar>& m = params_.model;
    // The phase currents the drive measures, in alpha-beta, and the encoder's angle.
    const AlphaBeta<Scalar> current = machine_.primary_current(input.measured);
    const Scalar theta = input.measured.theta_e;
    const Scalar speed = input.measured.omega_m, speed_reference = input.w[0];
    const Scalar c = std::cos(theta), s = std::sin(theta);
    decision.i_d = c * current.alpha + s * current.beta;  // Park
    decision.i_q = -s * current.alpha + c * current.beta;

    decision.torque_reference = speed_loop_.step(speed_reference - speed, period_);
    Scalar id_ref = 0, iq_ref = decision.torque_reference / torque_per_iq_;
    if (params_.mtpa && saliency_ > 0) {
      const Scalar a = m.psi_pm / (Scalar(2) * saliency_);
      for (int sweep = 0; sweep < 8; ++sweep) {
        id_ref = a - std::sqrt(a * a + iq_ref * iq_ref);  // MTPA: dT/d(angle) = 0
        iq_ref = decision.torque_reference /
                 (Scalar(1.5) * m.pole_pairs * (m.psi_pm - saliency_ * id_ref));
      }
    }
    // |i*| <= current_max, the d axis first.
    const Scalar imax = params_.current_max;
    id_ref = std::fmax(-imax, std::fmin(imax, id_ref));
    const Scalar iq_max = std::sqrt(std::fmax(imax * imax - id_ref * id_ref, Scalar(0)));
    iq_ref = std::fmax(-iq_max, std::fmin(iq_max, iq_ref));
    decision.i_d_reference = id_ref;
    decision.i_q_reference = iq_ref;

    const Scalar omega_e = m.pole_pairs * speed;
    const Scalar feedforward_d = -omega_e * m.Lq * iq_ref;
    const Scalar feedforward_q = omega_e * (m.Ld * id_ref + m.psi_pm);
    const Scalar vd = d_loop_.step(id_ref - decision.i_d, period_, feedforward_d);
    const Scalar vq_max = std::sqrt(std::fmax(voltage_max_ * voltage_max_ - vd * vd, Scalar(0)));
    q_loop_.set_output_limits(-vq_max, vq_max);
    const Scalar vq = q_loop_.step(iq_ref - decision.i_q, period_, feedforward_q);

    const Scalar middle = theta + omega_e * period_ / Scalar(2);
    if (!std::isfinite(middle)) return fault();
    const Scalar cm = std::cos(middle), sm = std::sin(middle);
    decision.voltage_command = {cm * vd - sm * vq, sm * vd + cm * vq};  // inverse Park
    const SpaceVectorPwmResult<Scalar> pwm =
        space_vector_pwm(decision.voltage_command, params_.vdc, period_);
    decision.pattern = pwm.pattern;
    decision.voltage_applied = pwm.applied;
    decision.overmodulated = pwm.overmodulated;
    return decision;
  }

  const PmsmFocParams<Scalar>& params() const { return params_; }
  Error error() const { return error_; }
  Scalar carrier_period() const { return period_; }
  Scalar period() const { return period_; }
  int reference_count() const { return 1; }  // w(k) only
  int reference_time(int) const { return 0; }
  StepCounters counters() const { return {fault_steps_, 0, 0, 0}; }
  std::uint32_t fault_steps() const { return fault_steps_; }

 private:
  PmsmFocDecision<Scalar> fault() {
    ++fault_steps_;
    PmsmFocDecision<Scalar> decision;
    decision.fault = true;
    decision.pattern =
        SwitchingPattern<Scalar>::hold(kZeroLow, error_ == Error::kNone ? period_ : Scalar(0));
    return decision;
  }

  PmsmFocParams<Scalar> params_{};
  PmsmMachine<Scalar> machine_{};  ///< the nominal model: alpha-beta currents of the state
  Error error_ = Error::kNone;
  Scalar period_{}, voltage_max_{}, torque_per_iq_{}, saliency_{};
  PiController<Scalar> speed_loop_{}, d_loop_{}, q_loop_{};
  std::uint32_t fault_steps_ = 0;
};

static_assert(Controller<PmsmFoc<double>> && Controller<PmsmFoc<float>>);

}  // namespace enmpc
