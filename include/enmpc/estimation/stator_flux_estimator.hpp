#pragma once
/// @file
/// Voltage-model estimate of the primary (stator) flux, the integral part of eq (15):
///   lambda_s = integral(V_s - Rs i_s) dt,
/// and the electromagnetic force from primary flux and current, as DTC uses it:
///   F_e = kf_s (lambda_alpha_s i_beta_s - lambda_beta_s i_alpha_s),  kf_s = 3 np pi / (2 h).
/// Derivation: lambda_s = sigma Ls i_s + (Lm/Lr) lambda_r (eq 15 solved for lambda_s), and the
/// cross product i_s x i_s = 0, so lambda_s x i_s = (Lm/Lr) lambda_r x i_s; eq (6)-(7) then give
/// F_e = kf (lambda_r x i_s) = (3 np Lm pi/(2 Lr h)) (Lr/Lm)(lambda_s x i_s) = kf_s (lambda_s x
/// i_s).

#include <cmath>
#include <numbers>

#include "enmpc/model/lim_parameters.hpp"
#include "enmpc/model/lim_state.hpp"

namespace enmpc {

/// Primary-flux force constant kf_s = 3 np pi / (2 h) [N/(Wb A)] = kf Lr/Lm (eq 7).
template <typename Scalar>
constexpr Scalar primary_flux_force_constant(const LimParameters<Scalar>& p) {
  return Scalar(3) * p.np * std::numbers::pi_v<Scalar> / (Scalar(2) * p.h);
}

/// F_e = kf_s (lambda_alpha_s i_beta_s - lambda_beta_s i_alpha_s) [N] (eq 6 in primary flux).
template <typename Scalar>
constexpr Scalar primary_flux_force(Scalar kf_s, AlphaBeta<Scalar> stator_flux,
                                    AlphaBeta<Scalar> current) {
  return kf_s * (stator_flux.alpha * current.beta - stator_flux.beta * current.alpha);
}

template <typename Scalar>
class StatorFluxEstimator {
 public:
  StatorFluxEstimator() = default;
  /// `model` gives Rs, np, h (nominal values); `Ts` [s] is the update period.
  StatorFluxEstimator(const LimParameters<Scalar>& model, Scalar Ts)
      : Rs_(model.Rs), kf_s_(primary_flux_force_constant(model)), Ts_(Ts) {}

  /// Starts from primary flux `stator_flux` [Wb] with `current` [A] measured at that instant.
  void reset(AlphaBeta<Scalar> current, AlphaBeta<Scalar> stator_flux = {}) {
    stator_flux_ = stator_flux;
    last_current_ = current;
  }

  /// Advances one period: `voltage` [V] was applied over it (held, so its integral is exact),
  /// `current` [A] is measured at its end (trapezoidal rule for Rs i_s). Returns false and
  /// changes nothing if an input is not finite.
  bool update(AlphaBeta<Scalar> voltage, AlphaBeta<Scalar> current) {
    if (!std::isfinite(voltage.alpha) || !std::isfinite(voltage.beta) ||
        !std::isfinite(current.alpha) || !std::isfinite(current.beta))
      return false;
    const Scalar half = Ts_ / Scalar(2);
    stator_flux_.alpha +=
        Ts_ * voltage.alpha - Rs_ * half * (last_current_.alpha + current.alpha);  // eq 15
    stator_flux_.beta +=
        Ts_ * voltage.beta - Rs_ * half * (last_current_.beta + current.beta);  // eq 15
    last_current_ = current;
    return true;
  }

  /// lambda_s [Wb].
  AlphaBeta<Scalar> primary_flux() const { return stator_flux_; }
  /// |lambda_s| [Wb].
  Scalar flux_magnitude() const { return std::hypot(stator_flux_.alpha, stator_flux_.beta); }
  /// F_e = kf_s (lambda_s x i_s) at the last measured current [N].
  Scalar force() const { return primary_flux_force(kf_s_, stator_flux_, last_current_); }
  AlphaBeta<Scalar> last_current() const { return last_current_; }
  Scalar force_constant() const { return kf_s_; }

 private:
  Scalar Rs_{}, kf_s_{}, Ts_{};
  AlphaBeta<Scalar> stator_flux_{};
  AlphaBeta<Scalar> last_current_{};
};

}  // namespace enmpc
