#pragma once
/// @file
/// Settings of the long-horizon current FCS-MPC (fcs_mpc.hpp).
///
/// Defaults (LIM of Table 2, Vdc = 400 V), chosen so that every controller of a comparison runs
/// at the same flux and with the same speed loop:
///  * secondary-flux reference 0.2 Wb and the speed PI of FOC (foc_params.hpp): the outer loop
///    is FOC's, only the inner current loop differs;
///  * sampling period 25 us (Geyer & Quevedo's), horizon N = 5, one RK4 sub-step per period in
///    the prediction (classical RK4, the plant's integrator);
///  * the speed PI's output limit 5000 N, not FOC's 700 N: this current loop tolerates a current
///    error that grows with lambda_u, and the speed loop must be free to ask for more current
///    than the ideal to get the thrust; the current limit (iq* clipped to sqrt(Imax^2 - id*^2))
///    is what binds. At FOC's 700 N a lambda_u of 100 A^2 and more locks the drive out at start;
///  * switching weight lambda_u in A^2 per leg transition: the knob that moves the controller
///    along its distortion-switching front (docs/controller.md).

#include <cmath>

#include "enmpc/control/loss_minimising_flux.hpp"
#include "enmpc/error.hpp"
#include "enmpc/model/lim_parameters.hpp"

namespace enmpc {

/// The longest horizon the fixed arrays hold (3 N leg positions in the lattice).
inline constexpr int kFcsMpcMaxHorizon = 12;

template <typename Scalar>
struct FcsMpcParams {
  LimParameters<Scalar> model{};              ///< nominal motor model (Table 2)
  Scalar vdc = Scalar(400);                   ///< DC-link voltage of eq (9) [V]
  Scalar sampling_period = Scalar(25e-6);     ///< Ts of the current controller [s]
  int horizon = 5;                            ///< N, prediction steps
  int long_steps = 0;                         ///< the last long_steps of the N are long ones
  int long_step_periods = 4;                  ///< a long step's length in Ts
  Scalar switching_weight = Scalar(0.05);     ///< lambda_u [A^2 per leg transition]
  int prediction_substeps = 1;                ///< RK4 steps per Ts in the prediction
  Scalar rotor_flux_reference = Scalar(0.2);  ///< |lambda_r|* [Wb] (fixed rule)
  Scalar speed_kp = Scalar(5524);             ///< speed PI [N/(m/s)], FOC's
  Scalar speed_ki = Scalar(2780000);          ///< speed PI [N/m], FOC's
  Scalar force_max = Scalar(5000);            ///< |F*| limit [N]: above what 50 A can make
  Scalar current_max = Scalar(50);            ///< |i*| limit [A] (Section II-C)
  long node_budget = 0;                       ///< nodes per step after the first leaf; 0: none
  int computation_delay = 0;                  ///< 0 or 1 period between sample and switching
  FluxReferenceRule flux_reference_rule = FluxReferenceRule::kFixed;
  LossMinimisingFluxParams<Scalar> loss_minimising_flux{};  ///< read with kLossMinimising

  Error validate() const {
    const auto finite_pos = [](Scalar x) { return std::isfinite(x) && x > 0; };
    const auto finite_nonneg = [](Scalar x) { return std::isfinite(x) && x >= 0; };
    if (model.validate() != Error::kNone) return Error::kFcsMpcModel;
    if (!finite_pos(vdc)) return Error::kFcsMpcNonPositiveVdc;
    if (!(sampling_period >= Scalar(1e-6) && sampling_period <= Scalar(1e-2)))
      return Error::kFcsMpcPeriodRange;
    if (horizon < 1 || horizon > kFcsMpcMaxHorizon) return Error::kFcsMpcHorizonRange;
    if (long_steps < 0 || long_steps > horizon || long_step_periods < 1 || long_step_periods > 64)
      return Error::kFcsMpcScheduleRange;
    if (!finite_pos(switching_weight)) return Error::kFcsMpcNonPositiveWeight;
    if (prediction_substeps < 1 || prediction_substeps > 16) return Error::kFcsMpcSubstepRange;
    if (!finite_pos(rotor_flux_reference)) return Error::kFcsMpcNonPositiveFlux;
    if (!finite_nonneg(speed_kp) || !finite_nonneg(speed_ki)) return Error::kFcsMpcNegativeGain;
    if (!finite_pos(force_max) || !finite_pos(current_max)) return Error::kFcsMpcNonPositiveLimit;
    if (!(rotor_flux_reference / model.Lm < current_max))
      return Error::kFcsMpcFluxNeedsTooMuchCurrent;
    if (node_budget < 0) return Error::kFcsMpcNegativeBudget;
    if (computation_delay < 0 || computation_delay > 1) return Error::kFcsMpcDelayRange;
    if (flux_reference_rule == FluxReferenceRule::kLossMinimising) {
      if (const Error e = loss_minimising_flux.validate(); e != Error::kNone) return e;
      if (!(loss_minimising_flux.flux_max / model.Lm < current_max))
        return Error::kFcsMpcFluxNeedsTooMuchCurrent;
    }
    return Error::kNone;
  }
};

}  // namespace enmpc
