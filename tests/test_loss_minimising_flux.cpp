// The loss-minimising flux reference (control/loss_minimising_flux.hpp): its closed form against
// a numeric minimisation of the copper loss written here from the machine's currents, the clamp
// and the lag, and in closed loop (FOC and DTC at 2 m/s, 350 N) a lower copper loss, computed
// from the plant's continuous trajectory, than with the fixed flux.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "enmpc/control/dtc.hpp"
#include "enmpc/control/foc.hpp"
#include "enmpc/control/loss_minimising_flux.hpp"
#include "enmpc/model/induction_machine.hpp"
#include "sim/closed_loop.hpp"
#include "sim/controller_table.hpp"
#include "sim/plant_point.hpp"
#include "sim/scenario.hpp"
#include "sim/simulate_loop.hpp"
#include "sim/simulation.hpp"
#include "sim/trace_sink.hpp"

namespace enmpc {
namespace {

// The copper loss at secondary flux lambda and thrust F, from the currents of the steady state
// in the flux frame (eqs 3-4: i_d = lambda/Lm; eq 6: F = kf lambda i_q) and the secondary current
// of the flux linkage lambda_r = Lr i_r + Lm i_s, as vectors.
double copper_loss_from_currents(const LimParameters<double>& m, double lambda, double force) {
  const double id = lambda / m.Lm, iq = force / (m.kf() * lambda);
  const double ird = (lambda - m.Lm * id) / m.Lr, irq = (0 - m.Lm * iq) / m.Lr;
  return 1.5 * (m.Rs * (id * id + iq * iq) + m.Rr * (ird * ird + irq * irq));
}

// Golden-section search for the minimum of the loss over lambda in [lo, hi].
double numeric_minimiser(const LimParameters<double>& m, double force, double lo, double hi) {
  const double g = (std::sqrt(5.0) - 1) / 2;
  double a = lo, b = hi, c = b - g * (b - a), d = a + g * (b - a);
  for (int i = 0; i < 200 && b - a > 1e-13; ++i) {
    if (copper_loss_from_currents(m, c, force) < copper_loss_from_currents(m, d, force)) {
      b = d;
    } else {
      a = c;
    }
    c = b - g * (b - a);
    d = a + g * (b - a);
  }
  return (a + b) / 2;
}

TEST(LossMinimisingFlux, ClosedFormIsTheNumericMinimum) {
  const LimParameters<double> lim{};
  for (double force : {5.0, 100.0, 350.0, 422.1, 650.0, -300.0, 2000.0}) {
    // A coarse scan brackets the minimum, golden section refines it.
    double best = 1e-3, best_loss = INFINITY;
    for (double lambda = 1e-3; lambda < 2.0; lambda += 1e-3)
      if (const double loss = copper_loss_from_currents(lim, lambda, force); loss < best_loss) {
        best_loss = loss;
        best = lambda;
      }
    const double numeric = numeric_minimiser(lim, force, best - 1e-3, best + 1e-3);
    EXPECT_NEAR(loss_minimising_flux(lim, force), numeric, 1e-6 * numeric) << force << " N";
    EXPECT_NEAR(steady_copper_loss(lim, numeric, force),
                copper_loss_from_currents(lim, numeric, force), 1e-9 * best_loss);
  }
  // The printed figure: 350 N + D v at 2 m/s = 422.1 N gives 0.1446 Wb (docs/controller.md).
  EXPECT_NEAR(loss_minimising_flux(lim, 350.0 + lim.D * 2.0), 0.1446, 5e-4);
  // The rotary machine through as_lim_parameters(): torque for force, the same form.
  const LimParameters<double> im = InductionParameters<double>{}.as_lim_parameters();
  for (double torque : {1.0, 5.0, 14.0}) {
    const double numeric = numeric_minimiser(im, torque, 1e-3, 3.0);
    EXPECT_NEAR(loss_minimising_flux(im, torque), numeric, 1e-6 * numeric) << torque << " N m";
  }
}

TEST(LossMinimisingFlux, ClampAndLag) {
  const LimParameters<double> m{};
  LossMinimisingFlux<double> rule;
  LossMinimisingFluxParams<double> p;  // [0.056, 0.45] Wb, lag at Tr
  ASSERT_EQ(rule.configure(m, p), Error::kNone);
  EXPECT_DOUBLE_EQ(rule.time_constant(), m.Tr());
  EXPECT_DOUBLE_EQ(rule.target(0.0), 0.056);  // no load: the floor, not zero flux
  EXPECT_DOUBLE_EQ(rule.target(1e6), 0.45);   // the flux limit
  EXPECT_DOUBLE_EQ(rule.target(NAN), 0.056);  // nonsense: a valid reference
  EXPECT_NEAR(rule.target(422.1), loss_minimising_flux(m, 422.1), 1e-15);
  EXPECT_DOUBLE_EQ(rule.reference(), 0.056);

  // A thrust step: the reference follows as a first-order lag at Tr, never a step.
  const double target = rule.target(500.0), dt = 100e-6;
  const double first = rule.step(500.0, dt);
  EXPECT_NEAR(first - 0.056, (target - 0.056) * (1 - std::exp(-dt / m.Tr())), 1e-12);
  double lambda = first;
  const int steps = static_cast<int>(std::lround(m.Tr() / dt));
  for (int k = 1; k < steps; ++k) lambda = rule.step(500.0, dt);
  EXPECT_NEAR((lambda - 0.056) / (target - 0.056), 1 - std::exp(-steps * dt / m.Tr()), 1e-9);
  EXPECT_DOUBLE_EQ(rule.step(NAN, dt), lambda);  // non-finite thrust: kept
  EXPECT_DOUBLE_EQ(rule.step(500.0, -1.0), lambda);

  EXPECT_EQ((LossMinimisingFluxParams<double>{0.0, 0.45, 0}.validate()), Error::kFluxRuleMinimum);
  EXPECT_EQ((LossMinimisingFluxParams<double>{0.5, 0.45, 0}.validate()), Error::kFluxRuleRange);
  EXPECT_EQ((LossMinimisingFluxParams<double>{0.05, 0.45, -1}.validate()), Error::kFluxRuleTime);
  FocParams<double> foc;
  foc.flux_reference_rule = FluxReferenceRule::kLossMinimising;
  foc.loss_minimising_flux.flux_min = NAN;
  EXPECT_EQ(foc.validate(), Error::kFluxRuleMinimum);
  DtcParams<double> dtc;
  dtc.flux_reference_rule = FluxReferenceRule::kLossMinimising;
  dtc.loss_minimising_flux.time_constant = INFINITY;
  EXPECT_EQ(dtc.validate(), Error::kFluxRuleTime);
}

// Copper loss (3/2)(Rs |i_s|^2 + Rr |i_r|^2), mean |lambda_r| and rms |i_s| over the steady
// window, integrated over every RK4 sub-step point of the plant (trapezoid over each segment).
class CopperLoss final : public sim::PlantPointSink {
 public:
  explicit CopperLoss(double from) : from_(from) {}
  void point(const sim::PlantPoint& p) override {
    if (p.t < from_) return;
    const LimParameters<double> m{};
    const double is2 = p.primary_current.alpha * p.primary_current.alpha +
                       p.primary_current.beta * p.primary_current.beta;
    // The secondary current from the plant's flux linkage lambda_r = Lr i_r + Lm i_s.
    const double ir_alpha = (p.flux.alpha - m.Lm * p.primary_current.alpha) / m.Lr;
    const double ir_beta = (p.flux.beta - m.Lm * p.primary_current.beta) / m.Lr;
    const double ir2 = ir_alpha * ir_alpha + ir_beta * ir_beta;
    const double w = (p.j == 0 || p.j == p.n) ? 0.5 * p.dt : p.dt;  // trapezoid weights
    loss_ += w * 1.5 * (m.Rs * is2 + m.Rr * ir2);
    current_sq_ += w * is2;
    flux_ += w * std::hypot(p.flux.alpha, p.flux.beta);
    time_ += w;
  }
  double loss() const { return loss_ / time_; }                          // [W]
  double rms_current() const { return std::sqrt(current_sq_ / time_); }  // [A]
  double flux() const { return flux_ / time_; }                          // [Wb]

 private:
  double from_, loss_ = 0, current_sq_ = 0, flux_ = 0, time_ = 0;
};

// A core controller (Foc, Dtc) in the product's closed loop, measuring currents and speed.
template <class Core, class Params>
class CoreLoop final : public sim::LoopController {
 public:
  CoreLoop(const Params& p, const sim::PiecewiseLinearProfile& reference)
      : core_(p), reference_(&reference) {}
  double period() const override { return core_.period(); }
  SwitchingPattern<double> step(double t, const LimState<double>& x, double) override {
    const auto d = core_.step(
        measured_current_and_speed<double>({x.i_alpha, x.i_beta}, x.v, (*reference_)(t)));
    faults += d.fault;
    return d.pattern;
  }
  void observe(const SwitchingPattern<double>&, const LimState<double>&) override {}
  AlphaBeta<double> secondary_flux_estimate() const override { return {}; }
  sim::LoopCounters counters() const override { return {}; }
  int faults = 0;

 private:
  Core core_;
  const sim::PiecewiseLinearProfile* reference_;
};

struct SteadyRun {
  double loss = 0, rms_current = 0, flux = 0, final_speed = 0;
};

// 0 -> 2 m/s in 0.2 s under a constant 350 N, figures over 0.5..1.0 s.
template <class Core, class Params>
SteadyRun run_steady(Params p, const char* label) {
  sim::Scenario s;
  s.reference = sim::ramp_then_hold(2.0, 0.2);
  s.load = sim::StepProfile{350.0, {}};
  p.vdc = s.vdc;
  auto adapter = std::make_unique<CoreLoop<Core, Params>>(p, s.reference);
  CoreLoop<Core, Params>& core = *adapter;
  sim::LimClosedLoop loop(LimMachine<double>(LimParameters<double>{}),
                          TwoLevelConverter<double>({s.vdc}), std::move(adapter), s);
  CopperLoss sink(0.5);
  // simulate_loop hands the plant points to the trace sink's plant_points().
  struct Rows : sim::TraceRecorder {
    sim::PlantPointSink* points = nullptr;
    sim::PlantPointSink* plant_points() override { return points; }
  } rows;
  rows.points = &sink;
  const sim::SimulationResult r = sim::simulate_loop(loop, s, &rows);
  EXPECT_FALSE(r.failed) << r.failure;
  EXPECT_EQ(core.faults, 0);
  SteadyRun run{sink.loss(), sink.rms_current(), sink.flux(),
                rows.rows.empty() ? NAN : rows.rows.back().x.v};
  std::printf("%s: |lambda_r| %.4f Wb, rms |i_s| %.3f A, copper loss %.1f W, v(1 s) %.4f m/s\n",
              label, run.flux, run.rms_current, run.loss, run.final_speed);
  return run;
}

// Measured (these runs): FOC 5 kHz fixed 0.2 Wb: 696 W; loss-minimising: 0.1445 Wb, 578 W (the
// closed form's 569 W at 0.1446 Wb and 422.1 N, plus ripple).
TEST(LossMinimisingFlux, FocDrawsLessCopperLossAtTwoMetresPerSecond) {
  const SteadyRun fixed = run_steady<Foc<double>>(FocParams<double>{}, "FOC fixed");
  FocParams<double> p;
  p.flux_reference_rule = FluxReferenceRule::kLossMinimising;
  const SteadyRun lossmin = run_steady<Foc<double>>(p, "FOC loss-minimising");
  EXPECT_NEAR(fixed.final_speed, 2.0, 0.005);
  EXPECT_NEAR(lossmin.final_speed, 2.0, 0.005);
  EXPECT_NEAR(fixed.flux, 0.2, 0.005);
  // The flux the closed form asks for at 350 N + D v (0.1446 Wb), held by the plant.
  EXPECT_NEAR(lossmin.flux, loss_minimising_flux(LimParameters<double>{}, 350.0 + 36.0455 * 2),
              0.005);
  EXPECT_LT(lossmin.loss, 0.9 * fixed.loss);
  // Within 3 % of the analytic floor at the steady thrust (ripple adds a little).
  const double floor = steady_copper_loss(LimParameters<double>{}, 0.1446, 422.1);
  EXPECT_GT(lossmin.loss, floor * 0.99);
  EXPECT_LT(lossmin.loss, floor * 1.03);
}

TEST(LossMinimisingFlux, DtcDrawsLessCopperLossAtTwoMetresPerSecond) {
  const SteadyRun fixed = run_steady<Dtc<double>>(DtcParams<double>{}, "DTC fixed");
  DtcParams<double> p;
  p.flux_reference_rule = FluxReferenceRule::kLossMinimising;
  const SteadyRun lossmin = run_steady<Dtc<double>>(p, "DTC loss-minimising");
  EXPECT_NEAR(fixed.final_speed, 2.0, 0.05);
  EXPECT_NEAR(lossmin.final_speed, 2.0, 0.05);
  // Measured 0.1288 -> 0.1484 Wb, 660 -> 641 W (the optimum at 422 N: 0.1446 Wb).
  EXPECT_NEAR(lossmin.flux, 0.1446, 0.008);
  EXPECT_LT(lossmin.loss, 0.985 * fixed.loss);
}

// ENMPC through the product's run (the key path), copper loss from the plant state at the
// control instants (Ts = 100 us). Measured, 0.5..1.0 s, 2 m/s, 350 N: objective (13) 1049 ->
// 794 W (|lambda_r| 0.168 -> 0.127 Wb); trade-off 2643 -> 687 W (0.049 -> 0.114 Wb).
struct SampledLoss {
  double loss = 0, flux = 0;
};
SampledLoss enmpc_run(const char* formulation, bool loss_minimising) {
  sim::Scenario s;
  s.controller = {"enmpc", {}};
  s.controller.set("formulation", std::string(formulation));
  if (loss_minimising) s.controller.set("flux_reference_rule", std::string("loss-minimising"));
  s.load = sim::StepProfile{350.0, {}};
  EXPECT_EQ(sim::validate(s), "");
  sim::TraceRecorder rows;
  const sim::SimulationResult r = sim::simulate(s, &rows);
  EXPECT_FALSE(r.failed) << r.failure;
  const LimParameters<double> m{};
  SampledLoss out;
  int n = 0;
  for (const sim::TraceRow& row : rows.rows) {
    if (row.t < 0.5) continue;
    const LimState<double>& x = row.x;
    const double ira = (x.lambda_alpha - m.Lm * x.i_alpha) / m.Lr;
    const double irb = (x.lambda_beta - m.Lm * x.i_beta) / m.Lr;
    out.loss += 1.5 * (m.Rs * (x.i_alpha * x.i_alpha + x.i_beta * x.i_beta) +
                       m.Rr * (ira * ira + irb * irb));
    out.flux += x.flux_magnitude();
    ++n;
  }
  out.loss /= n;
  out.flux /= n;
  std::printf("ENMPC %s, %s flux: |lambda_r| %.4f Wb, copper loss %.0f W\n", formulation,
              loss_minimising ? "loss-minimising" : "fixed", out.flux, out.loss);
  return out;
}

TEST(LossMinimisingFlux, EnmpcDrawsLessCopperLossWithEitherObjective) {
  for (const char* formulation : {"paper", "tradeoff"}) {
    const SampledLoss fixed = enmpc_run(formulation, false);
    const SampledLoss lossmin = enmpc_run(formulation, true);
    EXPECT_LT(lossmin.loss, 0.85 * fixed.loss) << formulation;
    EXPECT_NEAR(lossmin.flux, 0.12, 0.02) << formulation;  // towards the 0.1446 Wb optimum
  }
}

// The keys reach a run: given in a scenario, resolved into summary.json's controller block; the
// fixed default writes nothing new (so the golden summaries keep their bytes).
TEST(LossMinimisingFlux, KeysReachEveryControllerWithAFluxReference) {
  for (const char* type : {"foc", "dtc", "enmpc"}) {
    sim::Scenario s;
    s.controller = {type, {}};
    const sim::ControllerEntry* entry = sim::find_controller(type);
    ASSERT_NE(entry, nullptr);
    EXPECT_FALSE(entry->settings_json(s).contains("flux_reference_rule")) << type;
    s.controller.set("flux_reference_rule", std::string("loss-minimising"));
    s.controller.set("flux_reference_min", 0.08);
    EXPECT_EQ(entry->check(s), "") << type;
    const nlohmann::json j = entry->settings_json(s);
    EXPECT_EQ(j.value("flux_reference_rule", ""), "loss-minimising") << type;
    EXPECT_EQ(j.value("flux_reference_min", 0.0), 0.08) << type;
    EXPECT_EQ(j.value("flux_reference_max", 0.0), 0.45) << type;  // the drive's flux limit
    // The floor is read with the rule only.
    sim::Scenario fixed;
    fixed.controller = {type, {}};
    fixed.controller.set("flux_reference_min", 0.08);
    EXPECT_NE(entry->check(fixed).find("flux_reference_rule"), std::string::npos) << type;
  }
  // ENMPC on the PMSM (the generic search): refused, the magnet sets the flux.
  sim::Scenario pmsm;
  pmsm.machine.type = "pmsm";
  pmsm.controller = {"enmpc", {}};
  pmsm.controller.set("flux_reference_rule", std::string("loss-minimising"));
  EXPECT_NE(sim::find_controller("enmpc")->check(pmsm).find("magnet"), std::string::npos);
}

}  // namespace
}  // namespace enmpc
