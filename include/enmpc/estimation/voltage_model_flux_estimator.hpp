#pragma once
/// @file
/// Voltage-model estimate of the secondary flux (eq 15):
///   lambda_s = integral(V_s - Rs i_s) dt,  lambda_r = (Lr/Lm)(lambda_s - sigma Ls i_s).
/// It uses the controller's (nominal) parameters, so a wrong Rs makes the pure integrator drift.

#include "enmpc/model/lim_parameters.hpp"
#include "enmpc/model/lim_state.hpp"

namespace enmpc {

template <typename Scalar>
class VoltageModelFluxEstimator {
 public:
  VoltageModelFluxEstimator() = default;
  /// `model` gives Rs, Ls, Lr, Lm (nominal values); `Ts` [s] is the update period.
  VoltageModelFluxEstimator(const LimParameters<Scalar>& model, Scalar Ts)
      : Rs_(model.Rs),
        flux_gain_(model.Lr / model.Lm),
        leakage_inductance_(model.sigma() * model.Ls),
        Ts_(Ts) {}

  /// Starts from primary flux `stator_flux` [Wb] and the current measured at that instant.
  void reset(AlphaBeta<Scalar> current, AlphaBeta<Scalar> stator_flux = {}) {
    stator_flux_ = stator_flux;
    last_current_ = current;
  }

  /// Advances one period: `voltage` [V] was applied over it (constant, so its integral is
  /// exact), `current` [A] is measured at its end (trapezoidal rule for the Rs i_s term).
  void update(AlphaBeta<Scalar> voltage, AlphaBeta<Scalar> current) {
    update(voltage, current, Ts_);
  }

  /// Advances `dt` [s] (several periods, when the samples between were unusable): `voltage`
  /// [V] is the mean applied over it, `current` [A] is measured at its end.
  void update(AlphaBeta<Scalar> voltage, AlphaBeta<Scalar> current, Scalar dt) {
    const Scalar half = dt / Scalar(2);
    stator_flux_.alpha += dt * voltage.alpha - Rs_ * half * (last_current_.alpha + current.alpha);
    stator_flux_.beta += dt * voltage.beta - Rs_ * half * (last_current_.beta + current.beta);
    last_current_ = current;
  }

  /// lambda_r = (Lr/Lm)(lambda_s - sigma Ls i_s) [Wb] at the last measured current (eq 15).
  AlphaBeta<Scalar> secondary_flux() const {
    return {flux_gain_ * (stator_flux_.alpha - leakage_inductance_ * last_current_.alpha),
            flux_gain_ * (stator_flux_.beta - leakage_inductance_ * last_current_.beta)};
  }
  AlphaBeta<Scalar> primary_flux() const { return stator_flux_; }

 private:
  Scalar Rs_{}, flux_gain_{}, leakage_inductance_{}, Ts_{};
  AlphaBeta<Scalar> stator_flux_{};
  AlphaBeta<Scalar> last_current_{};
};

}  // namespace enmpc
