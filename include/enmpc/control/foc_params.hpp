#pragma once
/// @file
/// Settings of the indirect rotor-flux-oriented control (foc.hpp).
///
/// Tuning of the defaults (LIM of Table 2, np = 4, Vdc = 400 V; tests/test_foc.cpp measures it):
///  * rotor (secondary) flux reference 0.2 Wb, i.e. id* = 0.2/Lm = 8.3 A; at 2 m/s the steady
///    voltage is ~ omega_e Ls id* ~ 250 V, under the 346 V linear limit sqrt(3)/2 Vdc;
///  * current loops by pole-zero cancellation at a 2000 rad/s bandwidth: Kp = sigma Ls wc,
///    Ki = R_sigma wc, R_sigma = Rs + (1 - sigma) Ls / Tr = 7.92 ohm (the decay rate of eqs 1-2
///    times sigma Ls), with speed-voltage decoupling feed-forward;
///  * speed PI placing the double pole of M s^2 + (D + Kp) s + Ki near 200 rad/s:
///    Kp = 2 M 200 - D ~ 1076 N/(m/s), Ki = M 200^2 ~ 111200 N/m; force limit +-700 N;
///  * carrier 5 kHz, one sample and one decision per carrier period.

#include <cmath>
#include <cstdint>

#include "enmpc/error.hpp"

#include "enmpc/control/loss_minimising_flux.hpp"
#include "enmpc/model/lim_parameters.hpp"

namespace enmpc {

template <typename Scalar>
struct FocParams {
  LimParameters<Scalar> model{};              ///< nominal motor model (Table 2)
  Scalar vdc = Scalar(400);                   ///< DC-link voltage [V] (eq 9 scaling)
  Scalar carrier_frequency = Scalar(5000);    ///< PWM carrier and sampling frequency [Hz]
  Scalar rotor_flux_reference = Scalar(0.2);  ///< |lambda_r|* [Wb]
  Scalar speed_kp = Scalar(5524);             ///< speed PI [N/(m/s)]
  Scalar speed_ki = Scalar(2780000);          ///< speed PI [N/m]
  Scalar force_max = Scalar(700);             ///< |F*| limit [N]
  Scalar current_kp = Scalar(15.8);           ///< d/q current PI [V/A]
  Scalar current_ki = Scalar(15840);          ///< d/q current PI [V/(A s)]
  Scalar current_max = Scalar(50);            ///< |i*| limit [A] (Section II-C)
  bool decoupling = true;  ///< add the speed-voltage feed-forward to the current loops
  /// kFixed: |lambda_r|* = rotor_flux_reference; kLossMinimising: lambda_r*(F*) of
  /// loss_minimising_flux.hpp from the speed PI's output F*.
  FluxReferenceRule flux_reference_rule = FluxReferenceRule::kFixed;
  LossMinimisingFluxParams<Scalar> loss_minimising_flux{};  ///< read with kLossMinimising

  constexpr Scalar carrier_period() const { return Scalar(1) / carrier_frequency; }

  Error validate() const {
    const auto finite_pos = [](Scalar x) { return std::isfinite(x) && x > 0; };
    const auto finite_nonneg = [](Scalar x) { return std::isfinite(x) && x >= 0; };
    if (model.validate() != Error::kNone) return Error::kFocModel;
    if (!finite_pos(vdc)) return Error::kFocNonPositiveVdc;
    // A subnormal frequency is finite and > 0 but its period is not.
    if (!finite_pos(carrier_frequency) || !finite_pos(carrier_period()))
      return Error::kFocNonPositiveCarrier;
    if (!finite_pos(rotor_flux_reference)) return Error::kFocNonPositiveFlux;
    if (!finite_nonneg(speed_kp) || !finite_nonneg(speed_ki) || !finite_nonneg(current_kp) ||
        !finite_nonneg(current_ki))
      return Error::kFocNegativeGain;
    if (!finite_pos(force_max) || !finite_pos(current_max)) return Error::kFocNonPositiveLimit;
    if (!(rotor_flux_reference / model.Lm < current_max)) return Error::kFocFluxNeedsTooMuchCurrent;
    if (flux_reference_rule == FluxReferenceRule::kLossMinimising) {
      if (const Error e = loss_minimising_flux.validate(); e != Error::kNone) return e;
      if (!(loss_minimising_flux.flux_max / model.Lm < current_max))
        return Error::kFocFluxNeedsTooMuchCurrent;
    }
    return Error::kNone;
  }
};

}  // namespace enmpc
