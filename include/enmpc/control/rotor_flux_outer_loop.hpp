#pragma once
/// @file
/// The outer loop of a rotor-flux-oriented drive (foc.hpp's, for controllers whose inner loop
/// is not a PI): once per period Ts,
///   F*  = PI_speed(w - v)                              (force limit, conditional integration,
///                                                       no load feed-forward)
///   id* = lambda_r* / Lm,  iq* = F* / (kf lambda_r*)   (eq 6 with lambda_r on d; eq 7)
///   omega_e = (np pi / h) v + Lm iq* / (Tr lambda_r*)  (eqs 3-4 in the rotor frame)
///   theta(k+1) = theta(k) + omega_e Ts                 (indirect orientation)
/// with |i*| <= current_max (iq* clipped after id*). With the loss-minimising rule lambda_r* is
/// the rule's lagged reference and id* carries the flux from lambda_r*(k) to lambda_r*(k+1) over
/// the period (the first-order lag at Tr of eqs 3-4), as in foc.hpp.

#include <cmath>
#include <numbers>

#include "enmpc/control/loss_minimising_flux.hpp"
#include "enmpc/control/pi_controller.hpp"
#include "enmpc/model/lim_parameters.hpp"

namespace enmpc {

template <typename Scalar>
struct RotorFluxOuterLoopParams {
  LimParameters<Scalar> model{};
  Scalar period{};                ///< Ts [s]
  Scalar rotor_flux_reference{};  ///< fixed lambda_r* [Wb]
  Scalar speed_kp{}, speed_ki{};  ///< [N/(m/s)], [N/m]
  Scalar force_max{};             ///< [N]
  Scalar current_max{};           ///< [A]
  FluxReferenceRule flux_reference_rule = FluxReferenceRule::kFixed;
  LossMinimisingFluxParams<Scalar> loss_minimising_flux{};
};

/// One period's references in the rotor-flux frame and its orientation.
template <typename Scalar>
struct RotorFluxReferences {
  Scalar force{};             ///< F* [N]
  Scalar flux{};              ///< lambda_r* of the period [Wb]
  Scalar id{}, iq{};          ///< (id*, iq*) [A]
  Scalar angle{};             ///< theta at the sample [rad]
  Scalar electrical_speed{};  ///< omega_e [rad/s]
};

template <typename Scalar>
class RotorFluxOuterLoop {
 public:
  /// Params checked by the caller (its validate()); returns the flux rule's error if any.
  Error configure(const RotorFluxOuterLoopParams<Scalar>& p) {
    p_ = p;
    const LimParameters<Scalar>& m = p.model;
    kf_ = m.kf();
    electrical_rad_per_m_ = m.electrical_rad_per_m();
    loss_minimising_ = p.flux_reference_rule == FluxReferenceRule::kLossMinimising;
    if (loss_minimising_) {
      if (const Error e = flux_rule_.configure(m, p.loss_minimising_flux); e != Error::kNone)
        return e;
      flux_gain_ = -std::expm1(-p.period / m.Tr());
    }
    PiParams<Scalar> speed;
    speed.kp = p.speed_kp;
    speed.ki = p.speed_ki;
    speed.output_min = -p.force_max;
    speed.output_max = p.force_max;
    speed_loop_.configure(speed);
    reset();
    return Error::kNone;
  }
  /// Back to orientation `angle` [rad] and the speed PI's integral `force_integral` [N]
  /// (clamped into its limits); the flux rule restarts.
  void reset(Scalar angle = Scalar(0), Scalar force_integral = Scalar(0)) {
    angle_ = std::isfinite(angle) ? angle : Scalar(0);
    speed_loop_.reset(std::isfinite(force_integral) ? force_integral : Scalar(0));
    flux_rule_.reset();
  }

  /// The references of the period starting now, at speed v [m/s] and reference w [m/s]; false
  /// if the orientation would stop being finite (absurd but finite input).
  bool step(Scalar v, Scalar w, RotorFluxReferences<Scalar>& out) {
    const LimParameters<Scalar>& m = p_.model;
    out.angle = angle_;
    out.force = speed_loop_.step(w - v, p_.period);
    Scalar flux = p_.rotor_flux_reference;
    Scalar id = flux / m.Lm;
    if (loss_minimising_) {
      flux = flux_rule_.reference();
      const Scalar next = flux_rule_.step(out.force, p_.period);
      id = (flux + (next - flux) / flux_gain_) / m.Lm;  // eqs 3-4 over the period
    }
    const Scalar iq_max =
        std::sqrt(std::fmax(p_.current_max * p_.current_max - id * id, Scalar(0)));
    const Scalar iq = std::fmax(-iq_max, std::fmin(iq_max, out.force / (kf_ * flux)));  // eq 6
    out.flux = flux;
    out.id = id;
    out.iq = iq;
    out.electrical_speed = electrical_rad_per_m_ * v + m.Lm * iq / (m.Tr() * flux);  // eqs 3-4
    const Scalar two_pi = Scalar(2) * std::numbers::pi_v<Scalar>;
    Scalar next_angle = std::fmod(angle_ + out.electrical_speed * p_.period, two_pi);
    if (next_angle >= std::numbers::pi_v<Scalar>) next_angle -= two_pi;
    if (next_angle < -std::numbers::pi_v<Scalar>) next_angle += two_pi;
    if (!std::isfinite(next_angle)) return false;
    angle_ = next_angle;
    return true;
  }

  Scalar angle() const { return angle_; }
  Scalar force_integral() const { return speed_loop_.integral(); }

 private:
  RotorFluxOuterLoopParams<Scalar> p_{};
  Scalar kf_{}, electrical_rad_per_m_{};
  bool loss_minimising_ = false;
  LossMinimisingFlux<Scalar> flux_rule_{};
  Scalar flux_gain_ = Scalar(1);
  PiController<Scalar> speed_loop_{};
  Scalar angle_{};
};

}  // namespace enmpc
