#pragma once
/// @file
/// The loss-minimising secondary-flux reference lambda_r*(F) of the machine of eqs (1)-(7): the
/// flux magnitude that draws the least copper loss (primary + secondary) for a steady thrust F,
/// clamped and filtered (docs/controller.md, "Loss-minimising flux reference").
///
/// Steady state in the frame turning with the secondary flux (lambda_r on the d axis):
///   eqs 3-4:  0 = (Lm/Tr) i_d - lambda_r/Tr        ->  i_d = lambda_r / Lm
///   eq 6:     F = kf lambda_r i_q                  ->  i_q = F / (kf lambda_r)
///   lambda_r = Lr i_r + Lm i_s                     ->  i_rd = 0, i_rq = -(Lm/Lr) i_q
///   P_cu = (3/2) (Rs (i_d^2 + i_q^2) + Rr i_rq^2)   (amplitude-invariant alpha-beta, eq 9)
///        = (3/2) (Rs lambda_r^2 / Lm^2 + R_q F^2 / (kf^2 lambda_r^2)),  R_q = Rs + Rr (Lm/Lr)^2
/// dP_cu/dlambda_r = 0 gives the unique minimum on lambda_r > 0
///   lambda_r*^2 = Lm |F| / kf * sqrt(R_q / Rs),  i.e.  i_d / |i_q| = sqrt(R_q / Rs).
/// The speed does not enter: eqs (1)-(7) have no iron loss (D is a mechanical loss, the same
/// whatever the flux), so lambda_r* depends on F alone; the speed only bounds it through the
/// voltage the inverter can give (not handled: no field weakening).
/// The same form holds for the rotary induction machine on InductionParameters::
/// as_lim_parameters() (torque for force, kf = 3 p Lm / (2 Lr)); the PMSM has no flux to
/// choose (its magnet sets it).
///
/// Clamp: [flux_min, flux_max]. Without a floor the rule asks for no flux at no load, where the
/// machine could give no thrust until the flux is rebuilt (Tr later) and the flux angle is not
/// observable; the default floor is Table 2's rated secondary flux, 0.056 Wb. The ceiling is the
/// flux limit of Section II-C, 0.45 Wb.
/// Filter: the secondary flux follows a step of i_d with the secondary time constant Tr = Lr/Rr
/// (eqs 3-4), so the reference is the clamped target passed through a first-order lag of time
/// constant T_f (default Tr): a load step then asks for the flux change the machine makes when
/// its d current steps, never a flux step it cannot follow. The lag is discretised exactly
/// (lambda += (1 - exp(-dt/T_f)) (target - lambda)).
///
/// Header-only, no heap, no exceptions, no I/O.

#include <cmath>
#include <cstdint>

#include "enmpc/error.hpp"
#include "enmpc/model/lim_parameters.hpp"

namespace enmpc {

/// Where a controller's flux reference comes from.
enum class FluxReferenceRule : std::uint8_t {
  kFixed,           ///< the controller's fixed setting (today's behaviour, the default)
  kLossMinimising,  ///< lambda_r*(F) of this file, from the controller's own thrust reference
};

/// Settings of the loss-minimising rule.
template <typename Scalar>
struct LossMinimisingFluxParams {
  Scalar flux_min = Scalar(0.056);   ///< floor of lambda_r* [Wb] (Table 2: rated secondary flux)
  Scalar flux_max = Scalar(0.45);    ///< ceiling of lambda_r* [Wb] (Section II-C)
  Scalar time_constant = Scalar(0);  ///< T_f of the reference's lag [s]; 0: Tr = Lr/Rr

  Error validate() const {
    if (!std::isfinite(flux_min) || !(flux_min > 0)) return Error::kFluxRuleMinimum;
    if (!std::isfinite(flux_max) || !(flux_min <= flux_max)) return Error::kFluxRuleRange;
    if (!std::isfinite(time_constant) || !(time_constant >= 0)) return Error::kFluxRuleTime;
    return Error::kNone;
  }
};

/// R_q / Rs with R_q = Rs + Rr (Lm/Lr)^2: the q-axis resistance seen by i_q (primary plus
/// secondary referred to it) over the d-axis one, which carries no secondary current.
template <typename Scalar>
constexpr Scalar loss_resistance_ratio(const LimParameters<Scalar>& m) {
  const Scalar coupling = m.Lm / m.Lr;
  return (m.Rs + m.Rr * coupling * coupling) / m.Rs;
}

/// The unclamped minimiser lambda_r*(F) [Wb] of the steady copper loss at thrust F [N].
template <typename Scalar>
Scalar loss_minimising_flux(const LimParameters<Scalar>& m, Scalar thrust) {
  // lambda_r*^2 = Lm |F| / kf * sqrt(R_q / Rs)  (eqs 3-4, 6, 7 in the flux frame)
  return std::sqrt(m.Lm * std::fabs(thrust) / m.kf() * std::sqrt(loss_resistance_ratio(m)));
}

/// Steady copper loss [W] at secondary flux `flux` [Wb] > 0 and thrust F [N]:
/// (3/2)(Rs (i_d^2 + i_q^2) + Rr i_rq^2) with i_d = flux/Lm, i_q = F/(kf flux),
/// i_rq = -(Lm/Lr) i_q (eqs 3-4, 6, 7).
template <typename Scalar>
constexpr Scalar steady_copper_loss(const LimParameters<Scalar>& m, Scalar flux, Scalar thrust) {
  const Scalar id = flux / m.Lm;               // eqs 3-4
  const Scalar iq = thrust / (m.kf() * flux);  // eqs 6-7
  const Scalar irq = -(m.Lm / m.Lr) * iq;      // lambda_rq = Lr i_rq + Lm i_q = 0
  return Scalar(1.5) * (m.Rs * (id * id + iq * iq) + m.Rr * irq * irq);
}

/// Primary-flux magnitude |lambda_s| [Wb] in the steady state at secondary flux `flux` and
/// thrust F: lambda_s = (Lm/Lr) lambda_r + sigma Ls i_s (eq 15) with i_d = flux/Lm,
/// i_q = F/(kf flux), i.e. lambda_sd = Ls flux / Lm, lambda_sq = sigma Ls i_q. DTC's reference.
template <typename Scalar>
Scalar steady_primary_flux(const LimParameters<Scalar>& m, Scalar flux, Scalar thrust) {
  const Scalar d = m.Ls * flux / m.Lm;
  const Scalar q = m.sigma() * m.Ls * thrust / (m.kf() * flux);
  return std::sqrt(d * d + q * q);
}

/// The rule with its clamp and lag: configure once, then step() with the controller's thrust
/// reference every sampling period. A non-finite thrust or period keeps the reference as it is.
template <typename ScalarType>
class LossMinimisingFlux {
 public:
  using Scalar = ScalarType;

  Error configure(const LimParameters<Scalar>& model, const LossMinimisingFluxParams<Scalar>& p) {
    if (const Error e = p.validate(); e != Error::kNone) return e;
    model_ = model;
    params_ = p;
    time_constant_ = p.time_constant > 0 ? p.time_constant : model.Tr();
    reset();
    return Error::kNone;
  }

  /// Back to a start: the reference is `flux` (clamped), by default the floor.
  void reset(Scalar flux = Scalar(0)) { reference_ = clamp(std::isfinite(flux) ? flux : 0); }

  /// The clamped target lambda_r*(F) [Wb], before the lag.
  Scalar target(Scalar thrust) const { return clamp(loss_minimising_flux(model_, thrust)); }

  /// One period dt [s] of the lag towards target(thrust); returns the reference [Wb].
  Scalar step(Scalar thrust, Scalar dt) {
    if (!std::isfinite(thrust) || !std::isfinite(dt) || !(dt > 0)) return reference_;
    const Scalar gain = -std::expm1(-dt / time_constant_);  // 1 - exp(-dt/T_f)
    reference_ += gain * (target(thrust) - reference_);
    return reference_;
  }

  Scalar reference() const { return reference_; }
  Scalar time_constant() const { return time_constant_; }
  const LossMinimisingFluxParams<Scalar>& params() const { return params_; }

 private:
  Scalar clamp(Scalar flux) const {
    if (!(flux >= params_.flux_min)) return params_.flux_min;  // NaN too
    return flux > params_.flux_max ? params_.flux_max : flux;
  }

  LimParameters<Scalar> model_{};
  LossMinimisingFluxParams<Scalar> params_{};
  Scalar time_constant_ = Scalar(1);
  Scalar reference_ = Scalar(0.056);
};

}  // namespace enmpc
