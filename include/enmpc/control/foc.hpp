#pragma once
/// @file
/// Indirect rotor-flux-oriented control with space-vector PWM (Blaschke 1972; Novotny & Lipo,
/// "Vector Control and Dynamics of AC Drives", OUP 1996, Ch. 6), for the LIM of eqs 1-7.
///
/// Once per carrier period Tc, at its start:
///   F*  = PI_speed(w - v)                                       (force limit, anti-windup)
///   id* = lambda_r* / Lm,   iq* = F* / (kf lambda_r*)           (eq 6 with lambda_r on d; eq 7)
///   omega_slip = Lm iq* / (Tr lambda_r*)                        (eqs 3-4 in the rotor frame)
///   omega_e = (np pi / h) v + omega_slip,  theta += omega_e Tc  (eqs 3-4: np pi/h v is the
///                                                                electrical speed of the mover)
///   vd = PI_d(id* - id) - omega_e sigma Ls iq*                  (decoupling feed-forward)
///   vq = PI_q(iq* - iq) + omega_e Ls id*                        (= omega_e(sigma Ls id* +
///                                                                 (Lm/Lr) lambda_r*))
///   V* = inverse Park of (vd, vq) at theta + omega_e Tc/2 (the middle of the coming period)
///   pattern = space_vector_pwm(V*, Vdc, Tc)
/// The stator voltage equations in the rotor-flux frame behind the feed-forward:
///   vd = Rs id + sigma Ls did/dt - omega_e sigma Ls iq + (Lm/Lr) dlambda_r/dt,
///   vq = Rs iq + sigma Ls diq/dt + omega_e sigma Ls id + omega_e (Lm/Lr) lambda_r.
/// The current PIs are limited to the linear range sqrt(3)/2 Vdc, d axis first, q axis the rest
/// of the circle; both use conditional integration.
/// With FluxReferenceRule::kLossMinimising lambda_r* is not fixed: each period the rule of
/// loss_minimising_flux.hpp turns F* into a lagged reference lambda_r*(k), and
///   id* = (lambda_r*(k) + (lambda_r*(k+1) - lambda_r*(k)) / g) / Lm,  g = 1 - exp(-Tc/Tr)
/// is the d current that carries the flux (eqs 3-4: a first-order lag at Tr in the rotor frame)
/// from lambda_r*(k) to lambda_r*(k+1) over the period; iq* and omega_slip use lambda_r*(k), the
/// feed-forward adds the (Lm/Lr) dlambda_r/dt and omega_e (Lm/Lr) lambda_r terms of the
/// voltage equations above, and |iq*| <= sqrt(current_max^2 - id*^2) every period.

#include <cmath>
#include <cstdint>
#include <numbers>

#include "enmpc/control/foc_params.hpp"
#include "enmpc/control/lim_measurement.hpp"
#include "enmpc/control/pi_controller.hpp"
#include "enmpc/inverter/space_vector_pwm.hpp"
#include "enmpc/inverter/switching_pattern.hpp"
#include "enmpc/model/lim_state.hpp"

namespace enmpc {

/// A vector in the rotor-flux (d, q) frame.
template <typename Scalar>
struct DirectQuadrature {
  Scalar d{};  ///< along the secondary flux
  Scalar q{};  ///< 90 deg ahead of it
};

/// What FOC decided (its pattern: the SVPWM switch states over the coming carrier period), with
/// the internal signals for traces.
template <typename Scalar>
struct FocDecision : Decision<Scalar> {
  AlphaBeta<Scalar> voltage_command{};           ///< V* before the modulator [V]
  AlphaBeta<Scalar> voltage_applied{};           ///< the pattern's average voltage [V]
  Scalar force_reference{};                      ///< F* [N]
  DirectQuadrature<Scalar> current_reference{};  ///< (id*, iq*) [A]
  DirectQuadrature<Scalar> current{};            ///< measured (id, iq) [A]
  DirectQuadrature<Scalar> voltage_dq{};         ///< (vd, vq) [V]
  Scalar angle{};                                ///< rotor-flux angle theta at the sample [rad]
  Scalar slip_speed{};                           ///< omega_slip [rad/s]
  Scalar rotor_flux_reference{};                 ///< lambda_r* the period was computed with [Wb]
  bool overmodulated = false;                    ///< V* was outside the hexagon and was scaled
};

template <typename ScalarType>
class Foc {
 public:
  using Scalar = ScalarType;
  /// It measures the primary current at the start of the period and the speed
  /// (measured.i_alpha, i_beta, v) and reads w(k); the flux entries are not read (indirect
  /// orientation integrates its own angle).
  using Input = LimMeasurement<Scalar>;
  using Output = FocDecision<Scalar>;

  Foc() = default;
  explicit Foc(const FocParams<Scalar>& params) { configure(params); }

  Error configure(const FocParams<Scalar>& params) {
    params_ = params;
    error_ = params.validate();
    if (error_ != Error::kNone) return error_;
    const LimParameters<Scalar>& m = params.model;
    period_ = params.carrier_period();
    kf_ = m.kf();
    electrical_rad_per_m_ = m.electrical_rad_per_m();
    slip_gain_ = m.Lm / (m.Tr() * params.rotor_flux_reference);  // omega_slip = gain * iq*
    leakage_inductance_ = m.sigma() * m.Ls;
    id_reference_ = params.rotor_flux_reference / m.Lm;
    iq_max_ = std::sqrt(params.current_max * params.current_max - id_reference_ * id_reference_);
    voltage_max_ = std::numbers::sqrt3_v<Scalar> / Scalar(2) * params.vdc;
    loss_minimising_ = params.flux_reference_rule == FluxReferenceRule::kLossMinimising;
    if (loss_minimising_) {
      error_ = flux_rule_.configure(m, params.loss_minimising_flux);
      if (error_ != Error::kNone) return error_;
      flux_gain_ = -std::expm1(-period_ / m.Tr());  // eqs 3-4 over one period at constant id
    }

    PiParams<Scalar> speed;
    speed.kp = params.speed_kp;
    speed.ki = params.speed_ki;
    speed.output_min = -params.force_max;
    speed.output_max = params.force_max;
    speed_loop_.configure(speed);
    PiParams<Scalar> current;
    current.kp = params.current_kp;
    current.ki = params.current_ki;
    current.output_min = -voltage_max_;
    current.output_max = voltage_max_;
    d_loop_.configure(current);
    q_loop_.configure(current);
    reset();
    return error_;
  }

  /// Back to a start with rotor-flux angle `angle` [rad] and all integrators empty.
  void reset(Scalar angle = Scalar(0)) {
    angle_ = std::isfinite(angle) ? angle : Scalar(0);
    speed_loop_.reset();
    d_loop_.reset();
    q_loop_.reset();
    flux_rule_.reset();
    fault_steps_ = 0;
  }

  FocDecision<Scalar> step(const Input& input) {
    FocDecision<Scalar> decision;
    if (error_ != Error::kNone || !is_finite(input)) return fault();
    const AlphaBeta<Scalar> current{input.measured.i_alpha, input.measured.i_beta};
    const Scalar speed = input.measured.v, speed_reference = input.w[0];
    const Scalar c = std::cos(angle_), s = std::sin(angle_);
    decision.angle = angle_;
    decision.current = {c * current.alpha + s * current.beta,
                        -s * current.alpha + c * current.beta};  // Park

    decision.force_reference = speed_loop_.step(speed_reference - speed, period_);
    Scalar flux = params_.rotor_flux_reference, id_reference = id_reference_, iq_max = iq_max_;
    Scalar slip_gain = slip_gain_, flux_rate = 0;
    if (loss_minimising_) {
      flux = flux_rule_.reference();  // lambda_r*(k): the flux the machine has if it followed
      const Scalar next = flux_rule_.step(decision.force_reference, period_);
      id_reference = (flux + (next - flux) / flux_gain_) / params_.model.Lm;  // eqs 3-4
      flux_rate = (next - flux) / period_;
      iq_max = std::sqrt(
          std::fmax(params_.current_max * params_.current_max - id_reference * id_reference, 0));
      slip_gain = params_.model.Lm / (params_.model.Tr() * flux);
    }
    decision.rotor_flux_reference = flux;
    Scalar iq_reference = decision.force_reference / (kf_ * flux);       // eq 6
    iq_reference = std::fmax(-iq_max, std::fmin(iq_max, iq_reference));  // |i*| <= current_max
    decision.current_reference = {id_reference, iq_reference};
    decision.slip_speed = slip_gain * iq_reference;  // omega_slip = Lm iq*/(Tr lambda_r*)
    const Scalar electrical_speed = electrical_rad_per_m_ * speed + decision.slip_speed;  // eqs 3-4

    Scalar feedforward_d = 0, feedforward_q = 0;
    if (params_.decoupling && loss_minimising_) {
      const Scalar coupling = params_.model.Lm / params_.model.Lr;
      feedforward_d = -electrical_speed * leakage_inductance_ * iq_reference + coupling * flux_rate;
      feedforward_q = electrical_speed * (leakage_inductance_ * id_reference + coupling * flux);
    } else if (params_.decoupling) {
      feedforward_d = -electrical_speed * leakage_inductance_ * iq_reference;
      feedforward_q = electrical_speed * params_.model.Ls * id_reference_;
    }
    const Scalar vd = d_loop_.step(id_reference - decision.current.d, period_, feedforward_d);
    const Scalar vq_max = std::sqrt(std::fmax(voltage_max_ * voltage_max_ - vd * vd, Scalar(0)));
    q_loop_.set_output_limits(-vq_max, vq_max);
    const Scalar vq = q_loop_.step(iq_reference - decision.current.q, period_, feedforward_q);
    decision.voltage_dq = {vd, vq};

    // Finite but absurd input or settings (a speed of 1e300 m/s, a carrier period of 1e300 s)
    // overflow omega_e Tc: the angle would be NaN from then on.
    const Scalar next_angle = wrap(angle_ + electrical_speed * period_);
    if (!std::isfinite(next_angle)) return fault();

    const Scalar middle = angle_ + electrical_speed * period_ / Scalar(2);
    const Scalar cm = std::cos(middle), sm = std::sin(middle);
    decision.voltage_command = {cm * vd - sm * vq, sm * vd + cm * vq};  // inverse Park
    const SpaceVectorPwmResult<Scalar> pwm =
        space_vector_pwm(decision.voltage_command, params_.vdc, period_);
    decision.pattern = pwm.pattern;
    decision.voltage_applied = pwm.applied;
    decision.overmodulated = pwm.overmodulated;

    angle_ = next_angle;
    return decision;
  }

  const FocParams<Scalar>& params() const { return params_; }
  Error error() const { return error_; }
  Scalar angle() const { return angle_; }
  /// lambda_r* for the coming period [Wb] (the fixed setting, or the rule's lagged reference).
  Scalar rotor_flux_reference() const {
    return loss_minimising_ ? flux_rule_.reference() : params_.rotor_flux_reference;
  }
  Scalar carrier_period() const { return period_; }
  Scalar period() const { return period_; }
  int reference_count() const { return 1; }  // w(k) only
  int reference_time(int) const { return 0; }
  StepCounters counters() const { return {fault_steps_, 0, 0, 0}; }
  std::uint32_t fault_steps() const { return fault_steps_; }

 private:
  /// A safe answer: 000 over the period; the angle is kept.
  FocDecision<Scalar> fault() {
    ++fault_steps_;
    FocDecision<Scalar> decision;
    decision.fault = true;
    decision.pattern =
        SwitchingPattern<Scalar>::hold(kZeroLow, error_ == Error::kNone ? period_ : Scalar(0));
    return decision;
  }
  static bool is_finite(const Input& in) {
    return std::isfinite(in.measured.i_alpha) && std::isfinite(in.measured.i_beta) &&
           std::isfinite(in.measured.v) && std::isfinite(in.w[0]);
  }
  static Scalar wrap(Scalar angle) {
    const Scalar two_pi = Scalar(2) * std::numbers::pi_v<Scalar>;
    angle = std::fmod(angle, two_pi);
    if (angle >= std::numbers::pi_v<Scalar>) angle -= two_pi;
    if (angle < -std::numbers::pi_v<Scalar>) angle += two_pi;
    return angle;
  }

  FocParams<Scalar> params_{};
  Error error_ = Error::kNone;
  Scalar period_{}, kf_{}, electrical_rad_per_m_{}, slip_gain_{}, leakage_inductance_{};
  Scalar id_reference_{}, iq_max_{}, voltage_max_{};
  bool loss_minimising_ = false;
  LossMinimisingFlux<Scalar> flux_rule_{};
  Scalar flux_gain_ = Scalar(1);  ///< 1 - exp(-Tc/Tr)
  PiController<Scalar> speed_loop_{}, d_loop_{}, q_loop_{};
  Scalar angle_{};
  std::uint32_t fault_steps_ = 0;
};

static_assert(Controller<Foc<double>> && Controller<Foc<float>>);

}  // namespace enmpc
