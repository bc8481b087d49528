#pragma once
/// @file
/// Long-horizon current FCS-MPC (Geyer & Quevedo, "Multistep finite control set model
/// predictive control for power electronics", IEEE TPEL 29(12), 2014; "Performance of multistep
/// FCS-MPC for power electronics", IEEE TPEL 30(3), 2015) for the LIM of eqs 1-7 on the
/// two-level inverter: a direct controller that scores what a drive engineer measures, the
/// current's distortion, against switching.
///
/// Every period Ts:
///   1. the outer loop of rotor_flux_outer_loop.hpp gives F*, lambda_r*, (id*, iq*), the
///      indirect rotor-flux angle theta and omega_e (FOC's speed loop and orientation);
///   2. the current reference over the horizon, i*(k+l) = e^{j(theta + omega_e l Ts)} (id* + j
///   iq*),
///      l = 1..N (with one period of computation delay: l = 2..N+1);
///   3. the prediction x(l+1) = A x(l) + B u(l) at the measured speed, frozen over the horizon,
///      from the model's own eqs 1-4 (current_mpc_lattice.hpp), starting at the measured current
///      and the run's flux (estimated by eq 15, or the plant's);
///   4. J(U) = sum ||i* - i||^2 + lambda_u sum ||u(l) - u(l-1)||^2 minimised exactly over all
///      8^N sequences by the sphere decoder (sphere_decoder.hpp), its radius started at the
///      previous solution shifted by one period;
///   5. u(k), the first element, is applied for the period (receding horizon).
/// No heap, no exceptions, no I/O: the lattice is a member (about 11 kB at kFcsMpcMaxHorizon =
/// 12), its construction's work arrays on the stack (about 20 kB).

#include <cmath>
#include <cstdint>

#include "enmpc/control/controller.hpp"
#include "enmpc/control/current_mpc_lattice.hpp"
#include "enmpc/control/fcs_mpc_params.hpp"
#include "enmpc/control/lim_measurement.hpp"
#include "enmpc/control/rotor_flux_outer_loop.hpp"
#include "enmpc/control/sphere_decoder.hpp"
#include "enmpc/inverter/switching_pattern.hpp"

namespace enmpc {

/// What the FCS-MPC decided, with its internal signals for traces.
template <typename Scalar>
struct FcsMpcDecision : Decision<Scalar> {
  RotorFluxReferences<Scalar> references{};  ///< F*, lambda_r*, (id*, iq*), theta, omega_e
  Scalar cost{};                             ///< J of the chosen sequence [A^2]
  long nodes = 0;                            ///< sphere-decoder nodes of this step
  bool budget_exhausted = false;             ///< the node budget stopped the search
};

template <typename ScalarType>
class FcsMpc {
 public:
  using Scalar = ScalarType;
  /// It reads the primary current, the flux (the run's estimate or the plant's) and the speed
  /// of the measured state, and w(k).
  using Input = LimMeasurement<Scalar>;
  using Output = FcsMpcDecision<Scalar>;
  static constexpr int kMaxDim = 3 * kFcsMpcMaxHorizon;

  FcsMpc() = default;
  explicit FcsMpc(const FcsMpcParams<Scalar>& params) { configure(params); }

  Error configure(const FcsMpcParams<Scalar>& params) {
    params_ = params;
    error_ = params.validate();
    if (error_ != Error::kNone) return error_;
    coefficients_ = LimCoefficients<Scalar>::from(params.model);
    RotorFluxOuterLoopParams<Scalar> outer;
    outer.model = params.model;
    outer.period = params.sampling_period;
    outer.rotor_flux_reference = params.rotor_flux_reference;
    outer.speed_kp = params.speed_kp;
    outer.speed_ki = params.speed_ki;
    outer.force_max = params.force_max;
    outer.current_max = params.current_max;
    outer.flux_reference_rule = params.flux_reference_rule;
    outer.loss_minimising_flux = params.loss_minimising_flux;
    error_ = outer_.configure(outer);
    reset();
    return error_;
  }

  /// Back to a start: integrators empty, the inverter at 000, no previous solution.
  void reset() { resume(Scalar(0), Scalar(0), kZeroLow); }
  /// Back to a known running state (a restart, a replay): orientation `angle` [rad], speed-PI
  /// integral `force_integral` [N], the inverter holding `applied` (also the committed state
  /// with a delay); no previous solution. An index outside U means 000.
  void resume(Scalar angle, Scalar force_integral, SwitchIndex applied) {
    outer_.reset(angle, force_integral);
    applied_ = kSwitchStates[applied < kSwitchStateCount ? applied : kZeroLow];
    committed_ = applied_;
    have_previous_ = false;
    counters_ = {};
  }
  /// What resume() takes, as it stands before the next step.
  Scalar angle() const { return outer_.angle(); }
  Scalar force_integral() const { return outer_.force_integral(); }
  SwitchIndex applied() const { return index_of(applied_); }

  FcsMpcDecision<Scalar> step(const Input& input) {
    FcsMpcDecision<Scalar> decision;
    if (error_ != Error::kNone || !is_finite(input)) return fault();
    const Scalar Ts = params_.sampling_period;
    const Scalar speed = input.measured.v;
    if (!outer_.step(speed, input.w[0], decision.references)) return fault();
    const RotorFluxReferences<Scalar>& r = decision.references;

    CurrentMpcInput<Scalar, kFcsMpcMaxHorizon> problem;
    const int m = params_.long_step_periods, substeps = params_.prediction_substeps;
    const CurrentPrediction<Scalar> one =
        current_prediction(coefficients_, speed, params_.vdc, Ts, substeps);
    CurrentPrediction<Scalar> long_step = one;
    if (params_.long_steps > 0 && m > 1)
      long_step =
          current_prediction(coefficients_, speed, params_.vdc, Ts * Scalar(m), substeps * m);
    problem.x = {input.measured.i_alpha, input.measured.i_beta, input.measured.lambda_alpha,
                 input.measured.lambda_beta};
    const int delay = params_.computation_delay;
    if (delay == 1) {  // the state at k+1, reached under the state committed a period ago
      problem.x = advance(one, problem.x, committed_);
      problem.previous = committed_;
    } else {
      problem.previous = applied_;
    }
    problem.horizon = params_.horizon;
    problem.switching_weight = params_.switching_weight;
    const int first_long = params_.horizon - params_.long_steps;
    int elapsed = delay;  // [Ts] from the sample to the end of the step
    for (int l = 0; l < params_.horizon; ++l) {
      const bool is_long = l >= first_long;
      problem.prediction[l] = is_long ? long_step : one;
      problem.error_weight[l] = is_long ? Scalar(m) : Scalar(1);
      elapsed += is_long ? m : 1;
      const Scalar angle = r.angle + r.electrical_speed * Ts * Scalar(elapsed);
      const Scalar c = std::cos(angle), s = std::sin(angle);
      problem.reference[l] = {c * r.id - s * r.iq, s * r.id + c * r.iq};
    }
    lattice_ = current_mpc_lattice(problem);
    const CurrentMpcLattice<Scalar, kFcsMpcMaxHorizon>& lattice = lattice_;
    if (!lattice.valid) return fault();

    // The previous solution shifted by one period (its last step repeated) starts the radius.
    LatticePoint<kMaxDim> incumbent{};
    const int n = 3 * params_.horizon;
    for (int j = 0; j < n; ++j)
      incumbent[j] = have_previous_ ? previous_[j + 3 < n ? j + 3 : j] : 0;
    const SphereDecoderResult<Scalar, kMaxDim> best =
        sphere_decode(lattice.lattice, have_previous_ ? &incumbent : nullptr, params_.node_budget);
    previous_ = best.u;
    have_previous_ = true;
    decision.cost = best.cost + lattice.offset;
    decision.nodes = best.nodes;
    decision.budget_exhausted = !best.complete;
    counters_.nodes += static_cast<std::uint64_t>(best.nodes);
    if (!best.complete) ++counters_.budget_exhausted_steps;

    const SwitchVector chosen{best.u[0], best.u[1], best.u[2]};
    if (delay == 1) {  // apply what was committed, commit the new decision
      decision.pattern = SwitchingPattern<Scalar>::hold(index_of(committed_), Ts);
      applied_ = committed_;
      committed_ = chosen;
    } else {
      decision.pattern = SwitchingPattern<Scalar>::hold(index_of(chosen), Ts);
      applied_ = chosen;
    }
    return decision;
  }

  const FcsMpcParams<Scalar>& params() const { return params_; }
  Error error() const { return error_; }
  Scalar period() const { return params_.sampling_period; }
  int reference_count() const { return 1; }  // w(k) only
  int reference_time(int) const { return 0; }
  StepCounters counters() const { return counters_; }
  /// The lattice problem of the last step (tests compare its solution with enumeration).
  const CurrentMpcLattice<Scalar, kFcsMpcMaxHorizon>& last_lattice() const { return lattice_; }

 private:
  static SwitchIndex index_of(SwitchVector u) {
    for (int s = 0; s < kSwitchStateCount; ++s)
      if (kSwitchStates[s] == u) return static_cast<SwitchIndex>(s);
    return kZeroLow;
  }
  static std::array<Scalar, 4> advance(const CurrentPrediction<Scalar>& p,
                                       const std::array<Scalar, 4>& x, SwitchVector u) {
    const Scalar legs[3] = {Scalar(u.u1), Scalar(u.u2), Scalar(u.u3)};
    std::array<Scalar, 4> next{};
    for (int i = 0; i < 4; ++i) {
      Scalar s = 0;
      for (int j = 0; j < 4; ++j) s += p.A[i][j] * x[j];
      for (int j = 0; j < 3; ++j) s += p.B[i][j] * legs[j];
      next[i] = s;
    }
    return next;
  }
  /// A safe answer: 000 over the period, the fault flag raised.
  FcsMpcDecision<Scalar> fault() {
    ++counters_.fault_steps;
    FcsMpcDecision<Scalar> decision;
    decision.fault = true;
    decision.pattern = SwitchingPattern<Scalar>::hold(
        kZeroLow, error_ == Error::kNone ? params_.sampling_period : Scalar(0));
    applied_ = committed_ = kSwitchStates[kZeroLow];
    have_previous_ = false;
    return decision;
  }
  static bool is_finite(const Input& in) {
    return std::isfinite(in.measured.i_alpha) && std::isfinite(in.measured.i_beta) &&
           std::isfinite(in.measured.lambda_alpha) && std::isfinite(in.measured.lambda_beta) &&
           std::isfinite(in.measured.v) && std::isfinite(in.w[0]);
  }

  FcsMpcParams<Scalar> params_{};
  Error error_ = Error::kNone;
  LimCoefficients<Scalar> coefficients_{};
  RotorFluxOuterLoop<Scalar> outer_{};
  SwitchVector applied_{0, 0, 0}, committed_{0, 0, 0};
  LatticePoint<kMaxDim> previous_{};
  bool have_previous_ = false;
  CurrentMpcLattice<Scalar, kFcsMpcMaxHorizon> lattice_{};  // a member: no 20 kB stack frame
  StepCounters counters_{};
};

static_assert(Controller<FcsMpc<double>>);

}  // namespace enmpc
