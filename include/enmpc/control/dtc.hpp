#pragma once
/// @file
/// Classical direct torque (here: force) control, Takahashi & Noguchi, "A new quick-response and
/// high-efficiency control strategy of an induction motor", IEEE Trans. Ind. Appl. 22(5), 1986 --
/// the paper's baseline (its ref. [29]), with an outer PI speed loop giving the force reference.
///
/// Each sampling period Ts:
///  1. the primary flux is integrated from the voltage the controller applied over the last
///     period (it knows its switch state and Vdc) and the measured currents (eq 15, integral part);
///  2. the force is estimated as F = kf_s (lambda_s x i_s), kf_s = 3 np pi/(2h)
///     (stator_flux_estimator.hpp);
///  3. the PI speed loop gives F* (output limit, conditional-integration anti-windup);
///  4. a two-level flux comparator and a three-level force comparator, and the sector of
///     lambda_s, select the vector from the Takahashi table; a zero demand selects (0,0,0) or
///     (1,1,1), whichever is reached from the applied state with fewer transitions.
///
/// Tuning of the defaults (LIM of Table 2, np = 4, Vdc = 400 V; tests/test_dtc.cpp measures it
/// with the paper's experiment: 0 -> w in 0.2 s, load 350 N -> 500 N at 0.5 s):
///  * flux reference 0.16 Wb (|lambda_r| ~ 0.13 Wb): at 2 m/s the back-EMF omega_e |lambda_s|
///    (~150 V) leaves the 400 V active vectors enough margin to rotate the flux while zero
///    vectors are applied; with 0.24 Wb the 100 us DTC could not hold 2 m/s under 500 N;
///  * flux band +-0.01 Wb, force band +-150 N (half-widths): at Ts = 100 us one period of an
///    active vector moves F by several hundred newtons at 2 m/s, and with a narrower force band
///    the overshoot keeps selecting the reversing vector V(k-1), which costs far more force
///    than a zero vector (at 100 us and +-20 N the average force stalled near 400 N);
///  * speed PI Kp = 700 N/(m/s), Ki = 50000 N/m: closed loop M s^2 + (D + Kp) s + Ki with
///    M = 2.78 kg, D = 36 kg/s has a double pole near 134 rad/s (zeta ~ 1); slower loops
///    (Kp = 240..520) let the 350 N load at t = 0 run the unmagnetised mover backwards into a
///    region (back-EMF > Vdc) from which some sampling periods never recovered;
///  * force limit +-700 N (the nominal force is ~650 N, Section V), on the mean force: the
///    comparator holds the force between about F* - force_band and F* (it asks for more at
///    F* - band and stops at F*), so its mean sits ~band/2 below F*, and a PI limited at
///    700 N left the mean force at ~583 N (Ts = 100 us, +-150 N): under the paper's 500 N the
///    mover stalled at 2.28 m/s against a 3 m/s reference that ENMPC holds. The speed PI is
///    therefore limited at force_max + force_band (DtcForceLimit::kMeanForce, the default);
///    kReference limits F* itself at force_max (studies/baselines/README.md).
/// The same defaults work at Ts = 10..100 us. Swept (studies/baselines/README.md):
/// the bands minimising ripple x transitions are these at 25 and 100 us and +-0.005 Wb / +-75 N
/// at 10 and 50 us; these defaults stay within 1.32x of that product at every Ts.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "enmpc/error.hpp"

#include "enmpc/control/lim_measurement.hpp"
#include "enmpc/control/loss_minimising_flux.hpp"
#include "enmpc/control/pi_controller.hpp"
#include "enmpc/estimation/stator_flux_estimator.hpp"
#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/model/lim_parameters.hpp"

namespace enmpc {

/// The six active states of U (eq 10) in counter-clockwise order of their voltage angle,
/// 0, 60, ..., 300 deg. Eq (9) puts phase b at -120 deg and phase c at +120 deg, so this is
/// (1,0,0), (1,0,1), (0,0,1), (0,1,1), (0,1,0), (1,1,0).
inline constexpr std::array<SwitchIndex, 6> kActiveStatesByAngle{0, 5, 2, 4, 1, 3};

/// Sector 0..5 of an alpha-beta vector; sector k spans (k*60 - 30, k*60 + 30] deg, centred on
/// the k-th active vector of kActiveStatesByAngle (the textbook's sector k+1 around V(k+1)).
template <typename Scalar>
int sector_of(AlphaBeta<Scalar> x) {
  const Scalar pi = std::numbers::pi_v<Scalar>;
  Scalar angle = std::atan2(x.beta, x.alpha) + pi / Scalar(6);  // shift so sector 0 starts at 0
  if (!std::isfinite(angle)) return 0;  // a NaN flux: casting it to int is undefined
  if (angle < 0) angle += Scalar(2) * pi;
  int sector = static_cast<int>(angle / (pi / Scalar(3)));
  return sector >= 6 ? sector - 6 : (sector < 0 ? 0 : sector);
}

/// Flux demand of the two-level comparator.
enum class FluxDemand : std::int8_t { kDecrease = 0, kIncrease = 1 };
/// Force demand of the three-level comparator.
enum class ForceDemand : std::int8_t { kDecrease = -1, kHold = 0, kIncrease = 1 };

/// Takahashi's table: the active vector to apply in `sector` (0..5), or kZeroLow as a
/// placeholder for "a zero vector" (the caller chooses 000 or 111).
///   flux up,   force up:   V(k+1)      flux down, force up:   V(k+2)
///   flux up,   force down: V(k-1)      flux down, force down: V(k-2)
///   force hold: zero vector
/// with V(k) the active vector at the centre of sector k and indices modulo 6.
constexpr SwitchIndex takahashi_vector(int sector, FluxDemand flux, ForceDemand force) {
  if (force == ForceDemand::kHold) return kZeroLow;
  const int up = force == ForceDemand::kIncrease ? 1 : -1;
  const int shift = flux == FluxDemand::kIncrease ? up : 2 * up;
  return kActiveStatesByAngle[static_cast<std::size_t>(((sector + shift) % 6 + 6) % 6)];
}

/// The zero state reached from `applied` with fewer leg transitions (ties: 000).
constexpr SwitchIndex nearest_zero_state(SwitchIndex applied) {
  return transitions(applied, kZeroHigh) < transitions(applied, kZeroLow) ? kZeroHigh : kZeroLow;
}

/// What force_max bounds (see the file comment).
enum class DtcForceLimit : std::uint8_t {
  kMeanForce,  ///< the mean force: the speed PI's output is limited at force_max + force_band
  kReference,  ///< F* itself: the PI is limited at force_max (the mean stops ~band/2 short)
};

/// Settings of the DTC; defaults are the tuning described in the file comment.
template <typename Scalar>
struct DtcParams {
  LimParameters<Scalar> model{};         ///< nominal motor model (Table 2): Rs, np, h
  Scalar vdc = Scalar(400);              ///< DC-link voltage [V], active-vector amplitude (eq 9)
  Scalar Ts = Scalar(100e-6);            ///< DTC sampling period [s]
  Scalar flux_reference = Scalar(0.16);  ///< primary-flux magnitude reference [Wb]
  Scalar flux_band = Scalar(0.01);       ///< flux comparator half-width [Wb]
  Scalar force_band = Scalar(150);       ///< force comparator half-width [N]
  Scalar speed_kp = Scalar(1354);        ///< speed PI proportional gain [N/(m/s)]
  Scalar speed_ki = Scalar(173750);      ///< speed PI integral gain [N/m]
  Scalar force_max = Scalar(700);        ///< force limit [N], on the mean force or on F*
  DtcForceLimit force_limit = DtcForceLimit::kMeanForce;  ///< what force_max bounds
  /// kFixed: |lambda_s|* = flux_reference; kLossMinimising: the secondary flux lambda_r*(F) of
  /// loss_minimising_flux.hpp from the DTC's own force estimate F = kf_s (lambda_s x i_s), lagged
  /// by the rule (the speed PI's F* sits ~force_band/2 above the mean force the comparator
  /// gives, which overshot the flux by 9 %), turned into the primary-flux magnitude of that
  /// steady state, |lambda_s|* = |(Ls/Lm) lambda_r*, sigma Ls iq|, iq = F*/(kf lambda_r*) (the
  /// smooth F* here: the estimate's ripple would enter the flux reference unfiltered).
  FluxReferenceRule flux_reference_rule = FluxReferenceRule::kFixed;
  LossMinimisingFluxParams<Scalar> loss_minimising_flux{};  ///< read with kLossMinimising

  Error validate() const {
    const auto finite_pos = [](Scalar x) { return std::isfinite(x) && x > 0; };
    const auto finite_nonneg = [](Scalar x) { return std::isfinite(x) && x >= 0; };
    if (model.validate() != Error::kNone) return Error::kDtcModel;
    if (!finite_pos(vdc)) return Error::kDtcNonPositiveVdc;
    if (!finite_pos(Ts)) return Error::kDtcNonPositiveTs;
    if (!finite_pos(flux_reference)) return Error::kDtcNonPositiveFlux;
    if (!finite_nonneg(flux_band) || !finite_nonneg(force_band)) return Error::kDtcNegativeBand;
    if (!finite_nonneg(speed_kp) || !finite_nonneg(speed_ki)) return Error::kDtcSpeedLoop;
    if (!finite_pos(force_max)) return Error::kDtcNonPositiveForceMax;
    if (!std::isfinite(force_reference_max())) return Error::kDtcNonPositiveForceMax;
    if (flux_reference_rule == FluxReferenceRule::kLossMinimising)
      return loss_minimising_flux.validate();
    return Error::kNone;
  }

  /// |F*| limit of the speed PI [N].
  Scalar force_reference_max() const {
    return force_limit == DtcForceLimit::kMeanForce ? force_max + force_band : force_max;
  }
};

/// What the DTC decided (its pattern: switch_state held over the period), with the internal
/// signals for traces.
template <typename Scalar>
struct DtcDecision : Decision<Scalar> {
  SwitchIndex switch_state = kZeroLow;  ///< index into U (eq 10), held over the coming period
  Scalar force_reference{};             ///< F* from the speed PI [N]
  Scalar force_estimate{};              ///< kf_s (lambda_s x i_s) [N]
  Scalar flux_estimate{};               ///< |lambda_s| [Wb]
  Scalar flux_reference{};              ///< |lambda_s|* the comparator used [Wb]
  int sector = 0;                       ///< sector of lambda_s, 0..5
  FluxDemand flux_demand = FluxDemand::kIncrease;
  ForceDemand force_demand = ForceDemand::kHold;
};

template <typename ScalarType>
class Dtc {
 public:
  using Scalar = ScalarType;
  /// It measures the primary current and the speed (measured.i_alpha, i_beta, v) and reads
  /// w(k); the flux entries are not read (DTC integrates its own primary flux, eq 15).
  using Input = LimMeasurement<Scalar>;
  using Output = DtcDecision<Scalar>;

  Dtc() = default;
  explicit Dtc(const DtcParams<Scalar>& params) { configure(params); }

  /// Sets up the controller; with invalid settings every step returns a zero state and a fault.
  Error configure(const DtcParams<Scalar>& params) {
    params_ = params;
    error_ = params.validate();
    if (error_ != Error::kNone) return error_;
    estimator_ = StatorFluxEstimator<Scalar>(params.model, params.Ts);
    voltages_ = voltage_table(params.vdc);
    PiParams<Scalar> pi;
    pi.kp = params.speed_kp;
    pi.ki = params.speed_ki;
    pi.output_min = -params.force_reference_max();
    pi.output_max = params.force_reference_max();
    speed_loop_.configure(pi);
    loss_minimising_ = params.flux_reference_rule == FluxReferenceRule::kLossMinimising;
    if (loss_minimising_) error_ = flux_rule_.configure(params.model, params.loss_minimising_flux);
    reset();
    return error_;
  }

  /// Back to a start: the inverter holds `applied`, the primary flux is `stator_flux` [Wb];
  /// the first step only records the current (nothing was applied before it).
  void reset(SwitchIndex applied = kZeroLow, AlphaBeta<Scalar> stator_flux = {}) {
    applied_ = applied < kSwitchStateCount ? applied : kZeroLow;
    estimator_.reset({}, stator_flux);
    speed_loop_.reset();
    flux_rule_.reset();
    flux_demand_ = FluxDemand::kIncrease;
    force_demand_ = ForceDemand::kHold;
    started_ = false;
    fault_steps_ = 0;
  }

  DtcDecision<Scalar> step(const Input& input) {
    DtcDecision<Scalar> decision;
    if (error_ != Error::kNone || !is_finite(input)) return fault(decision);
    const AlphaBeta<Scalar> current{input.measured.i_alpha, input.measured.i_beta};
    const Scalar speed = input.measured.v, speed_reference = input.w[0];
    if (started_) {
      estimator_.update(voltages_[applied_], current);  // eq 15, over the last period
    } else {
      estimator_.reset(current, estimator_.primary_flux());
      started_ = true;
    }
    const AlphaBeta<Scalar> flux = estimator_.primary_flux();
    if (!std::isfinite(flux.alpha) || !std::isfinite(flux.beta)) {
      // Finite but absurd currents (~1e300 A) overflowed the integral of eq 15: start it again
      // from zero flux rather than carry NaN for good.
      estimator_.reset({}, {});
      return fault(decision);
    }
    decision.flux_estimate = estimator_.flux_magnitude();
    decision.force_estimate = estimator_.force();
    decision.force_reference =
        speed_loop_.step(speed_reference - speed, params_.Ts);  // PI speed loop

    decision.flux_reference = params_.flux_reference;
    if (loss_minimising_) {
      const Scalar rotor_flux = flux_rule_.step(decision.force_estimate, params_.Ts);
      decision.flux_reference =
          steady_primary_flux(params_.model, rotor_flux, decision.force_reference);
    }
    // Two-level flux comparator: hold the demand inside +-flux_band.
    const Scalar flux_error = decision.flux_reference - decision.flux_estimate;
    if (flux_error >= params_.flux_band) flux_demand_ = FluxDemand::kIncrease;
    if (flux_error <= -params_.flux_band) flux_demand_ = FluxDemand::kDecrease;
    // Three-level force comparator: +-1 beyond +-force_band, back to 0 when the error
    // crosses zero (Takahashi & Noguchi 1986, Fig. 3).
    const Scalar force_error = decision.force_reference - decision.force_estimate;
    if (force_error >= params_.force_band) {
      force_demand_ = ForceDemand::kIncrease;
    } else if (force_error <= -params_.force_band) {
      force_demand_ = ForceDemand::kDecrease;
    } else if ((force_demand_ == ForceDemand::kIncrease && force_error <= 0) ||
               (force_demand_ == ForceDemand::kDecrease && force_error >= 0)) {
      force_demand_ = ForceDemand::kHold;
    }

    decision.sector = sector_of(flux);
    decision.flux_demand = flux_demand_;
    decision.force_demand = force_demand_;
    decision.switch_state = force_demand_ == ForceDemand::kHold
                                ? nearest_zero_state(applied_)
                                : takahashi_vector(decision.sector, flux_demand_, force_demand_);
    applied_ = decision.switch_state;
    decision.pattern = SwitchingPattern<Scalar>::hold(applied_, params_.Ts);
    return decision;
  }

  const DtcParams<Scalar>& params() const { return params_; }
  Error error() const { return error_; }
  Scalar period() const { return params_.Ts; }
  int reference_count() const { return 1; }  // w(k) only
  int reference_time(int) const { return 0; }
  StepCounters counters() const { return {fault_steps_, 0, 0, 0}; }
  /// Switch state held over the coming period.
  SwitchIndex applied() const { return applied_; }
  AlphaBeta<Scalar> primary_flux() const { return estimator_.primary_flux(); }
  std::uint32_t fault_steps() const { return fault_steps_; }

 private:
  static bool is_finite(const Input& in) {
    return std::isfinite(in.measured.i_alpha) && std::isfinite(in.measured.i_beta) &&
           std::isfinite(in.measured.v) && std::isfinite(in.w[0]);
  }

  /// A safe answer: the zero state nearest the applied one; flux and PI are left as they are.
  DtcDecision<Scalar>& fault(DtcDecision<Scalar>& decision) {
    ++fault_steps_;
    decision.switch_state = nearest_zero_state(applied_);
    decision.fault = true;
    applied_ = decision.switch_state;
    // Held over the period; over none with settings that have no period.
    decision.pattern =
        SwitchingPattern<Scalar>::hold(applied_, error_ == Error::kNone ? params_.Ts : Scalar(0));
    started_ = false;  // the current of this instant is unusable: restart the trapezoid
    return decision;
  }

  DtcParams<Scalar> params_{};
  Error error_ = Error::kNone;
  StatorFluxEstimator<Scalar> estimator_{};
  PiController<Scalar> speed_loop_{};
  std::array<AlphaBeta<Scalar>, kSwitchStateCount> voltages_{};
  bool loss_minimising_ = false;
  LossMinimisingFlux<Scalar> flux_rule_{};
  SwitchIndex applied_ = kZeroLow;
  FluxDemand flux_demand_ = FluxDemand::kIncrease;
  ForceDemand force_demand_ = ForceDemand::kHold;
  bool started_ = false;
  std::uint32_t fault_steps_ = 0;
};

static_assert(Controller<Dtc<double>> && Controller<Dtc<float>>);

}  // namespace enmpc
