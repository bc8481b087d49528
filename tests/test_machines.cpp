// The machines (lim-end-effects, induction, pmsm) against independent references: analytic
// steady states (per-phase phasor circuits, dq phasor equations), limits of Duncan's f(Q), an
// adaptive Dormand-Prince integration against the plant's RK4, and a closed loop per machine
// that tracks its own scenario (a small loop here, on integrators.hpp, independent of the one
// closed loop of src/sim).

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include "counting_allocator.hpp"
#include "enmpc/control/dtc.hpp"
#include "enmpc/control/enmpc.hpp"
#include "enmpc/control/foc.hpp"
#include "enmpc/control/induction_tuning.hpp"
#include "enmpc/control/pmsm_foc.hpp"
#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/model/induction_machine.hpp"
#include "enmpc/model/integrators.hpp"
#include "enmpc/model/lim_end_effects_machine.hpp"
#include "enmpc/model/lim_machine.hpp"
#include "enmpc/model/pmsm_machine.hpp"
#include "machine_reference.hpp"

#include "enmpc/control/enmpc.hpp"
#include "enmpc/inverter/two_level_converter.hpp"

namespace enmpc {
namespace {

using Complex = std::complex<double>;
constexpr double kPi = std::numbers::pi;
const Complex kJ{0, 1};

double relative(double a, double b) {
  return std::fabs(a - b) / std::fmax(std::fabs(b), 1e-300);
}

void expect_coefficients_near(const LimCoefficients<double>& a, const LimCoefficients<double>& b,
                              double tol) {
  EXPECT_LT(relative(a.current_decay, b.current_decay), tol);
  EXPECT_LT(relative(a.flux_to_current, b.flux_to_current), tol);
  EXPECT_LT(relative(a.speed_to_current, b.speed_to_current), tol);
  EXPECT_LT(relative(a.voltage_gain, b.voltage_gain), tol);
  EXPECT_LT(relative(a.current_to_flux, b.current_to_flux), tol);
  EXPECT_LT(relative(a.flux_decay, b.flux_decay), tol);
  EXPECT_LT(relative(a.flux_rotation, b.flux_rotation), tol);
  EXPECT_LT(relative(a.kf, b.kf), tol);
  EXPECT_LT(relative(a.inverse_mass, b.inverse_mass), tol);
  EXPECT_LE(std::fabs(a.friction_per_mass - b.friction_per_mass),
            tol * std::fabs(b.friction_per_mass));
}

// ---------------------------------------------------------------- lim-end-effects (Duncan)

TEST(EndEffects, FactorLimits) {
  EXPECT_EQ(end_effect_factor(0.0), 1.0);                                      // Q -> 0: f -> 1
  EXPECT_EQ(end_effect_factor(std::numeric_limits<double>::infinity()), 0.0);  // Q = inf
  EXPECT_NEAR(end_effect_factor(1e-6), 1 - 0.5e-6, 1e-12);                     // 1 - Q/2 + Q^2/6
  EXPECT_NEAR(end_effect_factor(1.0), 1 - std::exp(-1.0), 1e-15);              // (1 - e^-1)/1
  EXPECT_NEAR(end_effect_factor(1e4), 1e-4, 1e-16);                            // 1/Q for large Q
  const LimEndEffectsMachine<double> m;
  EXPECT_EQ(m.end_effect_factor_at(0.0), 0.0);  // v = 0: Q infinite, no end effect, no NaN
  EXPECT_EQ(m.end_effect_factor_at(-2.0), m.end_effect_factor_at(2.0));  // |v|
  EXPECT_EQ(m.end_effect_factor_at(1e308), 1.0);
  EXPECT_TRUE(std::isnan(m.end_effect_factor_at(std::nan(""))));
  // Q = l Rr/((Lm + Llr) v) at 2 m/s with l = 0.216 m: 0.216*3.5315/(0.02846*2).
  const double q = 0.216 * 3.5315 / (0.02846 * 2.0);
  EXPECT_NEAR(m.end_effect_factor_at(2.0), (1 - std::exp(-q)) / q, 1e-15);
  EXPECT_NEAR(end_effect_q(m.parameters(), 2.0), q, 1e-12);
  // The derivative at v = 0 is finite and the plain LIM's.
  const LimState<double> x{3, -2, 0.1, 0.05, 0.0};
  const auto d = m.derivative(x, {100, -50}, 10);
  EXPECT_TRUE(d.is_finite());
}

TEST(EndEffects, NoEndEffectIsThePlainLim) {
  // f = 0 gives the coefficients of eqs (1-7) (written differently: Duncan's algebra).
  LimEndEffectsParameters<double> p;
  expect_coefficients_near(lim_end_effects_coefficients(p, 0.0),
                           LimCoefficients<double>::from(p.lim), 1e-12);
  // An infinitely long primary (l -> inf: Q -> inf) is the plain LIM at every speed; v = 0 too.
  LimEndEffectsParameters<double> long_primary;
  long_primary.primary_length = 1e30;
  const LimEndEffectsMachine<double> plant(long_primary);
  const LimEndEffectsMachine<double> short_plant;
  const LimMachine<double> lim;
  for (double v : {0.0, 0.1, 2.0, -3.0, 50.0}) {
    const LimState<double> x{12, -7, 0.21, -0.13, v};
    const auto a = plant.derivative(x, {150, 80}, 200).to_array();
    const auto b = lim.derivative(x, {150, 80}, 200).to_array();
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(a[i], b[i], 1e-9 * (1 + std::fabs(b[i]))) << v;
    EXPECT_NEAR(plant.thrust(x), lim.thrust(x), 1e-9 * std::fabs(lim.thrust(x)));
    if (v == 0.0) {
      const auto c = short_plant.derivative(x, {150, 80}, 200).to_array();
      for (int i = 0; i < 5; ++i) EXPECT_NEAR(c[i], b[i], 1e-9 * (1 + std::fabs(b[i])));
    }
  }
  // ... and the end effect changes the model at speed (the test above could not pass by
  // ignoring f).
  const LimState<double> x{12, -7, 0.21, -0.13, 10.0};  // f(Q) = 0.35
  EXPECT_GT(relative(short_plant.thrust(x), lim.thrust(x)), 0.05);
}

TEST(EndEffects, ValidateNamesTheError) {
  LimEndEffectsParameters<double> p;
  EXPECT_EQ(p.validate(), Error::kNone);
  p.primary_length = 0;
  EXPECT_EQ(p.validate(), Error::kEndEffectsNonPositivePrimaryLength);
  p = {};
  p.primary_length = std::nan("");
  EXPECT_EQ(p.validate(), Error::kEndEffectsNotFinite);
  p = {};
  p.secondary_leakage_share = 1.0;
  EXPECT_EQ(p.validate(), Error::kEndEffectsLeakageShareRange);
  p = {};
  p.lim.Ls = 0.02;  // < Lm: no primary leakage
  p.lim.Lr = 0.04;
  EXPECT_EQ(p.validate(), Error::kEndEffectsNonPositiveLeakage);
  p = {};
  p.lim.Rs = -1;
  EXPECT_EQ(p.validate(), Error::kEndEffectsLim);
  // The leakage split: 0.5 of Table 2's equal leakages changes nothing; 0.3 moves it.
  p = {};
  p.secondary_leakage_share = 0.5;
  EXPECT_NEAR(p.secondary_leakage(), 0.02846 - 0.02419, 1e-15);
  EXPECT_NEAR(p.without_end_effects().Ls, 0.02846, 1e-15);
  p.secondary_leakage_share = 0.3;
  EXPECT_NEAR(p.secondary_leakage(), 0.3 * 2 * (0.02846 - 0.02419), 1e-15);
  EXPECT_NEAR(p.without_end_effects().Lr, 0.02419 + 0.3 * 2 * (0.02846 - 0.02419), 1e-15);
}

struct EndEffectsPhasor {
  double thrust;   // [N]
  double current;  // |I_s| [A]
};

// Steady state at mover speed v, supply frequency omega, voltage amplitude V: the per-phase
// circuit. `duncan_printed`: the secondary mesh as in Duncan's circuit referred to the supply
// frequency, (Rr/s + j w Llr) I_r + (Rb + j w Lm') I_m = 0; else the secondary mesh of the
// dynamic model, (Rr/s + j w Llr) I_r + (Rb/s + j w Lm') I_m = 0 (docs/machines.md).
EndEffectsPhasor end_effects_phasor(const LimEndEffectsParameters<double>& p, double v,
                                    double omega, double amplitude, bool duncan_printed) {
  const auto& lim = p.lim;
  const double llr = lim.Lr - lim.Lm, lls = lim.Ls - lim.Lm;
  const double q = p.primary_length * lim.Rr / ((lim.Lm + llr) * std::fabs(v));
  const double f = (1 - std::exp(-q)) / q;
  const double lm = lim.Lm * (1 - f), rb = lim.Rr * f;
  const double k = lim.np * kPi / lim.h;
  const double omega_slip = omega - k * v, s = omega_slip / omega;
  const Complex branch = rb + kJ * omega * lm;
  const Complex a11 = lim.Rs + kJ * omega * lls + branch, a12 = branch;
  // Secondary mesh multiplied by s.
  const Complex secondary_branch = (duncan_printed ? s * rb : rb) + kJ * omega_slip * lm;
  const Complex a21 = secondary_branch, a22 = lim.Rr + kJ * omega_slip * llr + secondary_branch;
  const Complex det = a11 * a22 - a12 * a21;
  const Complex is = amplitude * a22 / det, ir = -amplitude * a21 / det;
  const Complex psi_r = llr * ir + lm * (is + ir);
  // Mechanical power is what the speed voltage j omega_r psi_r takes from the secondary mesh:
  // F v = -(3/2) omega_r Im(conj(psi_r) I_r).
  return {-1.5 * k * std::imag(std::conj(psi_r) * ir), std::abs(is)};
}

// Drive the machine with V e^{j omega t} at (almost) fixed speed: a huge mover mass.
template <typename M>
typename M::State settle_at_speed(const M& machine, typename M::State x, double omega,
                                  double amplitude, double duration, double dt = 2e-6) {
  const auto voltage = [&](double t) {
    return AlphaBeta<double>{amplitude * std::cos(omega * t), amplitude * std::sin(omega * t)};
  };
  return test::rk4_time_varying(machine, x, voltage, 0.0, 0.0, duration, dt);
}

TEST(EndEffects, SteadyStateThrustMatchesTheCircuit) {
  for (double v : {2.0, 4.0, 10.0}) {
    LimEndEffectsParameters<double> p;
    p.lim.M = 1e12;  // the speed stays at v
    p.lim.D = 0;
    const LimEndEffectsMachine<double> plant(p);
    const double omega = p.lim.electrical_rad_per_m() * v + 100.0;  // 100 rad/s slip
    const double amplitude = 150;
    LimState<double> x{};
    x.v = v;
    x = settle_at_speed(plant, x, omega, amplitude, 0.25);  // Tr' < 10 ms
    const EndEffectsPhasor model = end_effects_phasor(p, v, omega, amplitude, false);
    EXPECT_NEAR(plant.thrust(x), model.thrust, 2e-4 * model.thrust) << v;
    EXPECT_NEAR(x.current_magnitude(), model.current, 2e-4 * model.current) << v;
    // Duncan's printed circuit differs in the secondary mesh by Rb (1/s - 1): a few percent at
    // 2 m/s, more where Q falls (docs/machines.md gives the figures).
    const EndEffectsPhasor printed = end_effects_phasor(p, v, omega, amplitude, true);
    const double tolerance = v <= 2.0 ? 0.05 : (v <= 4.0 ? 0.1 : 0.3);
    EXPECT_NEAR(plant.thrust(x), printed.thrust, tolerance * printed.thrust) << v;
    // The plain LIM at the same point is clearly different: the end effect is in the model.
    const LimMachine<double> lim(p.lim);
    LimState<double> y{};
    y.v = v;
    y = settle_at_speed(lim, y, omega, amplitude, 0.25);
    EXPECT_GT(relative(lim.thrust(y), model.thrust), 0.03) << v;
  }
}

// Across slips, motoring and generating: the plant's steady state is the phasor solution of its
// own meshes (2e-4), and departs from Duncan's printed circuit by the Rb/s of its secondary mesh
// alone (docs/machines.md, "The secondary mesh"): always less thrust magnitude, most as s -> 0,
// within the bounds docs/machines.md states for each speed (the largest departure measured there
// rounded up: 3.4, 4.8, 6.6, 8.6 % at 1, 2, 3, 4 m/s).
TEST(EndEffects, DepartureFromThePrintedCircuitAcrossSlips) {
  struct Speed {
    double v;      // [m/s]
    double bound;  // largest |model - printed| / |printed| allowed
  };
  for (const Speed& at :
       {Speed{1.0, 0.035}, Speed{2.0, 0.05}, Speed{3.0, 0.07}, Speed{4.0, 0.09}}) {
    LimEndEffectsParameters<double> p;
    p.lim.M = 1e12;  // the speed stays at v
    p.lim.D = 0;
    const LimEndEffectsMachine<double> plant(p);
    double previous = 1.0;  // the departure grows as the slip falls towards 0
    for (double slip_frequency : {300.0, 100.0, 30.0, 10.0, 2.0, -30.0}) {  // [rad/s]
      const double omega = p.lim.electrical_rad_per_m() * at.v + slip_frequency;
      LimState<double> x{};
      x.v = at.v;
      x = settle_at_speed(plant, x, omega, 150.0, 0.25);
      const EndEffectsPhasor model = end_effects_phasor(p, at.v, omega, 150.0, false);
      const EndEffectsPhasor printed = end_effects_phasor(p, at.v, omega, 150.0, true);
      EXPECT_NEAR(plant.thrust(x), model.thrust, 2e-4 * std::fabs(model.thrust))
          << at.v << " m/s, " << slip_frequency << " rad/s";
      const double departure = (plant.thrust(x) - printed.thrust) / printed.thrust;
      EXPECT_LT(departure, 0) << at.v << " m/s, " << slip_frequency << " rad/s";
      EXPECT_LT(-departure, at.bound) << at.v << " m/s, " << slip_frequency << " rad/s";
      if (slip_frequency > 0) {
        EXPECT_LT(departure, previous) << at.v << " m/s, " << slip_frequency << " rad/s";
        previous = departure;
      }
      std::printf(
          "v = %.0f m/s, slip frequency %5.0f rad/s: model %9.3f N, printed %9.3f N, %+.1f %%\n",
          at.v, slip_frequency, plant.thrust(x), printed.thrust, 100 * departure);
    }
  }
}

// ---------------------------------------------------------------- RK4 vs adaptive RK45

template <typename M>
void expect_rk4_matches_dopri(const M& machine, typename M::State x, double vdc, double load,
                              double dt, const std::vector<SwitchIndex>& states, double hold,
                              double tol) {
  typename M::State ref = x;
  for (SwitchIndex u : states) {
    const AlphaBeta<double> voltage = primary_voltage(kSwitchStates[u], vdc);
    const int substeps = int(std::lround(hold / dt));
    for (int i = 0; i < substeps; ++i) x = rk4_step(machine, x, voltage, load, hold / substeps);
    ref = test::dopri45(machine, ref, voltage, load, hold);
  }
  const auto a = x.to_array(), b = ref.to_array();
  for (int i = 0; i < M::State::kSize; ++i)
    EXPECT_NEAR(a[i], b[i], tol * (1 + std::fabs(b[i]))) << "component " << i;
}

const std::vector<SwitchIndex> kSwitchSequence = {0, 3, 1, 4, 2, 5, 6, 0, 0, 3, 3, 1, 7, 4,
                                                  4, 2, 5, 5, 0, 3, 1, 1, 4, 2, 6, 5, 0, 3};

TEST(EndEffects, Rk4AgreesWithAdaptiveReference) {
  LimEndEffectsParameters<double> p;
  p.primary_length = 0.05;  // strong end effect, f changes along the run
  const LimEndEffectsMachine<double> plant(p);
  LimState<double> x{5, -3, 0.1, 0.08, 1.5};
  expect_rk4_matches_dopri(plant, x, 400, 200, 1e-5, kSwitchSequence, 200e-6, 1e-6);
}

// ---------------------------------------------------------------- induction (rotary)

TEST(Induction, MapsOntoTheLimStructure) {
  const InductionParameters<double> p;
  EXPECT_EQ(p.validate(), Error::kNone);
  EXPECT_EQ(p.as_lim_parameters().validate(), Error::kNone);
  const LimCoefficients<double> c = induction_coefficients(p);
  expect_coefficients_near(LimCoefficients<double>::from(p.as_lim_parameters()), c, 1e-14);
  EXPECT_NEAR(c.flux_rotation, 2.0, 1e-15);
  EXPECT_NEAR(c.kf, 1.5 * 2 * p.Lm / p.Lr, 1e-15);
  EXPECT_NEAR(c.inverse_mass, 1 / 0.089, 1e-12);
  // Krause's 3-hp machine: 26.13 ohm and 0.754 ohm at 60 Hz.
  EXPECT_NEAR(p.Lm, 26.13 / (2 * kPi * 60), 1e-12);
  EXPECT_NEAR(p.Ls - p.Lm, 0.754 / (2 * kPi * 60), 1e-12);
  InductionParameters<double> bad;
  bad.J = 0;
  EXPECT_EQ(bad.validate(), Error::kInductionNonPositiveInertia);
  bad = {};
  bad.Lm = bad.Ls * 1.01;
  EXPECT_EQ(bad.validate(), Error::kInductionMagnetizingNotBelowCoupling);
  bad = {};
  bad.B = -1;
  EXPECT_EQ(bad.validate(), Error::kInductionNegativeFriction);
}

// Torque at slip s from the per-phase equivalent circuit (with peak phasors
// and the 3/2 of the amplitude-invariant frame): T = (3/2) p |I_r|^2 Rr / (s omega).
double circuit_torque(const InductionParameters<double>& p, double s, double omega,
                      double amplitude) {
  const Complex zm = kJ * omega * p.Lm;
  const Complex zr = p.Rr / s + kJ * omega * (p.Lr - p.Lm);
  const Complex z = p.Rs + kJ * omega * (p.Ls - p.Lm) + zm * zr / (zm + zr);
  const Complex is = amplitude / z;
  const Complex ir = -is * zm / (zm + zr);
  return 1.5 * p.pole_pairs * std::norm(ir) * p.Rr / (s * omega);
}

TEST(Induction, SteadyStateTorqueMatchesEquivalentCircuit) {
  const double omega = 2 * kPi * 60;
  const double amplitude = 220 * std::sqrt(2.0) / std::sqrt(3.0);  // 220 V line-line rms
  for (double s : {1.0, 0.05, 0.02, -0.03}) {
    InductionParameters<double> p;
    p.J = 1e12;  // held speed
    const InductionMachine<double> machine(p);
    LimState<double> x{};
    x.v = (1 - s) * omega / p.pole_pairs;
    // At standstill the slowest mode is ~ Ls/Rs + Lr/Rr = 0.25 s: 4 s leaves e^-16.
    x = settle_at_speed(machine, x, omega, amplitude, 4.0, 1e-5);
    const double expected = circuit_torque(p, s, omega, amplitude);
    EXPECT_NEAR(machine.thrust(x), expected, 1e-3 * std::fabs(expected)) << "slip " << s;
  }
  // Rated point (1710 rpm): 14.0 N m, motoring.
  EXPECT_NEAR(circuit_torque({}, 0.05, omega, amplitude), 14.03, 0.01);
}

TEST(Induction, Rk4AgreesWithAdaptiveReference) {
  const InductionMachine<double> machine;
  LimState<double> x{4, -6, 0.3, 0.2, 80};
  expect_rk4_matches_dopri(machine, x, 400, 5, 1e-5, kSwitchSequence, 200e-6, 1e-7);
}

// ---------------------------------------------------------------- closed loop, ENMPC (fast search)

struct LoopFigures {
  double max_error = 0;    // |w - speed| after `from` [speed unit]
  double rms_error = 0;    // after `from`
  double max_current = 0;  // [A]
  double max_flux = 0;     // [Wb]
  double switchings_per_s = 0;
  std::uint32_t faults = 0, infeasible = 0;
};

template <typename M, typename Reference, typename Load>
LoopFigures enmpc_loop(const M& plant, const EnmpcParams<double>& params,
                       const LimParameters<double>& model, Reference w, Load load, double duration,
                       double from) {
  LimEnmpc<double> controller;
  EXPECT_EQ(controller.configure(params, LimMachine<double>(model)), Error::kNone);
  LoopFigures out;
  LimState<double> x{};
  const double ts = params.Ts;
  const int steps = int(std::lround(duration / ts));
  double sum = 0;
  int count = 0, transitions_total = 0;
  SwitchIndex previous = kZeroLow;
  for (int k = 0; k < steps; ++k) {
    const double t = k * ts;
    EnmpcInput<double> input;
    input.measured = x;  // true flux: this tests the machine and the search, not an estimator
    for (int i = 0; i < controller.reference_count(); ++i)
      input.w[i] = w(t + controller.reference_time(i) * ts);
    const EnmpcDecision<double> d = controller.step(input);
    transitions_total += transitions(previous, d.switch_state);
    previous = d.switch_state;
    const AlphaBeta<double> voltage = primary_voltage(kSwitchStates[d.switch_state], 400.0);
    for (int i = 0; i < 10; ++i) x = rk4_step(plant, x, voltage, load(t), ts / 10);
    out.max_current = std::fmax(out.max_current, x.current_magnitude());
    out.max_flux = std::fmax(out.max_flux, x.flux_magnitude());
    if (t + ts >= from) {
      const double e = w(t + ts) - x.v;
      out.max_error = std::fmax(out.max_error, std::fabs(e));
      sum += e * e;
      ++count;
    }
  }
  out.rms_error = std::sqrt(sum / std::max(count, 1));
  out.switchings_per_s = transitions_total / duration;
  out.faults = controller.counters().fault_steps;
  out.infeasible = controller.counters().infeasible_steps;
  return out;
}

// scenarios/machines/induction.toml: 0 -> 100 rad/s in 0.5 s, load 5 -> 10 N m at 0.7 s.
double induction_speed(double t) {
  return t < 0.5 ? 200.0 * t : 100.0;
}
double induction_load(double t) {
  return t < 0.7 ? 5.0 : 10.0;
}

TEST(Induction, EnmpcThroughLimCoefficientsTracks) {
  const InductionMachine<double> plant;
  const EnmpcParams<double> params = induction_enmpc_params<double>();
  EXPECT_EQ(params.Q, 1e3);  // [1/(rad/s)^2]: the speed is in rad/s
  const LoopFigures f = enmpc_loop(plant, params, plant.parameters().as_lim_parameters(),
                                   induction_speed, induction_load, 1.0, 0.1);  // magnetised
  EXPECT_EQ(f.faults, 0u);
  EXPECT_LT(f.rms_error, 0.5) << "rad/s";
  EXPECT_LT(f.max_error, 2.0) << "rad/s";
  EXPECT_LE(f.max_current, 30.0 * 1.1);
  EXPECT_LE(f.max_flux, 0.6 * 1.05);
  std::printf("induction ENMPC: rms %.3f rad/s, max %.3f rad/s, %.0f transitions/s, |i| %.1f A\n",
              f.rms_error, f.max_error, f.switchings_per_s, f.max_current);
}

// The LIM's FOC (SVPWM patterns) and DTC (one state per period) on a machine of the LIM's
// structure, figures after `from`.
template <typename M, typename Reference, typename Load>
LoopFigures foc_lim_loop(const M& plant, const FocParams<double>& params, Reference w, Load load,
                         double duration, double from, double* final_flux = nullptr) {
  Foc<double> foc;
  EXPECT_EQ(foc.configure(params), Error::kNone);
  LoopFigures out;
  LimState<double> x{};
  const double tc = params.carrier_period();
  double sum = 0;
  int count = 0;
  for (int k = 0; k < int(std::lround(duration / tc)); ++k) {
    const double t = k * tc;
    const FocDecision<double> d =
        foc.step(measured_current_and_speed<double>({x.i_alpha, x.i_beta}, x.v, w(t)));
    for (int s = 0; s < d.pattern.count; ++s) {
      const auto& seg = d.pattern.segments[s];
      const AlphaBeta<double> v = primary_voltage(kSwitchStates[seg.state], params.vdc);
      for (int i = 0; i < 5; ++i) x = rk4_step(plant, x, v, load(t), seg.duration / 5);
    }
    out.max_current = std::fmax(out.max_current, x.current_magnitude());
    out.max_flux = std::fmax(out.max_flux, x.flux_magnitude());
    if (t >= from) {
      const double e = w(t + tc) - x.v;
      sum += e * e, out.max_error = std::fmax(out.max_error, std::fabs(e)), ++count;
    }
  }
  out.rms_error = std::sqrt(sum / std::max(count, 1));
  out.faults = foc.fault_steps();
  if (final_flux) *final_flux = x.flux_magnitude();
  return out;
}

template <typename M, typename Reference, typename Load>
LoopFigures dtc_lim_loop(const M& plant, const DtcParams<double>& params, Reference w, Load load,
                         double duration, double from) {
  Dtc<double> dtc;
  EXPECT_EQ(dtc.configure(params), Error::kNone);
  LoopFigures out;
  LimState<double> x{};
  double sum = 0;
  int count = 0, transitions_total = 0;
  SwitchIndex previous = kZeroLow;
  for (int k = 0; k < int(std::lround(duration / params.Ts)); ++k) {
    const double t = k * params.Ts;
    const DtcDecision<double> d =
        dtc.step(measured_current_and_speed<double>({x.i_alpha, x.i_beta}, x.v, w(t)));
    transitions_total += transitions(previous, d.switch_state);
    previous = d.switch_state;
    const AlphaBeta<double> v = primary_voltage(kSwitchStates[d.switch_state], params.vdc);
    for (int i = 0; i < 5; ++i) x = rk4_step(plant, x, v, load(t), params.Ts / 5);
    out.max_current = std::fmax(out.max_current, x.current_magnitude());
    out.max_flux = std::fmax(out.max_flux, x.flux_magnitude());
    if (t >= from) {
      const double e = w(t + params.Ts) - x.v;
      sum += e * e, out.max_error = std::fmax(out.max_error, std::fabs(e)), ++count;
    }
  }
  out.rms_error = std::sqrt(sum / std::max(count, 1));
  out.switchings_per_s = transitions_total / duration;
  out.faults = dtc.fault_steps();
  return out;
}

// The LIM's FOC and DTC on the rotary machine through the same mapping, with gains from
// induction_tuning.hpp.
TEST(Induction, FocThroughLimParametersTracks) {
  const InductionMachine<double> plant;
  const FocParams<double> params = induction_foc_params(plant.parameters(), 400.0);
  double flux = 0;
  const LoopFigures f =
      foc_lim_loop(plant, params, induction_speed, induction_load, 1.0, 0.1, &flux);
  EXPECT_EQ(f.faults, 0u);
  EXPECT_LT(f.rms_error, 0.2) << "rad/s";
  EXPECT_LT(f.max_error, 1.0) << "rad/s";
  EXPECT_LE(f.max_current, params.current_max * 1.1);
  EXPECT_NEAR(flux, params.rotor_flux_reference, 0.02);  // the indirect orientation holds
  std::printf("induction FOC: rms %.3f rad/s, max %.3f rad/s, |i| %.1f A\n", f.rms_error,
              f.max_error, f.max_current);
}

TEST(Induction, DtcThroughLimParametersTracks) {
  const InductionMachine<double> plant;
  const DtcParams<double> params = induction_dtc_params(plant.parameters(), 400.0);
  const LoopFigures f = dtc_lim_loop(plant, params, induction_speed, induction_load, 1.0, 0.1);
  EXPECT_EQ(f.faults, 0u);
  EXPECT_LT(f.rms_error, 0.3) << "rad/s";
  EXPECT_LT(f.max_error, 1.5) << "rad/s";
  std::printf(
      "induction DTC: rms %.3f rad/s, max %.3f rad/s, |i| %.1f A (no current limit), "
      "%.0f transitions/s\n",
      f.rms_error, f.max_error, f.max_current, f.switchings_per_s);
}

// scenarios/machines/end_effects.toml at 2 m/s: the controller predicts with the plain LIM.
TEST(EndEffects, EnmpcWithThePlainLimModelTracks) {
  const LimEndEffectsMachine<double> plant;
  const EnmpcParams<double> params = tradeoff_params<double>();
  const LimParameters<double> model = plant.parameters().without_end_effects();
  const auto w = [](double t) { return t < 0.2 ? 10.0 * t : 2.0; };
  const auto load = [](double t) { return t < 0.5 ? 350.0 : 500.0; };
  const LoopFigures f = enmpc_loop(plant, params, model, w, load, 1.0, 0.25);
  const LoopFigures plain = enmpc_loop(LimMachine<double>{}, params, model, w, load, 1.0, 0.25);
  EXPECT_EQ(f.faults, 0u);
  EXPECT_LT(f.rms_error, 0.02) << "m/s";
  EXPECT_LT(f.max_error, 0.1) << "m/s";
  EXPECT_LE(f.max_current, 50 * 1.1);
  std::printf(
      "end effects ENMPC at 2 m/s: rms %.4f m/s (plain LIM %.4f), %.0f (%.0f) "
      "transitions/s\n",
      f.rms_error, plain.rms_error, f.switchings_per_s, plain.switchings_per_s);
}

// The LIM's DTC and FOC (their defaults, tuned for Table 2) on the end-effects plant at 2 m/s
// under the 350 N of scenarios/machines/end_effects.toml. (Under 500 N the FOC's force
// reference saturates at its 700 N limit: with the plain-LIM model its commanded force buys 20 %
// less thrust, and the mover settles 0.21 m/s low; docs/machines.md.)
TEST(EndEffects, DtcAndFocWithThePlainLimModelTrack) {
  const LimEndEffectsMachine<double> plant;
  const LimMachine<double> lim;
  const auto w = [](double t) { return t < 0.2 ? 10.0 * t : 2.0; };
  const auto load = [](double) { return 350.0; };
  DtcParams<double> dtc;
  dtc.model = plant.parameters().without_end_effects();
  FocParams<double> foc;
  foc.model = plant.parameters().without_end_effects();
  const LoopFigures d = dtc_lim_loop(plant, dtc, w, load, 1.0, 0.3);
  const LoopFigures d_lim = dtc_lim_loop(lim, dtc, w, load, 1.0, 0.3);
  const LoopFigures f = foc_lim_loop(plant, foc, w, load, 1.0, 0.3);
  const LoopFigures f_lim = foc_lim_loop(lim, foc, w, load, 1.0, 0.3);
  EXPECT_EQ(d.faults + f.faults, 0u);
  EXPECT_LT(d.rms_error, 0.05) << "m/s";
  EXPECT_LT(f.rms_error, 0.01) << "m/s";
  EXPECT_LE(f.max_current, foc.current_max * 1.1);
  std::printf(
      "end effects at 2 m/s, 350 N: DTC rms %.4f m/s (plain LIM %.4f), %.0f (%.0f) "
      "transitions/s; FOC rms %.4f m/s (plain LIM %.4f)\n",
      d.rms_error, d_lim.rms_error, d.switchings_per_s, d_lim.switchings_per_s, f.rms_error,
      f_lim.rms_error);
}

// ---------------------------------------------------------------- PMSM

TEST(Pmsm, ParametersAndValidate) {
  const PmsmParameters<double> s = surface_pmsm_parameters<double>();
  EXPECT_TRUE(s.surface());
  EXPECT_EQ(s.validate(), Error::kNone);
  EXPECT_NEAR(s.Ld, 0.4 / (2 * kPi * 50), 1e-15);
  EXPECT_NEAR(s.psi_pm * 2 * kPi * 50 / std::sqrt(2.0), 112.3, 1e-9);  // open-circuit voltage
  const PmsmParameters<double> i = interior_pmsm_parameters<double>();
  EXPECT_FALSE(i.surface());
  EXPECT_EQ(i.validate(), Error::kNone);
  PmsmParameters<double> bad;
  bad.psi_pm = -0.1;
  EXPECT_EQ(bad.validate(), Error::kPmsmNegativeMagnetFlux);
  bad = {};
  bad.Lq = 0;
  EXPECT_EQ(bad.validate(), Error::kPmsmNonPositiveInductance);
  static_assert(!PmsmMachine<double>::kFluxLimited);
}

// Steady state at speed omega_m with rotor-frame voltage (v_d, v_q):
//   v_d = Rs i_d - omega_e Lq i_q,  v_q = Rs i_q + omega_e (Ld i_d + psi_PM).
TEST(Pmsm, SteadyStateMatchesDqPhasorEquations) {
  for (const PmsmParameters<double>& base :
       {surface_pmsm_parameters<double>(), interior_pmsm_parameters<double>()}) {
    PmsmParameters<double> p = base;
    p.J = 1e12;  // held speed
    const PmsmMachine<double> machine(p);
    const double omega_m = 100, omega_e = p.pole_pairs * omega_m;
    const double vd = -20, vq = omega_e * p.psi_pm + 15;
    // Solve the 2x2 system.
    const double a = p.Rs, b = -omega_e * p.Lq, c = omega_e * p.Ld, d = p.Rs;
    const double rhs_d = vd, rhs_q = vq - omega_e * p.psi_pm;
    const double det = a * d - b * c;
    const double id = (rhs_d * d - b * rhs_q) / det, iq = (a * rhs_q - c * rhs_d) / det;
    const double torque = 1.5 * p.pole_pairs * (p.psi_pm * iq + (p.Ld - p.Lq) * id * iq);
    PmsmState<double> x{};
    x.omega_m = omega_m;
    x.theta_e = 0.3;
    const auto voltage = [&](double t) {
      const double th = 0.3 + omega_e * t;
      return AlphaBeta<double>{std::cos(th) * vd - std::sin(th) * vq,
                               std::sin(th) * vd + std::cos(th) * vq};
    };
    const double tau = std::fmax(p.Ld, p.Lq) / p.Rs;
    x = test::rk4_time_varying(machine, x, voltage, 0.0, 0.0, 12 * tau, 1e-6);
    EXPECT_NEAR(x.i_d, id, 1e-4 * std::hypot(id, iq));
    EXPECT_NEAR(x.i_q, iq, 1e-4 * std::hypot(id, iq));
    EXPECT_NEAR(machine.thrust(x), torque, 1e-4 * std::fabs(torque));
    // The alpha-beta current and the stator flux are the rotor-frame ones turned by theta_e.
    const AlphaBeta<double> i_ab = machine.primary_current(x);
    EXPECT_NEAR(std::hypot(i_ab.alpha, i_ab.beta), std::hypot(id, iq), 1e-3);
    EXPECT_NEAR(machine.flux_magnitude(x), std::hypot(p.Ld * id + p.psi_pm, p.Lq * iq), 1e-6);
    // Stator flux orientation: the voltage is Rs i + d psi_s/dt = Rs i + j omega_e psi_s here.
    const AlphaBeta<double> psi = machine.flux(x);
    const AlphaBeta<double> v_end = voltage(12 * tau);
    EXPECT_NEAR(v_end.alpha, p.Rs * i_ab.alpha - omega_e * psi.beta, 1e-2);
    EXPECT_NEAR(v_end.beta, p.Rs * i_ab.beta + omega_e * psi.alpha, 1e-2);
  }
}

TEST(Pmsm, Rk4AgreesWithAdaptiveReference) {
  const PmsmMachine<double> surface;
  expect_rk4_matches_dopri(surface, PmsmState<double>{10, 50, 120, 1.0}, 400, 20, 1e-5,
                           kSwitchSequence, 100e-6, 1e-7);
  const PmsmMachine<double> interior(interior_pmsm_parameters<double>());
  expect_rk4_matches_dopri(interior, PmsmState<double>{-30, 80, 200, -2.0}, 300, 10, 2e-6,
                           kSwitchSequence, 100e-6, 1e-6);
}

struct FocFigures {
  double max_error = 0, rms_error = 0, max_current = 0, final_id = 0;
  std::uint32_t faults = 0;
};

template <typename Reference, typename Load>
FocFigures foc_loop(const PmsmMachine<double>& plant, const PmsmFocParams<double>& params,
                    Reference w, Load load, double duration, double from) {
  PmsmFoc<double> foc;
  EXPECT_EQ(foc.configure(params), Error::kNone);
  FocFigures out;
  PmsmState<double> x{};
  const double tc = params.carrier_period();
  const int periods = int(std::lround(duration / tc));
  double sum = 0;
  int count = 0;
  for (int k = 0; k < periods; ++k) {
    const double t = k * tc;
    PmsmFoc<double>::Input input;
    input.measured = x;  // the encoder's angle and the phase currents: the state itself
    input.w[0] = w(t);
    const PmsmFocDecision<double> d = foc.step(input);
    for (int s = 0; s < d.pattern.count; ++s) {
      const auto& seg = d.pattern.segments[s];
      const AlphaBeta<double> v = primary_voltage(kSwitchStates[seg.state], params.vdc);
      const int sub = std::max(1, int(std::ceil(seg.duration / 5e-6)));
      for (int i = 0; i < sub; ++i) x = rk4_step(plant, x, v, load(t), seg.duration / sub);
    }
    out.max_current = std::fmax(out.max_current, plant.current_magnitude(x));
    if (t + tc >= from) {
      const double e = w(t + tc) - x.omega_m;
      out.max_error = std::fmax(out.max_error, std::fabs(e));
      sum += e * e;
      ++count;
    }
  }
  out.rms_error = std::sqrt(sum / std::max(count, 1));
  out.final_id = x.i_d;
  out.faults = foc.fault_steps();
  return out;
}

// scenarios/machines/pmsm.toml: 0 -> 100 rad/s in 0.2 s, load 100 -> 200 N m at 0.5 s.
TEST(Pmsm, FocTracksSurfaceMachine) {
  PmsmFocParams<double> params;
  const PmsmMachine<double> plant(params.model);
  const auto w = [](double t) { return t < 0.2 ? 500.0 * t : 100.0; };
  const auto load = [](double t) { return t < 0.5 ? 100.0 : 200.0; };
  const FocFigures f = foc_loop(plant, params, w, load, 1.0, 0.05);
  EXPECT_EQ(f.faults, 0u);
  EXPECT_LT(f.rms_error, 0.5) << "rad/s";
  EXPECT_LT(f.max_error, 3.0) << "rad/s";
  EXPECT_LE(f.max_current, params.current_max * 1.1);
  EXPECT_NEAR(f.final_id, 0.0, 5.0);  // i_d* = 0 on a surface machine
  std::printf("surface PMSM FOC: rms %.3f rad/s, max %.3f rad/s, |i| %.0f A\n", f.rms_error,
              f.max_error, f.max_current);
}

TEST(Pmsm, FocWithMtpaTracksInteriorMachine) {
  PmsmFocParams<double> params;
  params.model = interior_pmsm_parameters<double>();
  params.vdc = 300;
  params.torque_max = 100;
  params.current_max = 400;
  const PmsmMachine<double> plant(params.model);
  const auto w = [](double t) { return t < 0.2 ? 1000.0 * t : 200.0; };
  const auto load = [](double t) { return t < 0.5 ? 20.0 : 50.0; };
  const FocFigures f = foc_loop(plant, params, w, load, 1.0, 0.05);
  EXPECT_EQ(f.faults, 0u);
  EXPECT_LT(f.rms_error, 1.0) << "rad/s";
  EXPECT_LT(f.max_error, 5.0) << "rad/s";
  EXPECT_LE(f.max_current, params.current_max * 1.1);
  // MTPA at 50 N m: i_q from T = 1.5 p (psi - dL i_d) i_q with i_d on the MTPA curve < 0.
  EXPECT_LT(f.final_id, -5.0);
  std::printf("interior PMSM FOC (MTPA): rms %.3f rad/s, max %.3f rad/s, i_d %.1f A\n", f.rms_error,
              f.max_error, f.final_id);
}

// ENMPC on the PMSM with the generic search (control/generic_search.hpp). Settings as
// scenarios/machines/pmsm.toml: paper objective, three unit prediction steps (docs/machines.md
// says why), Q = 1e3 /(rad/s)^2, Pi = 0.5, K = 1.5, current limit 300 A.
TEST(Pmsm, EnmpcWithTheGenericSearchTracks) {
  const PmsmMachine<double> plant;
  const TwoLevelConverter<double> converter({400.0});
  EnmpcParams<double> params;  // the paper's objective (13)
  params.prediction_steps = 3;
  params.step_multiples = {1, 1, 1};
  params.Q = 1e3;
  params.paper_objective()->Pi = 0.5;
  params.paper_objective()->K = 1.5;
  params.current_max = 300;
  Enmpc<PmsmMachine<double>, TwoLevelConverter<double>> enmpc;
  ASSERT_EQ(enmpc.configure(params, plant, converter), Error::kNone);
  const auto w = [](double t) { return t < 0.2 ? 500.0 * t : 100.0; };
  const auto load = [](double t) { return t < 0.5 ? 100.0 : 200.0; };
  PmsmState<double> x{};
  double sum = 0, peak = 0;
  int count = 0;
  for (int k = 0; k < 10000; ++k) {
    const double t = k * params.Ts;
    Enmpc<PmsmMachine<double>, TwoLevelConverter<double>>::Input input;
    input.measured = x;
    for (int i = 0; i < enmpc.reference_count(); ++i)
      input.w[i] = w(t + enmpc.reference_time(i) * params.Ts);
    const EnmpcDecision<double> d = enmpc.step(input);
    ASSERT_FALSE(d.fault);
    const AlphaBeta<double> v = converter.voltage(d.switch_state, {});
    for (int i = 0; i < 20; ++i) x = rk4_step(plant, x, v, load(t), params.Ts / 20);
    peak = std::fmax(peak, plant.current_magnitude(x));
    if (t >= 0.05) {
      const double e = w(t + params.Ts) - x.omega_m;
      sum += e * e, ++count;
    }
  }
  EXPECT_LT(std::sqrt(sum / count), 0.2) << "rad/s";
  EXPECT_LE(peak, 300 * 1.1);
  std::printf("surface PMSM ENMPC (generic search): rms %.3f rad/s, |i| %.0f A\n",
              std::sqrt(sum / count), peak);
}

TEST(Pmsm, MtpaIsTheMinimumCurrentForTheTorque) {
  // Brute force over the current angle at fixed torque: the FOC's (i_d*, i_q*) has the least
  // |i| (within the grid).
  PmsmFocParams<double> params;
  params.model = interior_pmsm_parameters<double>();
  params.vdc = 300;
  params.speed_bandwidth = 1;  // tiny integral: T* ~ Kp e
  PmsmFoc<double> foc(params);
  const auto& m = params.model;
  PmsmFoc<double>::Input input;
  input.w[0] = 40.0 / (2 * m.J * 1.0);  // T* = Kp e = 40 N m
  const PmsmFocDecision<double> d = foc.step(input);
  const double torque = d.torque_reference;
  ASSERT_NEAR(torque, 40.0, 0.5);
  EXPECT_NEAR(1.5 * m.pole_pairs * (m.psi_pm + (m.Ld - m.Lq) * d.i_d_reference) * d.i_q_reference,
              torque, 1e-6 * torque);
  double best = 1e300;
  for (int k = 1; k < 200000; ++k) {
    const double gamma = kPi / 2 + kPi / 2 * k / 200000.0;  // i_d < 0 half plane
    // |i| for the torque along this angle: T = 1.5 p (psi I sin g + (Ld-Lq) I^2 sin g cos g).
    const double a = 1.5 * m.pole_pairs * (m.Ld - m.Lq) * std::sin(gamma) * std::cos(gamma);
    const double b = 1.5 * m.pole_pairs * m.psi_pm * std::sin(gamma);
    const double current = a == 0 ? torque / b : (-b + std::sqrt(b * b + 4 * a * torque)) / (2 * a);
    if (current > 0) best = std::fmin(best, current);
  }
  EXPECT_NEAR(std::hypot(d.i_d_reference, d.i_q_reference), best, 1e-3 * best);
}

// At speed with no torque asked and no current flowing, the decoupling feed-forward alone must
// hold the current at zero over the period: the voltage is the back EMF j omega_e psi_PM at the
// rotor angle of the middle of the period. Without the feed-forward, or with the angle of the
// wrong instant, the current leaves zero within one period (the PIs catch up only later).
TEST(Pmsm, FeedForwardHoldsZeroCurrentForOnePeriod) {
  for (const PmsmParameters<double>& model :
       {surface_pmsm_parameters<double>(), interior_pmsm_parameters<double>()}) {
    PmsmFocParams<double> params;
    params.model = model;
    params.vdc = 400;
    PmsmFoc<double> foc(params);
    PmsmParameters<double> held = model;
    held.J = 1e12;
    const PmsmMachine<double> plant(held);
    const double omega_m = model.surface() ? 150.0 : 300.0;
    PmsmState<double> x{0, 0, omega_m, 0.7};
    PmsmFoc<double>::Input input;
    input.measured = x;
    input.w[0] = omega_m;
    const PmsmFocDecision<double> d = foc.step(input);
    ASSERT_FALSE(d.fault);
    for (int s = 0; s < d.pattern.count; ++s) {
      const auto& seg = d.pattern.segments[s];
      const AlphaBeta<double> v = primary_voltage(kSwitchStates[seg.state], params.vdc);
      for (int i = 0; i < 50; ++i) x = rk4_step(plant, x, v, 0.0, seg.duration / 50);
    }
    const double emf = model.pole_pairs * omega_m * model.psi_pm;   // [V]
    const double drift = emf * params.carrier_period() / model.Lq;  // current without it [A]
    std::printf("feed-forward: |i| after one period %.3f A (%.1f A without)\n",
                plant.current_magnitude(x), drift);
    EXPECT_LT(plant.current_magnitude(x), 0.03 * drift);
  }
}

TEST(Pmsm, FocGivenNonsenseReturnsAZeroVectorAndAFault) {
  PmsmFoc<double> foc(PmsmFocParams<double>{});
  PmsmFoc<double>::Input nonsense;
  nonsense.measured.i_d = std::nan("");
  nonsense.w[0] = 10;
  const PmsmFocDecision<double> d = foc.step(nonsense);
  EXPECT_TRUE(d.fault);
  EXPECT_EQ(d.pattern.count, 1);
  EXPECT_EQ(d.pattern.segments[0].state, kZeroLow);
  PmsmFocParams<double> bad;
  bad.model.psi_pm = 0;
  EXPECT_EQ(PmsmFoc<double>().configure(bad), Error::kPmsmFocNoMagnet);
}

// The float instantiations (microcontroller) evaluate the same equations.
TEST(Machines, FloatAgreesWithDouble) {
  const auto close = [](const auto& a, const auto& b, double tol) {
    const auto x = a.to_array();
    const auto y = b.to_array();
    for (std::size_t i = 0; i < x.size(); ++i)
      EXPECT_NEAR(double(x[i]), y[i], tol * (1 + std::fabs(y[i]))) << i;
  };
  close(LimEndEffectsMachine<float>().derivative({3, -2, 0.1f, 0.05f, 2}, {100, -50}, 350),
        LimEndEffectsMachine<double>().derivative({3, -2, 0.1, 0.05, 2}, {100, -50}, 350), 1e-5);
  close(InductionMachine<float>().derivative({3, -2, 0.3f, 0.2f, 80}, {100, -50}, 5),
        InductionMachine<double>().derivative({3, -2, 0.3, 0.2, 80}, {100, -50}, 5), 1e-5);
  close(PmsmMachine<float>().derivative({-10, 80, 100, 0.5f}, {100, -50}, 50),
        PmsmMachine<double>().derivative({-10, 80, 100, 0.5}, {100, -50}, 50), 1e-5);
}

// ---------------------------------------------------------------- no heap in the loop

TEST(NoHeap, CounterSeesAnAllocation) {  // the test below can fail
  test::CountAllocations count;
  auto p = std::make_unique<std::vector<int>>(100);
  EXPECT_GE(count.allocations(), 2u);
}

TEST(NoHeap, MachinesAndPmsmFocStep) {
  const LimEndEffectsMachine<double> end_effects;
  const InductionMachine<double> induction;
  const PmsmMachine<double> pmsm;
  PmsmFoc<double> foc(PmsmFocParams<double>{});
  LimEnmpc<double> enmpc(induction_enmpc_params<double>(),
                         LimMachine<double>(induction.parameters().as_lim_parameters()));
  LimState<double> a{1, 2, 0.1, 0.05, 1.5}, b{1, 2, 0.1, 0.05, 50};
  PmsmState<double> c{0, 0, 50, 0.2};
  test::CountAllocations count;
  for (int k = 0; k < 200; ++k) {
    a = rk4_step(end_effects, a, {100, 50}, 350.0, 1e-5);
    EnmpcInput<double> input;
    input.measured = b;
    input.w.fill(60.0);
    const EnmpcDecision<double> d = enmpc.step(input);
    b = rk4_step(induction, b, primary_voltage(kSwitchStates[d.switch_state], 400.0), 5.0, 1e-4);
    PmsmFoc<double>::Input measured;
    measured.measured = c;
    measured.w[0] = 60;
    const PmsmFocDecision<double> f = foc.step(measured);
    c = rk4_step(pmsm, c, f.voltage_applied, 10.0, 2e-4);
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_TRUE(a.is_finite() && b.is_finite() && c.is_finite());
}

}  // namespace
}  // namespace enmpc
