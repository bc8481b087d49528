#pragma once
/// @file
/// The one error type of the core: why a parameter set or a setting is impossible. Every
/// validate() and configure() returns an Error (never throws); describe() gives its one-line
/// message (static storage, no allocation), which the CLI, the C interface and Python print.

#include <cstdint>

namespace enmpc {

/// Why a model or a controller cannot be set up; codes are grouped by what they are about.
enum class Error : std::uint8_t {
  kNone,           ///< valid
  kNotConfigured,  ///< a controller or search stepped before a successful configure()
  // LIM parameters (LimParameters, Table 2)
  kLimNotFinite,                    ///< a field is NaN or infinite
  kLimNonPositiveResistance,        ///< Rs or Rr <= 0
  kLimNonPositiveInductance,        ///< Ls, Lr or Lm <= 0
  kLimMagnetizingNotBelowCoupling,  ///< Lm >= sqrt(Ls*Lr), so sigma <= 0
  kLimNonPositivePolePitch,         ///< h <= 0
  kLimNonPositiveMass,              ///< M <= 0
  kLimNegativeFriction,             ///< D < 0
  kLimNonPositivePolePairs,         ///< np <= 0
  // LIM with end effects (LimEndEffectsParameters)
  kEndEffectsLim,                       ///< the LIM part is not physical (see lim.validate())
  kEndEffectsNotFinite,                 ///< primary length or leakage share NaN or infinite
  kEndEffectsNonPositivePrimaryLength,  ///< l <= 0
  kEndEffectsNonPositiveLeakage,        ///< a leakage inductance Lls or Llr <= 0
  kEndEffectsLeakageShareRange,         ///< the secondary share of the leakage outside (0, 1)
  // Induction machine (InductionParameters)
  kInductionNotFinite,                    ///< a field is NaN or infinite
  kInductionNonPositiveResistance,        ///< Rs or Rr <= 0
  kInductionNonPositiveInductance,        ///< Ls, Lr or Lm <= 0
  kInductionMagnetizingNotBelowCoupling,  ///< Lm >= sqrt(Ls Lr), so sigma <= 0
  kInductionNonPositivePolePairs,         ///< p <= 0
  kInductionNonPositiveInertia,           ///< J <= 0
  kInductionNegativeFriction,             ///< B < 0
  // PMSM (PmsmParameters)
  kPmsmNotFinite,              ///< a field is NaN or infinite
  kPmsmNonPositiveResistance,  ///< Rs <= 0
  kPmsmNonPositiveInductance,  ///< Ld or Lq <= 0
  kPmsmNegativeMagnetFlux,     ///< psi_PM < 0
  kPmsmNonPositivePolePairs,   ///< p <= 0
  kPmsmNonPositiveInertia,     ///< J <= 0
  kPmsmNegativeFriction,       ///< B < 0
  // Two-level inverter (TwoLevelParameters)
  kTwoLevelNonPositiveVdc,  ///< Vdc <= 0 or not finite
  // Three-level NPC inverter (Npc3Parameters)
  kNpc3NonPositiveVdc,          ///< Vdc <= 0 or not finite
  kNpc3NonPositiveCapacitance,  ///< C <= 0 or not finite
  // PI controller (PiParams)
  kPiNegativeGain,    ///< Kp or Ki negative or not finite
  kPiLimitsReversed,  ///< output_min > output_max, or a limit is NaN
  // ENMPC settings (EnmpcParams)
  kEnmpcNonPositiveTs,             ///< Ts <= 0 or not finite
  kEnmpcControlHorizonRange,       ///< Nu outside 1..kMaxControlHorizon
  kEnmpcPredictionStepsRange,      ///< N outside Nu..kMaxPredictionSteps
  kEnmpcStepMultipleRange,         ///< a step length outside 1..kMaxStepMultiple periods
  kEnmpcNegativeWeight,            ///< Q, Pi, K or a P_j negative or not finite
  kEnmpcNonPositiveLimit,          ///< flux or current limit <= 0 or not finite
  kEnmpcNonPositiveIntegralLimit,  ///< |E| limit <= 0 or NaN
  kEnmpcDelayRange,                ///< computation delay not 0 or 1 period
  kEnmpcTradeoffSetting,           ///< a setting of the trade-off formulation out of range
  kEnmpcCurrentWeight,             ///< the copper-loss weight Q_i negative or not finite
  kEnmpcNeutralPointWeight,        ///< the neutral-point weight Q_np negative or not finite
  // ENMPC search (EnmpcSearch::configure)
  kSearchFormulation,          ///< only the paper's objective (13) is implemented generically
  kSearchControlHorizonRange,  ///< kStateCount^Nu does not fit the 32-bit sequence index
  // DTC (DtcParams)
  kDtcModel,                ///< the controller's motor model is not physical
  kDtcNonPositiveVdc,       ///< Vdc <= 0 or not finite
  kDtcNonPositiveTs,        ///< Ts <= 0 or not finite
  kDtcNonPositiveFlux,      ///< flux reference <= 0 or not finite
  kDtcNegativeBand,         ///< a hysteresis band < 0 or not finite
  kDtcSpeedLoop,            ///< speed PI gains negative or not finite
  kDtcNonPositiveForceMax,  ///< force limit <= 0 or not finite
  // FOC (FocParams)
  kFocModel,                    ///< the controller's motor model is not physical
  kFocNonPositiveVdc,           ///< Vdc <= 0 or not finite
  kFocNonPositiveCarrier,       ///< carrier frequency or its period <= 0 or not finite
  kFocNonPositiveFlux,          ///< rotor flux reference <= 0 or not finite
  kFocNegativeGain,             ///< a PI gain negative or not finite
  kFocNonPositiveLimit,         ///< force or current limit <= 0 or not finite
  kFocFluxNeedsTooMuchCurrent,  ///< id* = flux/Lm is not below the current limit
  // PMSM FOC (PmsmFocParams)
  kPmsmFocModel,           ///< the controller's motor model is not physical (PmsmParameterError)
  kPmsmFocNonPositiveVdc,  ///< Vdc <= 0 or not finite
  kPmsmFocNonPositiveCarrier,    ///< carrier frequency or its period <= 0 or not finite
  kPmsmFocNonPositiveBandwidth,  ///< a loop bandwidth <= 0 or not finite
  kPmsmFocNonPositiveLimit,      ///< torque or current limit <= 0 or not finite
  kPmsmFocNoMagnet,              ///< psi_PM = 0: i_d = 0 control gives no torque
  // Linearised MPC (LmpcParams)
  kLmpcModel,                 ///< the prediction model is not a physical LIM
  kLmpcNonPositiveVdc,        ///< Vdc <= 0 or not finite
  kLmpcCarrierRange,          ///< carrier frequency outside [100, 100000] Hz or not finite
  kLmpcControlHorizonRange,   ///< Nu outside 1..kLmpcMaxControlHorizon
  kLmpcPredictionRange,       ///< N outside Nu..kLmpcMaxPredictionSteps
  kLmpcNegativeWeight,        ///< Q, Pi, K, flux weight or a slack weight negative or not finite
  kLmpcNonPositiveIncrement,  ///< R or the quadratic slack weight <= 0 (the QP must be strictly
                              ///< convex)
  kLmpcNonPositiveFlux,       ///< flux reference <= 0 or not finite
  kLmpcPolygonRange,          ///< polygon sides outside 12..24
  kLmpcNonPositiveLimit,      ///< flux or current limit <= 0 or not finite
  kLmpcSolverLimits,          ///< iteration limit < 1 or tolerance not in (0, 1e-3]
  // Converter devices (DeviceParameters)
  kDeviceNegativeEnergy,        ///< a switching energy < 0 or not finite
  kDeviceNonPositiveReference,  ///< reference current or voltage <= 0 or not finite
  kDeviceNegativeConduction,    ///< a threshold voltage or slope resistance < 0 or not finite
  // Loss-minimising flux reference (LossMinimisingFluxParams)
  kFluxRuleMinimum,  ///< minimum flux <= 0 or not finite
  kFluxRuleRange,    ///< minimum flux above the flux limit, or the limit not finite
  kFluxRuleTime,     ///< filter time constant < 0 or not finite
  // Long-horizon current FCS-MPC (FcsMpcParams)
  kFcsMpcModel,                    ///< the controller's motor model is not physical
  kFcsMpcNonPositiveVdc,           ///< Vdc <= 0 or not finite
  kFcsMpcPeriodRange,              ///< sampling period outside [1e-6, 1e-2] s or not finite
  kFcsMpcHorizonRange,             ///< N outside 1..kFcsMpcMaxHorizon
  kFcsMpcScheduleRange,            ///< long steps outside 0..N or their length outside 1..64
  kFcsMpcNonPositiveWeight,        ///< switching weight <= 0 or not finite
  kFcsMpcSubstepRange,             ///< prediction sub-steps outside 1..16
  kFcsMpcNonPositiveFlux,          ///< flux reference <= 0 or not finite
  kFcsMpcNegativeGain,             ///< a speed PI gain negative or not finite
  kFcsMpcNonPositiveLimit,         ///< force or current limit <= 0 or not finite
  kFcsMpcFluxNeedsTooMuchCurrent,  ///< id* = flux/Lm is not below the current limit
  kFcsMpcNegativeBudget,           ///< node budget < 0
  kFcsMpcDelayRange,               ///< computation delay not 0 or 1
};

/// Short text naming the violated condition and what is allowed.
constexpr const char* describe(Error error) {
  switch (error) {
    case Error::kNone:
      return "valid";
    case Error::kNotConfigured:
      return "not configured";
    case Error::kTwoLevelNonPositiveVdc:
      return "Vdc must be a finite number > 0 V";
    case Error::kLimNotFinite:
      return "every parameter must be a finite number";
    case Error::kLimNonPositiveResistance:
      return "Rs and Rr must be > 0 ohm";
    case Error::kLimNonPositiveInductance:
      return "Ls, Lr and Lm must be > 0 H";
    case Error::kLimMagnetizingNotBelowCoupling:
      return "Lm must be < sqrt(Ls*Lr) (leakage coefficient sigma > 0)";
    case Error::kLimNonPositivePolePitch:
      return "pole pitch h must be > 0 m";
    case Error::kLimNonPositiveMass:
      return "mover mass M must be > 0 kg";
    case Error::kLimNegativeFriction:
      return "friction coefficient D must be >= 0 kg/s";
    case Error::kLimNonPositivePolePairs:
      return "pole pairs np must be > 0";
    case Error::kEndEffectsLim:
      return "the LIM parameters are not physical";
    case Error::kEndEffectsNotFinite:
      return "primary length and leakage share must be finite numbers";
    case Error::kEndEffectsNonPositivePrimaryLength:
      return "primary length l must be > 0 m";
    case Error::kEndEffectsNonPositiveLeakage:
      return "leakage inductances Ls - Lm and Lr - Lm must be > 0 H";
    case Error::kEndEffectsLeakageShareRange:
      return "secondary leakage share must be in (0, 1)";
    case Error::kInductionNotFinite:
      return "every induction-machine parameter must be a finite number";
    case Error::kInductionNonPositiveResistance:
      return "Rs and Rr must be > 0 ohm";
    case Error::kInductionNonPositiveInductance:
      return "Ls, Lr and Lm must be > 0 H";
    case Error::kInductionMagnetizingNotBelowCoupling:
      return "Lm must be < sqrt(Ls*Lr) (leakage coefficient sigma > 0)";
    case Error::kInductionNonPositivePolePairs:
      return "pole pairs p must be > 0";
    case Error::kInductionNonPositiveInertia:
      return "inertia J must be > 0 kg m^2";
    case Error::kInductionNegativeFriction:
      return "friction coefficient B must be >= 0 N m s";
    case Error::kPmsmNotFinite:
      return "every PMSM parameter must be a finite number";
    case Error::kPmsmNonPositiveResistance:
      return "Rs must be > 0 ohm";
    case Error::kPmsmNonPositiveInductance:
      return "Ld and Lq must be > 0 H";
    case Error::kPmsmNegativeMagnetFlux:
      return "magnet flux psi_pm must be >= 0 Wb";
    case Error::kPmsmNonPositivePolePairs:
      return "pole pairs p must be > 0";
    case Error::kPmsmNonPositiveInertia:
      return "inertia J must be > 0 kg m^2";
    case Error::kPmsmNegativeFriction:
      return "friction coefficient B must be >= 0 N m s";
    case Error::kNpc3NonPositiveVdc:
      return "converter vdc must be a finite number > 0 V";
    case Error::kNpc3NonPositiveCapacitance:
      return "converter capacitance must be a finite number > 0 F";
    case Error::kPiNegativeGain:
      return "PI gains Kp and Ki must be finite and >= 0";
    case Error::kPiLimitsReversed:
      return "PI output limits must satisfy min <= max (and not be NaN)";
    case Error::kEnmpcNonPositiveTs:
      return "Ts must be a finite number > 0 s";
    case Error::kEnmpcControlHorizonRange:
      return "control horizon Nu must be in 1..6";
    case Error::kEnmpcPredictionStepsRange:
      return "the prediction schedule must have between Nu and 16 steps";
    case Error::kEnmpcStepMultipleRange:
      return "each prediction step must be 1..100 sampling periods long";
    case Error::kEnmpcNegativeWeight:
      return "Q, Pi, K and P_j must be finite and >= 0";
    case Error::kEnmpcNonPositiveLimit:
      return "flux and current limits must be finite and > 0";
    case Error::kEnmpcNonPositiveIntegralLimit:
      return "the |E| limit must be a finite number > 0";
    case Error::kEnmpcDelayRange:
      return "computation delay must be 0 or 1 period";
    case Error::kEnmpcTradeoffSetting:
      return "trade-off flux weight, flux reference and offset time must be finite and >= 0, "
             "the load observer time finite and > 0";
    case Error::kEnmpcCurrentWeight:
      return "the copper-loss weight Q_i (current_weight) must be a finite number >= 0 [1/A^2]";
    case Error::kEnmpcNeutralPointWeight:
      return "the neutral-point weight must be a finite number >= 0";
    case Error::kSearchFormulation:
      return "the generic ENMPC search implements the paper's objective only (formulation = paper)";
    case Error::kSearchControlHorizonRange:
      return "the control horizon is too long for this converter's number of switch states";
    case Error::kDtcModel:
      return "the controller's motor model is not physical";
    case Error::kDtcNonPositiveVdc:
      return "Vdc must be a finite number > 0 V";
    case Error::kDtcNonPositiveTs:
      return "DTC sampling period must be a finite number > 0 s";
    case Error::kDtcNonPositiveFlux:
      return "DTC flux reference must be a finite number > 0 Wb";
    case Error::kDtcNegativeBand:
      return "DTC flux and force bands must be finite and >= 0";
    case Error::kDtcSpeedLoop:
      return "DTC speed PI gains must be finite and >= 0";
    case Error::kDtcNonPositiveForceMax:
      return "DTC force limit must be a finite number > 0 N";
    case Error::kFocModel:
      return "the controller's motor model is not physical";
    case Error::kFocNonPositiveVdc:
      return "Vdc must be a finite number > 0 V";
    case Error::kFocNonPositiveCarrier:
      return "FOC carrier frequency must be a finite number > 0 Hz with a finite period";
    case Error::kFocNonPositiveFlux:
      return "FOC rotor flux reference must be a finite number > 0 Wb";
    case Error::kFocNegativeGain:
      return "FOC PI gains must be finite and >= 0";
    case Error::kFocNonPositiveLimit:
      return "FOC force and current limits must be finite and > 0";
    case Error::kFocFluxNeedsTooMuchCurrent:
      return "FOC flux reference / Lm must be below the current limit";
    case Error::kPmsmFocModel:
      return "the controller's PMSM model is not physical";
    case Error::kPmsmFocNonPositiveVdc:
      return "Vdc must be a finite number > 0 V";
    case Error::kPmsmFocNonPositiveCarrier:
      return "PMSM FOC carrier frequency must be a finite number > 0 Hz with a finite period";
    case Error::kPmsmFocNonPositiveBandwidth:
      return "PMSM FOC current and speed bandwidths must be finite and > 0 rad/s";
    case Error::kPmsmFocNonPositiveLimit:
      return "PMSM FOC torque and current limits must be finite and > 0";
    case Error::kPmsmFocNoMagnet:
      return "PMSM FOC needs a magnet flux psi_pm > 0 Wb";
    case Error::kLmpcModel:
      return "the controller's motor model is not physical";
    case Error::kLmpcNonPositiveVdc:
      return "Vdc must be a finite number > 0 V";
    case Error::kLmpcCarrierRange:
      return "LMPC carrier frequency must be in [100, 100000] Hz";
    case Error::kLmpcControlHorizonRange:
      return "LMPC control horizon Nu must be in 1..5";
    case Error::kLmpcPredictionRange:
      return "LMPC prediction horizon N must be in Nu..20";
    case Error::kLmpcNegativeWeight:
      return "LMPC weights Q, Pi, K, flux_weight and slack weights must be finite and >= 0";
    case Error::kLmpcNonPositiveIncrement:
      return "LMPC voltage-increment weight R and slack_quadratic must be finite numbers > 0";
    case Error::kLmpcNonPositiveFlux:
      return "LMPC flux reference must be a finite number > 0 Wb";
    case Error::kLmpcPolygonRange:
      return "LMPC polygon sides must be in 12..24";
    case Error::kLmpcNonPositiveLimit:
      return "flux and current limits must be finite and > 0";
    case Error::kLmpcSolverLimits:
      return "LMPC iteration limit must be >= 1 and tolerance in (0, 1e-3]";
    case Error::kDeviceNegativeEnergy:
      return "converter device switching energies e_on, e_off, e_rr must be finite and >= 0 J";
    case Error::kDeviceNonPositiveReference:
      return "converter device reference_current and reference_voltage must be finite and > 0";
    case Error::kDeviceNegativeConduction:
      return "converter device threshold voltages (V) and slope resistances (ohm) must be "
             "finite and >= 0";
    case Error::kFluxRuleMinimum:
      return "loss-minimising flux: flux_reference_min must be a finite number > 0 Wb";
    case Error::kFluxRuleRange:
      return "loss-minimising flux: flux_reference_min must not exceed the flux limit (finite)";
    case Error::kFluxRuleTime:
      return "loss-minimising flux: flux_reference_time must be a finite number >= 0 s "
             "(0 = the secondary time constant Lr/Rr)";
    case Error::kFcsMpcModel:
      return "FCS-MPC motor model is not physical";
    case Error::kFcsMpcNonPositiveVdc:
      return "FCS-MPC Vdc must be finite and > 0";
    case Error::kFcsMpcPeriodRange:
      return "FCS-MPC sampling period must be in [1e-6, 1e-2] s";
    case Error::kFcsMpcHorizonRange:
      return "FCS-MPC horizon N must be in 1..12";
    case Error::kFcsMpcScheduleRange:
      return "FCS-MPC long_steps must be in 0..horizon and long_step_periods in 1..64";
    case Error::kFcsMpcNonPositiveWeight:
      return "FCS-MPC switching weight lambda_u must be finite and > 0 A^2";
    case Error::kFcsMpcSubstepRange:
      return "FCS-MPC prediction sub-steps must be in 1..16";
    case Error::kFcsMpcNonPositiveFlux:
      return "FCS-MPC flux reference must be finite and > 0";
    case Error::kFcsMpcNegativeGain:
      return "FCS-MPC speed PI gains must be finite and >= 0";
    case Error::kFcsMpcNonPositiveLimit:
      return "FCS-MPC force and current limits must be finite and > 0";
    case Error::kFcsMpcFluxNeedsTooMuchCurrent:
      return "FCS-MPC flux reference needs id* = flux/Lm at or above the current limit";
    case Error::kFcsMpcNegativeBudget:
      return "FCS-MPC node budget must be >= 0 (0 = none)";
    case Error::kFcsMpcDelayRange:
      return "FCS-MPC computation delay must be 0 or 1 periods";
  }
  return "unknown";
}

}  // namespace enmpc
