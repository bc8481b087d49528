#pragma once
/// @file
/// Drift-safe variant of the voltage-model flux estimate of eq (15). The pure integrator
/// lambda_s = integral(V - Rs i) dt is replaced by a corrected integrator
///   dlambda_s/dt = V - Rs i - omega_c (lambda_s - lambda_s_ref),
/// and the secondary flux follows eq (15), lambda_r = (Lr/Lm)(lambda_s - sigma Ls i), with
/// lambda_s_ref = sigma Ls i + (Lm/Lr) lambda_r_cm, lambda_r_cm from the current model, eqs
/// (3)-(4) driven by the measured current and speed (Jansen & Lorenz, IEEE Trans. Ind. Appl.
/// 30(1), 1994): below omega_c the estimate follows the current model, which does not use Rs;
/// above it the voltage model, which does not use Rr or the speed. (A plain low-pass in place of
/// the integrator, lambda_s_ref = 0, cannot see the DC flux a machine builds from rest: ENMPC on
/// it never starts.)
/// Both integrations are exact for inputs held over a period (V held; i at the mean of the two
/// measured samples; speed held), so they stay accurate when omega_c Ts or the electrical angle
/// per period are not small.

#include <cmath>

#include "enmpc/model/lim_parameters.hpp"
#include "enmpc/model/lim_state.hpp"

namespace enmpc {

template <typename Scalar>
struct DriftCompensationParams {
  /// Crossover omega_c [rad/s], 300 rad/s (~48 Hz): above the stator frequency at 0.1 m/s
  /// (np pi/h 0.1 + slip ~ 50-100 rad/s), so the Rs error there is divided by ~|j w + omega_c|;
  /// below the ~950 rad/s at 2 m/s, where the voltage model carries ~95 % of the estimate.
  /// Measured trade-off (tests/test_flux_estimators.cpp, six-step, plant Rs x1.5 at 0.1 m/s):
  /// max |lambda_r| error 0.35 Wb pure integrator, 0.11 at 126 rad/s, 0.063 at 300, 0.034 at 600.
  Scalar crossover = Scalar(300);
};

template <typename Scalar>
class DriftCompensatedFluxEstimator {
 public:
  DriftCompensatedFluxEstimator() = default;
  /// `model` gives the nominal Rs, Rr, Ls, Lr, Lm, np, h; `Ts` [s] is the update period.
  DriftCompensatedFluxEstimator(const LimParameters<Scalar>& model, Scalar Ts,
                                const DriftCompensationParams<Scalar>& params = {})
      : Rs_(model.Rs),
        flux_gain_(model.Lr / model.Lm),
        leakage_inductance_(model.sigma() * model.Ls),
        rotor_decay_(Scalar(1) / model.Tr()),
        current_to_flux_(model.Lm / model.Tr()),
        electrical_rad_per_m_(model.electrical_rad_per_m()),
        Ts_(Ts) {
    const Scalar wc = params.crossover > 0 ? params.crossover : Scalar(0);
    corrector_decay_ = std::exp(-wc * Ts);
    // (1 - e^{-wc Ts})/wc -> Ts as wc -> 0 (pure integrator).
    corrector_gain_ = wc * Ts > Scalar(1e-6) ? (Scalar(1) - corrector_decay_) / wc : Ts;
  }

  /// Starts from primary flux `stator_flux` [Wb] and the current measured at that instant [A];
  /// the current model starts from the matching secondary flux (eq 15) and speed `speed` [m/s].
  void reset(AlphaBeta<Scalar> current, AlphaBeta<Scalar> stator_flux = {},
             Scalar speed = Scalar(0)) {
    stator_flux_ = stator_flux;
    last_current_ = current;
    speed_ = speed;
    current_model_flux_ = {flux_gain_ * (stator_flux.alpha - leakage_inductance_ * current.alpha),
                           flux_gain_ * (stator_flux.beta - leakage_inductance_ * current.beta)};
  }

  /// Advances one period with the speed of the last call (or of reset()).
  bool update(AlphaBeta<Scalar> voltage, AlphaBeta<Scalar> current) {
    return update(voltage, current, speed_);
  }

  /// Advances one period: `voltage` [V] was held over it, `current` [A] is measured at its end,
  /// `speed` [m/s] is the measured mover speed. Returns false and changes nothing if an input
  /// is not finite.
  bool update(AlphaBeta<Scalar> voltage, AlphaBeta<Scalar> current, Scalar speed) {
    if (!std::isfinite(voltage.alpha) || !std::isfinite(voltage.beta) ||
        !std::isfinite(current.alpha) || !std::isfinite(current.beta) || !std::isfinite(speed))
      return false;
    const AlphaBeta<Scalar> mean_current{(last_current_.alpha + current.alpha) / Scalar(2),
                                         (last_current_.beta + current.beta) / Scalar(2)};
    const AlphaBeta<Scalar> start_reference = reference(last_current_);
    advance_current_model(mean_current, speed);
    const AlphaBeta<Scalar> end_reference = reference(current);
    const AlphaBeta<Scalar> mean_reference{(start_reference.alpha + end_reference.alpha) / 2,
                                           (start_reference.beta + end_reference.beta) / 2};
    // lambda_s(k+1) = e^{-wc Ts} lambda_s + (1 - e^{-wc Ts}) ref + (1 - e^{-wc Ts})/wc (V - Rs i)
    const Scalar blend = Scalar(1) - corrector_decay_;
    stator_flux_.alpha = corrector_decay_ * stator_flux_.alpha + blend * mean_reference.alpha +
                         corrector_gain_ * (voltage.alpha - Rs_ * mean_current.alpha);
    stator_flux_.beta = corrector_decay_ * stator_flux_.beta + blend * mean_reference.beta +
                        corrector_gain_ * (voltage.beta - Rs_ * mean_current.beta);
    last_current_ = current;
    speed_ = speed;
    return true;
  }

  /// lambda_r = (Lr/Lm)(lambda_s - sigma Ls i_s) [Wb] at the last measured current (eq 15).
  AlphaBeta<Scalar> secondary_flux() const {
    return {flux_gain_ * (stator_flux_.alpha - leakage_inductance_ * last_current_.alpha),
            flux_gain_ * (stator_flux_.beta - leakage_inductance_ * last_current_.beta)};
  }
  AlphaBeta<Scalar> primary_flux() const { return stator_flux_; }
  /// The current model's own secondary flux (eqs 3-4) [Wb].
  AlphaBeta<Scalar> current_model_secondary_flux() const { return current_model_flux_; }

 private:
  /// lambda_s_ref = sigma Ls i + (Lm/Lr) lambda_r_cm.
  AlphaBeta<Scalar> reference(AlphaBeta<Scalar> current) const {
    return {leakage_inductance_ * current.alpha + current_model_flux_.alpha / flux_gain_,
            leakage_inductance_ * current.beta + current_model_flux_.beta / flux_gain_};
  }

  /// Eqs (3)-(4) as one complex equation z' = (a + j w) z + (Lm/Tr) i, a = -1/Tr,
  /// w = np pi v / h, integrated exactly with i and v held: z(Ts) = E z + (E - 1)/(a + j w) b i,
  /// E = e^{a Ts} (cos w Ts + j sin w Ts).
  void advance_current_model(AlphaBeta<Scalar> current, Scalar speed) {
    const Scalar a = -rotor_decay_;
    const Scalar w = electrical_rad_per_m_ * speed;
    const Scalar decay = std::exp(a * Ts_);
    const Scalar e_re = decay * std::cos(w * Ts_), e_im = decay * std::sin(w * Ts_);
    // (E - 1)/(a + j w) = (E - 1)(a - j w)/(a^2 + w^2)
    const Scalar n_re = e_re - Scalar(1), n_im = e_im;
    const Scalar den = a * a + w * w;
    const Scalar g_re = (n_re * a + n_im * w) / den, g_im = (n_im * a - n_re * w) / den;
    const Scalar u_re = current_to_flux_ * current.alpha, u_im = current_to_flux_ * current.beta;
    const Scalar z_re = current_model_flux_.alpha, z_im = current_model_flux_.beta;
    current_model_flux_ = {e_re * z_re - e_im * z_im + g_re * u_re - g_im * u_im,
                           e_re * z_im + e_im * z_re + g_re * u_im + g_im * u_re};
  }

  Scalar Rs_{}, flux_gain_{}, leakage_inductance_{}, rotor_decay_{}, current_to_flux_{};
  Scalar electrical_rad_per_m_{}, Ts_{};
  Scalar corrector_decay_ = Scalar(1), corrector_gain_{};
  AlphaBeta<Scalar> stator_flux_{};
  AlphaBeta<Scalar> last_current_{};
  AlphaBeta<Scalar> current_model_flux_{};
  Scalar speed_{};
};

}  // namespace enmpc
