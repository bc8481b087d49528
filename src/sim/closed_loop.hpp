#pragma once
// The closed loop of Fig. 2 for any Machine x Converter, once: the converter applies the
// controller's switching, the plant (classical RK4 over the machine, integrators.hpp) and the
// converter's own state (a neutral point) advance by sub-steps, the controller observes.
// `enmpc run`/`sweep` (simulate()), the recorded states of `enmpc bench` (recorded_steps.hpp)
// and `enmpc rt` all step this loop; only what they do around a step differs.
//
// One control step k is decide() then apply(): decide() samples the plant at t = k Tc and asks
// the controller (rt times it alone); apply() integrates over [t, t + Tc) and reports the
// step's row. tests/test_golden.cpp pins the outputs of the default run and of every
// scenario byte for byte (tests/data/golden.json).

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

#include "drive_rk4.hpp"
#include "energy_ledger.hpp"
#include "enmpc/inverter/converter.hpp"
#include "enmpc/inverter/switching_pattern.hpp"
#include "enmpc/model/integrators.hpp"
#include "enmpc/model/machine.hpp"
#include "error_quadrature.hpp"
#include "loop_controller.hpp"
#include "plant_point.hpp"
#include "profiles.hpp"
#include "scenario.hpp"
#include "trace_sink.hpp"

namespace enmpc::sim {

// A plant state this far beyond the drive's limits is no longer a motor but a diverging
// integration (a stiff plant with too few sub-steps, absurd parameters): the run stops there
// rather than going on until the numbers overflow.
inline constexpr double kDivergenceFactor = 100;  // x the flux and current limits
inline constexpr double kDivergenceSpeed = 1000;  // [m/s] or [rad/s]

// What the trace shows of any machine: primary current, flux and speed in the LimState
// layout (for the LIM, its state itself).
template <Machine M>
LimState<double> drive_view(const M& machine, const typename M::State& x) {
  const AlphaBeta<typename M::Scalar> i = machine.primary_current(x), flux = machine.flux(x);
  return {double(i.alpha), double(i.beta), double(flux.alpha), double(flux.beta),
          double(machine.speed(x))};
}

// One control step's result.
struct StepOutcome {
  TraceRow row;             // plant at t, switching over [t, t + Tc), load at t
  int state_changes = 0;    // segments whose switch state differs from the one before
  double peak_flux = 0;     // largest flux magnitude at any sub-step of the period [Wb]
  double peak_current = 0;  // largest |i_s| at any sub-step of the period [A]
  // Integral of (v - w)^2 over [t, t + Tc) and the largest |v - w| at any sub-step point of it,
  // w taken at each point's own time (error_quadrature.hpp; docs/metrics.md).
  double error_sq_integral = 0;    // [(m/s)^2 s]
  double peak_error = 0;           // [m/s]
  double current_sq_integral = 0;  // integral of |i_s|^2 over the period, the same way [A^2 s]
  double peak_neutral_point = 0;   // largest |v_np| at any sub-step of the period [V] (NPC)
  // The drive's energy over the period (energy_ledger.hpp, docs/model.md); all zero unless the
  // loop accounts energy (set_energy_accounting).
  EnergyLedger energy;
  bool violation = false;  // the plant exceeded a limit in the period
  bool failed = false;     // non-finite or diverged: the run stops here
  std::string failure;     // why, with the time (set only when failed)
};

template <Machine M, Converter C>
class ClosedLoop {
 public:
  using Controller = BasicLoopController<M, C>;
  static_assert(C::kLegs == 3, "the trace has three legs");

  // `scenario` gives reference, load, sub-steps and the drive's limits; it must outlive the
  // loop (its profiles are read, not copied: setup allocates nothing that grows with them).
  ClosedLoop(const M& machine, const C& converter, std::unique_ptr<Controller> controller,
             const Scenario& scenario)
      : machine_(machine),
        converter_(converter),
        controller_(std::move(controller)),
        reference_(&scenario.reference),
        load_(&scenario.load),
        substeps_(scenario.plant_substeps),
        flux_max_(effective_limits(scenario).flux_max),
        current_max_(effective_limits(scenario).current_max),
        period_(controller_->period()) {}

  double period() const { return period_; }  // Tc [s]
  long steps_done() const { return k_; }
  const typename M::State& plant() const { return x_; }
  const typename C::State& converter_state() const { return c_; }
  const M& machine() const { return machine_; }
  // Every sub-step point goes to `sink` from now on (nullptr: none); it must outlive the loop.
  void set_point_sink(PlantPointSink* sink) { points_ = sink; }
  // Whether apply() fills StepOutcome::energy (docs/model.md): off by default, since the four
  // RK4 stages' powers cost about a third of the paper's loop (bench/bench_closed_loop.cpp);
  // a caller that reads the ledger turns it on. Possible where the machine and the converter
  // model their power (every pair today).
  static constexpr bool kAccountsEnergy = HasPowerFlows<M> && HasDcLink<C>;
  void set_energy_accounting(bool on) { account_energy_ = on && kAccountsEnergy; }
  bool energy_accounting() const { return account_energy_; }
  Controller& controller() { return *controller_; }
  const Controller& controller() const { return *controller_; }

  // The controller decides the switching over [t, t + Tc) from the plant at t = k Tc.
  const SwitchingPattern<double>& decide() {
    t_ = static_cast<double>(k_) * period_;
    sampled_ = x_;
    sampled_neutral_point_ = neutral_point_voltage();
    load_now_ = (*load_)(t_);
    flux_estimate_ = controller_->secondary_flux_estimate();
    controller_->sense_converter(c_);
    pattern_ = controller_->step(t_, x_, load_now_);
    return pattern_;
  }

  // The converter applies the decided switching over the period; the controller observes the
  // plant at its end unless the step failed.
  const StepOutcome& apply() {
    StepOutcome& o = outcome_;
    o.state_changes = 0;
    int period_transitions = 0;
    double peak_flux = 0, peak_current = 0;
    peak_neutral_point_ = std::fabs(neutral_point_voltage());
    PeriodIntegrals integrals;
    o.energy = {};
    const StoredEnergy stored_at_start = account_energy_ ? stored_energy() : StoredEnergy{};
    double segment_start = t_;
    bool finite = true;
    for (int i = 0; i < pattern_.count && finite; ++i) {
      const SwitchSegment<double>& segment = pattern_.segments[i];
      if (account_energy_) add_switching_energy(previous_, segment.state, o.energy);
      period_transitions += converter_.transitions(previous_, segment.state);
      o.state_changes += segment.state != previous_;
      previous_ = segment.state;
      if (segment.duration <= 0) continue;
      // Sub-steps no longer than Tc / plant_substeps, whatever the segment's length.
      const int substeps =
          std::max(1, static_cast<int>(std::ceil(substeps_ * segment.duration / period_ - 1e-9)));
      finite = advance(segment.state, segment_start, segment.duration, substeps, peak_flux,
                       peak_current, integrals, o.energy);
      segment_start += segment.duration;
    }
    if (account_energy_) close_ledger(stored_at_start, o.energy);
    o.row = {t_,
             (*reference_)(t_),
             drive_view(machine_, sampled_),
             flux_estimate_,
             leg_duty(),
             period_transitions,
             double(machine_.thrust(sampled_)),
             load_now_,
             sampled_neutral_point_};
    o.peak_neutral_point = peak_neutral_point_;
    o.peak_flux = peak_flux;
    o.peak_current = peak_current;
    o.error_sq_integral = integrals.sum_sq;
    o.peak_error = integrals.peak;
    o.current_sq_integral = integrals.current_sq;
    o.violation = (M::kFluxLimited && peak_flux > flux_max_) || peak_current > current_max_;
    o.failed = false;
    ++k_;
    if (!finite) {
      o.failed = true;
      o.failure = fmt::format("plant state became non-finite between t = {:.6f} s and {:.6f} s", t_,
                              t_ + period_);
    } else if (std::string why = divergence(peak_flux, peak_current); !why.empty()) {
      o.failed = true;
      o.failure = fmt::format("plant state diverged between t = {:.6f} s and {:.6f} s: {}", t_,
                              t_ + period_, why);
    } else {
      controller_->observe(pattern_, x_);
    }
    return o;
  }

  const StepOutcome& step() {
    decide();
    return apply();
  }

 private:
  // Integrates over [start, start + duration) [s] with switch state u held, in `substeps` RK4
  // steps; the converter's own state advances alongside with the phase currents at each
  // sub-step's start. Updates the peaks and the speed error's and current's quadratures with every
  // sub-step point's state, the reference taken at that point's time; false if the state became
  // non-finite.
  bool advance(SwitchIndex u, double start, double duration, int substeps, double& peak_flux,
               double& peak_current, PeriodIntegrals& integrals, EnergyLedger& energy) {
    const double dt = duration / substeps;
    peak_flux = std::max(peak_flux, double(machine_.flux_magnitude(x_)));
    peak_current = std::max(peak_current, double(machine_.current_magnitude(x_)));
    integrals.add(double(machine_.speed(x_)) - (*reference_)(start),
                  double(machine_.current_magnitude(x_)), 0, substeps, dt);
    emit_point(u, start, 0, substeps, dt);
    for (int s = 0; s < substeps; ++s) {
      if constexpr (kAccountsEnergy) {
        if (account_energy_) {
          drive_rk4_step(machine_, converter_, u, x_, c_, load_now_, dt,
                         [&](const typename M::State& y, const typename C::State& c,
                             const typename M::State& dy,
                             double weight) { add_stage_power(u, y, c, dy, weight, energy); });
        } else {
          drive_rk4_step(machine_, converter_, u, x_, c_, load_now_, dt);
        }
      } else {
        drive_rk4_step(machine_, converter_, u, x_, c_, load_now_, dt);
      }
      peak_flux = std::max(peak_flux, double(machine_.flux_magnitude(x_)));
      peak_current = std::max(peak_current, double(machine_.current_magnitude(x_)));
      peak_neutral_point_ = std::max(peak_neutral_point_, std::fabs(neutral_point_voltage()));
      const double point = start + static_cast<double>(s + 1) * dt;  // [s]
      integrals.add(double(machine_.speed(x_)) - (*reference_)(point),
                    double(machine_.current_magnitude(x_)), s + 1, substeps, dt);
      emit_point(u, point, s + 1, substeps, dt);
    }
    return x_.is_finite();
  }

  // Stored energy of machine and dc link now [J].
  struct StoredEnergy {
    double magnetic = 0, capacitor = 0;
  };
  StoredEnergy stored_energy() const {
    if constexpr (kAccountsEnergy) {
      return {double(machine_.magnetic_energy(x_)), double(converter_.capacitor_energy(c_))};
    } else {
      return {};
    }
  }

  // The switching energy of the change from -> to at this instant, with the phase currents of
  // the plant now (the transition entering the period and every segment boundary).
  void add_switching_energy(SwitchIndex from, SwitchIndex to, EnergyLedger& energy) const {
    if constexpr (kAccountsEnergy) {
      if (from == to) return;
      energy.switching_loss += double(
          converter_.switching_energy(from, to, to_three_phase(machine_.primary_current(x_))));
    }
  }

  // One RK4 stage's powers times its weight [s] (drive_rk4.hpp).
  void add_stage_power(SwitchIndex u, const typename M::State& y, const typename C::State& c,
                       const typename M::State& dy, double weight, EnergyLedger& energy) const {
    if constexpr (kAccountsEnergy) {
      const PowerFlows<typename M::Scalar> p =
          machine_.power_flows(y, converter_.voltage(u, c), load_now_, dy);
      const ThreePhase<typename C::Scalar> i = to_three_phase(machine_.primary_current(y));
      energy.dc_input +=
          weight * double(converter_.link_voltage() * converter_.dc_link_current(u, c, i));
      energy.conduction_loss += weight * double(converter_.conduction_loss(u, i));
      energy.stator_copper += weight * double(p.stator_copper);
      energy.secondary_copper += weight * double(p.secondary_copper);
      energy.other_loss += weight * double(p.other_loss);
      energy.mechanical_output += weight * double(p.mechanical_output);
      energy.friction += weight * double(p.friction);
      energy.quasi_static_gap += weight * double(p.quasi_static_gap);
    }
  }

  // The period's ledger: stored energies as exact differences, end minus start, split into
  // machine and dc link; the dc link supplies the device losses besides the ideal
  // converter's power (the plant sees ideal switches, device_losses.hpp).
  void close_ledger(const StoredEnergy& start, EnergyLedger& energy) const {
    const StoredEnergy end = stored_energy();
    energy.magnetic_energy = end.magnetic - start.magnetic;
    energy.capacitor_energy = end.capacitor - start.capacitor;
    energy.dc_input += energy.switching_loss + energy.conduction_loss;
  }

  // Hands the plant now, point j of n sub-steps of dt [s] at time t [s], to the point sink.
  void emit_point(SwitchIndex u, double t, int j, int n, double dt) {
    if (!points_) return;
    PlantPoint p;
    p.t = t;
    p.j = j;
    p.n = n;
    p.dt = dt;
    p.u = u;
    const AlphaBeta<typename C::Scalar> v = converter_.voltage(u, c_);
    p.voltage = {double(v.alpha), double(v.beta)};
    const AlphaBeta<typename M::Scalar> i = machine_.primary_current(x_), flux = machine_.flux(x_);
    p.primary_current = {double(i.alpha), double(i.beta)};
    p.flux = {double(flux.alpha), double(flux.beta)};
    p.speed = double(machine_.speed(x_));
    p.reference = (*reference_)(t);
    p.thrust = double(machine_.thrust(x_));
    p.load = load_now_;
    if constexpr (HasPowerFlows<M>) {
      const AlphaBeta<typename M::Scalar> ir = machine_.secondary_current(x_);
      p.secondary_current = {double(ir.alpha), double(ir.beta)};
      const PowerFlows<typename M::Scalar> f = machine_.power_flows(x_, v, load_now_);
      p.power = {double(f.electrical_input), double(f.stator_copper),   double(f.secondary_copper),
                 double(f.other_loss),       double(f.magnetic_power),  double(f.mechanical_output),
                 double(f.friction),         double(f.quasi_static_gap)};
    }
    points_->point(p);
  }

  // Fraction of the period each leg spends at its upper level, weighted by the level: the
  // switch state itself (0 or 1) for ENMPC and DTC on two levels, the duty cycle for PWM, the
  // mean level in [-1, 1] for three levels.
  std::array<double, 3> leg_duty() const {
    std::array<double, 3> duty{};
    const double period = pattern_.period();
    for (int i = 0; i < pattern_.count; ++i) {
      const SwitchIndex u = pattern_.segments[i].state;
      const double share = pattern_.segments[i].duration / period;
      for (int leg = 0; leg < 3; ++leg)
        duty[static_cast<std::size_t>(leg)] += converter_.leg_level(u, leg) * share;
    }
    return duty;
  }

  std::string divergence(double peak_flux, double peak_current) const {
    if (peak_current > kDivergenceFactor * current_max_)
      return fmt::format("|i_s| = {:.4g} A, beyond {} x the current limit {} A", peak_current,
                         kDivergenceFactor, current_max_);
    if (M::kFluxLimited && peak_flux > kDivergenceFactor * flux_max_)
      return fmt::format("|lambda_r| = {:.4g} Wb, beyond {} x the flux limit {} Wb", peak_flux,
                         kDivergenceFactor, flux_max_);
    // Beyond +-Vdc/2 one of the two capacitors would hold a negative voltage: no converter
    // does that, the dc-link model has left its range (a capacitance far too small for the
    // currents, or a controller that never balances).
    if constexpr (HasNeutralPoint<C>) {
      const double half_link = 0.5 * double(converter_.parameters().vdc);
      if (!(peak_neutral_point_ <= half_link))
        return fmt::format(
            "|v_np| = {:.4g} V, beyond Vdc/2 = {} V (a dc-link capacitor would charge negative)",
            peak_neutral_point_, half_link);
    }
    const double speed = std::fabs(double(machine_.speed(x_)));
    if (speed > kDivergenceSpeed)
      return fmt::format("|v| = {:.4g} m/s, beyond {} m/s", speed, kDivergenceSpeed);
    return {};
  }

  // The converter's neutral-point voltage now [V]; 0 without a neutral point.
  double neutral_point_voltage() const {
    if constexpr (HasNeutralPoint<C>) {
      return double(converter_.neutral_point_voltage(c_));
    } else {
      return 0.0;
    }
  }

  M machine_;
  C converter_;
  std::unique_ptr<Controller> controller_;
  const PiecewiseLinearProfile* reference_;
  const StepProfile* load_;
  int substeps_;
  double flux_max_, current_max_;
  double period_;
  typename M::State x_{};
  typename C::State c_{};
  SwitchIndex previous_ = C::kInitialState;
  bool account_energy_ = false;
  long k_ = 0;
  double t_ = 0, load_now_ = 0;
  typename M::State sampled_{};
  double sampled_neutral_point_ = 0, peak_neutral_point_ = 0;
  AlphaBeta<double> flux_estimate_{};
  SwitchingPattern<double> pattern_{};
  StepOutcome outcome_{};
  PlantPointSink* points_ = nullptr;
};

// The paper's pair: the LIM of Table 2 on the two-level inverter.
using LimClosedLoop = ClosedLoop<LimMachine<double>, TwoLevelConverter<double>>;

}  // namespace enmpc::sim
