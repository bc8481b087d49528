// The trade-off formulation (studies/tradeoff/README.md): its exact search against the exhaustive
// enumeration of its cost (enumeration_oracle.hpp), Pj as a monotone knob with start-up from rest
// over the documented range, the tuned baselines' load-step dip, and the recommended setting's
// ratio against DTC at 100 us.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "enmpc/control/enmpc.hpp"
#include "enumeration_oracle.hpp"
#include "recorded_states.hpp"
#include "sim/enmpc_loop.hpp"
#include "sim/metrics.hpp"
#include "sim/scenario_file.hpp"
#include "sim/settings.hpp"
#include "sim/simulation.hpp"
#include "sim/trace_sink.hpp"

namespace enmpc {
namespace {

using test::kInf;
using test::Optimum;

EnmpcParams<double> params_for(int nu, double pj) {
  EnmpcParams<double> p = tradeoff_params<double>();
  p.control_horizon = nu;
  set_default_schedule(p);
  p.P.fill(pj);
  p.P[0] = 2 * pj;  // unequal weights, so the per-step weights matter
  return p;
}

// One decision against the enumeration; the shift and load are what the controller used.
void expect_exact(LimEnmpc<double>& controller, const EnmpcInput<double>& input, const char* what,
                  int n) {
  const EnmpcParams<double>& p = controller.params();
  const double shift = controller.reference_offset();
  const SwitchIndex previous = controller.applied();
  const EnmpcDecision<double> d = controller.step(input);
  std::array<double, kMaxPredictionSteps + 1> w{};
  for (int j = 0; j <= p.prediction_steps; ++j) w[j] = input.w[j] + shift;
  const Optimum best = test::enumerate(
      p, test::lim_start(input.measured, 0.0, previous, w.data(), controller.load_estimate()));
  ASSERT_FALSE(d.fault);
  if (best.cost == kInf) {
    EXPECT_FALSE(d.feasible) << what << " case " << n;
    return;
  }
  ASSERT_TRUE(d.feasible) << what << " case " << n;
  EXPECT_EQ(d.cost, best.cost) << what << " case " << n;  // bit for bit
  for (int j = 0; j < p.control_horizon; ++j)
    ASSERT_EQ(d.sequence[j], best.sequence[j]) << what << " case " << n << " j " << j;
}

EnmpcInput<double> random_input(std::mt19937_64& rng, const LimEnmpc<double>& controller) {
  std::uniform_real_distribution<double> unit(0, 1);
  const double current = 48 * std::sqrt(unit(rng)), current_angle = 2 * M_PI * unit(rng);
  const double flux = 0.445 * std::sqrt(unit(rng)), flux_angle = 2 * M_PI * unit(rng);
  EnmpcInput<double> input;
  input.measured = {current * std::cos(current_angle), current * std::sin(current_angle),
                    flux * std::cos(flux_angle), flux * std::sin(flux_angle), -0.5 + 3 * unit(rng)};
  const double w0 = input.measured.v + 0.1 * (unit(rng) - 0.5);
  const double slope = 20 * (unit(rng) - 0.5);  // [m/s^2]
  for (int i = 0; i < controller.reference_count(); ++i)
    input.w[i] = w0 + slope * controller.reference_time(i) * controller.params().Ts;
  return input;
}

void random_states(EnmpcParams<double> p, int cases, std::uint64_t seed) {
  LimEnmpc<double> controller(p);
  std::mt19937_64 rng(seed);
  for (int n = 0; n < cases; ++n) {
    const EnmpcInput<double> input = random_input(rng, controller);
    controller.reset(static_cast<SwitchIndex>(rng() % 8));
    expect_exact(controller, input, "random", n);
  }
}

TEST(TradeoffExact, RandomStatesNu1To5) {
  const int cases[] = {3000, 1500, 300, 40, 6};
  for (int nu = 1; nu <= 5; ++nu) random_states(params_for(nu, 300), cases[nu - 1], 40 + nu);
}

// The copper-loss term Q_i |i_s(k+j)|^2 at every predicted instant (docs/controller.md):
// weights from a tenth of the speed term's typical size to far above it.
TEST(TradeoffExact, RandomStatesWithTheCopperLossNu1To5) {
  const int cases[] = {2000, 1000, 200, 30, 5};
  for (int nu = 1; nu <= 5; ++nu)
    for (double qi : {3.0, 100.0}) {
      EnmpcParams<double> p = params_for(nu, 300);
      p.current_weight = qi;
      random_states(p, cases[nu - 1], 60 + nu + static_cast<int>(qi));
    }
}

TEST(TradeoffExact, CopperLossAlone) {
  for (int nu = 1; nu <= 3; ++nu) {
    EnmpcParams<double> p = params_for(nu, 30);
    p.Q = 0;  // the current term against switching alone
    p.tradeoff_objective()->flux_weight = 0;
    p.current_weight = 10;
    random_states(p, 200, 70 + nu);
  }
}

TEST(TradeoffExact, TiesWithTheCopperLossGoToTheFirstSequenceInUOrder) {
  // P_j = 0: (0,0,0) and (1,1,1) predict the same state, so they tie whatever the other terms.
  for (int nu = 1; nu <= 3; ++nu) {
    EnmpcParams<double> p = params_for(nu, 0);
    p.current_weight = 10;
    random_states(p, 200, 90 + nu);
    p.Q = 0;
    p.tradeoff_objective()->flux_weight = 0;
    random_states(p, 100, 95 + nu);
  }
}

TEST(TradeoffExact, TiesGoToTheFirstSequenceInUOrder) {
  // With Q = Q_lambda = 0 only switchings cost: ties everywhere.
  EnmpcParams<double> p = params_for(3, 1);
  p.Q = 0;
  p.tradeoff_objective()->flux_weight = 0;
  random_states(p, 50, 5);
}

// The controller as it ran in the loop (observer, shift and J_opt seed carried over), every
// `stride`-th step compared with the enumeration.
void recorded_states(int nu, double speed, double pj, int stride, double duration = 1.0,
                     double current_weight = 0) {
  sim::Scenario scenario = bench::experiment(speed, nu, CostFormulation::kTradeoff, pj);
  scenario.duration = duration;  // the start-up and ramp for the long horizons (test time)
  scenario.controller.set("current_weight", current_weight);  // Q_i
  const std::vector<bench::RecordedStep> steps = bench::record_steps(scenario);
  ASSERT_EQ(steps.size(), static_cast<std::size_t>(std::lround(duration / 100e-6)));
  LimEnmpc<double> controller(bench::controller_params(scenario));
  for (std::size_t k = 0; k < steps.size(); ++k) {
    ASSERT_EQ(controller.applied(), steps[k].previous);  // the replay is the recorded run
    if (k % static_cast<std::size_t>(stride) == 0) {
      expect_exact(controller, steps[k].input, "recorded", static_cast<int>(k));
    } else {
      controller.step(steps[k].input);
    }
  }
}

TEST(TradeoffExact, RecordedStatesNu1To5) {
  recorded_states(1, 2.0, 1000, 7);
  recorded_states(1, 0.1, 1000, 7);
  recorded_states(2, 2.0, 3000, 31);
  recorded_states(2, 0.1, 3000, 31);
  recorded_states(3, 2.0, 1000, 401);
  recorded_states(4, 0.1, 1000, 97, 0.05);
  recorded_states(5, 2.0, 1000, 199, 0.02);
}

// Closed loops run with the copper-loss term (it changes the states visited, too).
TEST(TradeoffExact, RecordedStatesWithTheCopperLossNu1To5) {
  ASSERT_EQ(bench::controller_params([] {
              sim::Scenario s;
              s.controller.set("current_weight", 30.0);
              return s;
            }())
                .current_weight,
            30);
  recorded_states(1, 2.0, 1000, 11, 1.0, 30);
  recorded_states(1, 0.1, 3000, 11, 1.0, 30);
  recorded_states(2, 2.0, 3000, 37, 1.0, 10);
  recorded_states(2, 0.1, 3000, 37, 1.0, 100);
  recorded_states(3, 0.1, 1000, 211, 0.3, 30);
  recorded_states(4, 2.0, 1000, 97, 0.05, 30);
  recorded_states(5, 0.1, 1000, 199, 0.02, 30);
}

// The default schedule follows Ts for the trade-off formulation (docs/controller.md): the
// coarse steps keep the time they cover at 100 us, round(4 and 8 x 100 us / Ts) periods
// clamped to 1..100; objective (13)'s stays Ts, Ts, 4Ts, 4Ts in periods.
std::vector<int> schedule_of(const EnmpcParams<double>& p) {
  return {p.step_multiples.begin(), p.step_multiples.begin() + p.prediction_steps};
}

std::vector<int> default_schedule(CostFormulation formulation, int nu, double ts) {
  EnmpcParams<double> p;
  if (formulation == CostFormulation::kTradeoff) p.objective = TradeoffObjective<double>{};
  p.control_horizon = nu;
  p.Ts = ts;
  set_default_schedule(p);
  return schedule_of(p);
}

TEST(TradeoffSchedule, CoarseStepsKeepTheirTimeAtEveryTs) {
  using V = std::vector<int>;
  constexpr auto kT = CostFormulation::kTradeoff;
  constexpr auto kP = CostFormulation::kPaper;
  // At 100 us exactly the schedules measured in studies/tradeoff/README.md.
  EXPECT_EQ(default_schedule(kT, 1, 100e-6), (V{1, 1, 4, 4, 8}));
  EXPECT_EQ(default_schedule(kT, 2, 100e-6), (V{1, 1, 4, 4, 8}));
  EXPECT_EQ(default_schedule(kT, 3, 100e-6), (V{1, 1, 1, 4, 4, 8}));
  EXPECT_EQ(default_schedule(kT, 2, 50e-6), (V{1, 1, 8, 8, 16}));
  EXPECT_EQ(default_schedule(kT, 2, 25e-6), (V{1, 1, 16, 16, 32}));
  EXPECT_EQ(default_schedule(kT, 2, 10e-6), (V{1, 1, 40, 40, 80}));
  EXPECT_EQ(default_schedule(kT, 4, 10e-6), (V{1, 1, 1, 1, 40, 40, 80}));
  EXPECT_EQ(default_schedule(kT, 1, 30e-6), (V{1, 1, 13, 13, 27}));    // 13.33, 26.67 rounded
  EXPECT_EQ(default_schedule(kT, 1, 1e-6), (V{1, 1, 100, 100, 100}));  // clamped to 100
  EXPECT_EQ(default_schedule(kT, 1, 1e-3), (V{1, 1, 1, 1, 1}));        // 0.4, 0.8: at least 1
  // Objective (13) as printed, in periods, whatever Ts (enmpc-reproduce).
  for (double ts : {100e-6, 50e-6, 10e-6, 1e-6}) {
    EXPECT_EQ(default_schedule(kP, 1, ts), (V{1, 1, 4, 4})) << ts;
    EXPECT_EQ(default_schedule(kP, 3, ts), (V{1, 1, 1, 4, 4})) << ts;
  }
}

TEST(TradeoffSchedule, TheOrderOfTheSettingsDoesNotMatter) {
  const sim::NumberSetting& nu = sim::number_setting_of_flag("--nu");
  const sim::NumberSetting& ts = sim::number_setting_of_flag("--ts");
  const sim::ChoiceSetting* formulation = nullptr;
  for (const sim::ChoiceSetting& c : sim::choice_settings())
    if (std::string(c.key) == "controller.formulation") formulation = &c;
  ASSERT_NE(formulation, nullptr);
  std::vector<int> order = {0, 1, 2};
  do {
    sim::Scenario s;
    for (int which : order) {
      if (which == 0) nu.set(s, 2);
      if (which == 1) ts.set(s, 10e-6);
      if (which == 2) formulation->set(s, "tradeoff");
    }
    EXPECT_EQ(schedule_of(sim::enmpc_settings(s).params), (std::vector<int>{1, 1, 40, 40, 80}))
        << order[0] << order[1] << order[2];
  } while (std::next_permutation(order.begin(), order.end()));
  // A given schedule is the user's: Ts does not rescale it.
  sim::Scenario s;
  formulation->set(s, "tradeoff");
  s.controller.set("schedule", std::vector<double>{1, 2, 3});
  ts.set(s, 10e-6);
  EXPECT_EQ(schedule_of(sim::enmpc_settings(s).params), (std::vector<int>{1, 2, 3}));
  // The paper's objective keeps its schedule in periods.
  sim::Scenario paper;
  ts.set(paper, 10e-6);
  nu.set(paper, 2);
  EXPECT_EQ(schedule_of(sim::enmpc_settings(paper).params), (std::vector<int>{1, 1, 4, 4}));
}

TEST(TradeoffSchedule, ScenarioFilesScaleTheDefaultAndKeepAGivenSchedule) {
  sim::ScenarioFile file;
  std::string error;
  ASSERT_TRUE(sim::parse_scenario(R"(
[[controller]]
type = "enmpc"
label = "A"
formulation = "tradeoff"
nu = 2
Ts = 25e-6
[[controller]]
type = "enmpc"
label = "B"
formulation = "tradeoff"
Ts = 25e-6
schedule = [1, 1, 4, 4, 8]
)",
                                  "t.toml", file, error))
      << error;
  ASSERT_EQ(file.runs.size(), 2u);
  EXPECT_EQ(schedule_of(sim::enmpc_settings(file.runs[0]).params),
            (std::vector<int>{1, 1, 16, 16, 32}));
  EXPECT_EQ(schedule_of(sim::enmpc_settings(file.runs[1]).params),
            (std::vector<int>{1, 1, 4, 4, 8}));
}

// Closed loop.

struct Figures {
  double transitions_per_s, rms, ripple_rms, load_dip;
};

// ripple_rms and load_dip as studies/tradeoff/README.md defines them (and
// studies/tradeoff/tradeoff_lib.py).
Figures run(const sim::Scenario& s) {
  sim::TraceRecorder rows;
  const sim::SimulationResult r = sim::simulate(s, &rows);
  EXPECT_FALSE(r.failed) << r.failure;
  const sim::Metrics m = sim::compute_metrics(s, r);
  const double corners[] = {0.0, 0.2, 0.5};
  double sum = 0, dip = 0;
  long count = 0;
  for (const sim::TraceRow& row : rows.rows) {
    const double e = row.x.v - row.w;
    if (row.t >= 0.5) dip = std::max(dip, std::abs(e));
    if (row.t < 0.2) continue;
    bool excluded = false;
    for (double c : corners) excluded = excluded || (row.t >= c && row.t < c + 0.05);
    if (excluded) continue;
    sum += e * e;
    ++count;
  }
  return {m.transitions_per_s, m.rms_speed_error, std::sqrt(sum / static_cast<double>(count)), dip};
}

sim::Scenario enmpc_at(double speed, int nu, double pj) {
  sim::Scenario s;
  s.reference = sim::ramp_then_hold(speed, 0.2);
  s.controller.set("formulation", "tradeoff");
  s.controller.set("nu", static_cast<double>(nu));
  s.controller.set("pj", pj);
  return s;
}

// Over the documented range Pj = 1 .. 1e4 (Nu = 1, 2): each tenfold increase lowers the
// transitions (or leaves them within 2 %), and every setting starts from rest and tracks.
void expect_knob(int nu, double speed) {
  double previous = kInf;
  for (double pj : {1.0, 10.0, 100.0, 1e3, 1e4}) {
    const Figures f = run(enmpc_at(speed, nu, pj));
    EXPECT_LE(f.transitions_per_s, 1.02 * previous) << "Nu " << nu << " Pj " << pj;
    EXPECT_LE(f.rms, 0.1) << "Nu " << nu << " Pj " << pj;
    previous = f.transitions_per_s;
  }
}

TEST(TradeoffKnob, TransitionsFallWithPjAtBothSpeedsNu1) {
  expect_knob(1, 2.0);
  expect_knob(1, 0.1);
}
TEST(TradeoffKnob, TransitionsFallWithPjAtBothSpeedsNu2) {
  expect_knob(2, 2.0);
  expect_knob(2, 0.1);
}

TEST(TradeoffKnob, StartsFromRestAtTheTopOfTheRange) {
  for (int nu : {1, 2, 3})
    for (double speed : {2.0, 0.1}) {
      sim::Scenario s = enmpc_at(speed, nu, 1e4);
      s.duration = 0.3;
      sim::TraceRecorder rows;
      sim::simulate(s, &rows);
      // At the end of the ramp (0.2 s) the mover is within 0.1 m/s of the reference.
      const sim::TraceRow& at_ramp_end = rows.rows[2000];
      EXPECT_NEAR(at_ramp_end.x.v, speed, 0.1) << "Nu " << nu << " at " << speed << " m/s";
    }
}

sim::Scenario dtc_at(double speed, double period) {
  sim::Scenario s;
  s.reference = sim::ramp_then_hold(speed, 0.2);
  s.controller = {"dtc", {}};
  s.controller.set("period", period);
  return s;
}

TEST(TunedBaselines, LoadStepDipStaysBelowTheMeasuredBound) {
  // Measured (studies/tradeoff/README.md): DTC 100 us 0.080 / 0.090 m/s, FOC 5 kHz 0.032 m/s
  // (untuned speed-loop gains: 0.171 / 0.157 and 0.103 / 0.101 m/s).
  for (double speed : {2.0, 0.1}) {
    EXPECT_LT(run(dtc_at(speed, 100e-6)).load_dip, 0.1) << speed;
    sim::Scenario foc = dtc_at(speed, 100e-6);
    foc.controller = {"foc", {}};
    EXPECT_LT(run(foc).load_dip, 0.04) << speed;
  }
}

// DTC at every Ts of the study with the bands chosen for it (studies/baselines/README.md,
// scenarios/baselines/tuned.toml). Measured load_dip (m/s, 2 / 0.1 m/s): 10 us 0.0811 / 0.0797,
// 25 us 0.0803 / 0.0823, 50 us 0.0790 / 0.0798, 100 us 0.0804 / 0.0902; the bounds are 10 %
// above the largest at each speed. Wide bands dip far more (0.04 Wb / 200 N at 100 us: 0.25).
TEST(TunedBaselines, DtcLoadStepDipWithTheTunedBandsAtEveryTs) {
  struct Tuned {
    double period, flux_band, force_band;
  };
  for (const Tuned& tuned : {Tuned{10e-6, 0.005, 75}, Tuned{25e-6, 0.01, 150},
                             Tuned{50e-6, 0.005, 75}, Tuned{100e-6, 0.01, 150}})
    for (double speed : {2.0, 0.1}) {
      sim::Scenario s = dtc_at(speed, tuned.period);
      s.controller.set("flux_band", tuned.flux_band);
      s.controller.set("force_band", tuned.force_band);
      const Figures f = run(s);
      EXPECT_LT(f.load_dip, speed == 2.0 ? 0.09 : 0.1) << tuned.period << " s at " << speed;
      EXPECT_LE(f.rms, 0.1) << tuned.period << " s at " << speed;
    }
}

// The defect of studies/baselines/README.md: with F* limited at force_max the hysteresis's mean
// force stopped ~117 N short of it (Ts = 100 us, 150 N band), and under the paper's 500 N the mover
// stalled at 2.28 m/s against 3 m/s (rms 0.72 m/s over the hold). With force_max bounding the
// mean force it holds 3 m/s: rms 0.016 m/s over 1.5-2.0 s (scenarios/machines/end_effects.toml's
// profile on the plain LIM, load 350 -> 500 N at 0.5 s).
TEST(TunedBaselines, DtcHolds3MetresPerSecondUnder500N) {
  sim::Scenario s;
  s.controller = {"dtc", {}};
  s.duration = 2.0;
  s.reference = sim::PiecewiseLinearProfile(
      {{0.0, 0.0}, {0.1, 0.1}, {0.5, 0.1}, {0.7, 2.0}, {1.2, 2.0}, {1.5, 3.0}});
  const sim::SimulationResult r = sim::simulate(s);
  ASSERT_FALSE(r.failed) << r.failure;
  const sim::Metrics m = sim::compute_metrics(s, r);  // rms from the last breakpoint, 1.5 s
  EXPECT_LT(m.rms_speed_error, 0.03);
}

// The issue's dominance rule for one point: rms and ripple at or below the baseline's, and the
// transitions' ratio within 10 % of the reported one.
void expect_ratio(const Figures& enmpc, const Figures& dtc, double reported) {
  EXPECT_LE(enmpc.rms, dtc.rms);
  EXPECT_LE(enmpc.ripple_rms, dtc.ripple_rms);
  EXPECT_NEAR(enmpc.transitions_per_s / dtc.transitions_per_s, reported, 0.1 * reported);
}

TEST(TradeoffFront, RecommendedSettingKeepsItsRatioAgainstDtc100us) {
  // Reported in studies/tradeoff/README.md: Nu = 2, Pj = 3000 at 2 m/s: 2918 transitions/s against
  // DTC's 8269 (35.3 %), with rms and ripple at or below DTC's.
  const Figures dtc = run(dtc_at(2.0, 100e-6));
  const Figures enmpc = run(enmpc_at(2.0, 2, 3000));
  expect_ratio(enmpc, dtc, 0.353);
}

// ENMPC's sampling period as a front variable (studies/tradeoff/sweep_tables.md): at Ts = 10
// us with the schedule scaled to keep the prediction interval (1,1,40,40,80 Ts = 1.62 ms), no flux
// term and a 10 ms offset time, against DTC at the same 10 us. Reported: 2241 transitions/s against
// 13430 (16.7 %), rms 0.0024 against 0.0079 m/s, ripple 0.0008 against 0.0014 m/s.
TEST(TradeoffFront, TenMicrosecondSettingKeepsItsRatioAgainstDtc10us) {
  const Figures dtc = run(dtc_at(2.0, 10e-6));
  sim::Scenario s = enmpc_at(2.0, 2, 100);
  s.controller.set("Ts", 10e-6);
  s.controller.set("schedule", std::vector<double>{1, 1, 40, 40, 80});
  s.controller.set("flux_weight", 0.0);
  s.controller.set("offset_time", 0.01);
  const Figures enmpc = run(s);
  expect_ratio(enmpc, dtc, 0.167);
}

// The low-speed front (studies/tradeoff/sweep_tables.md): the secondary flux held at 0.04 Wb
// (weight 1e7 /Wb^2) with a 1 ms load observer, at Ts = 25 us (schedule 1,1,16,16,32 = 1.65 ms), Nu
// = 2, Pj = 3000, against the tuned DTC at 100 us at 0.1 m/s. Reported: 1899 transitions/s against
// 4232 (44.9 %), rms and ripple at or below DTC's. (It runs six-step at high slip, at about
// 2.5 x DTC's rms current: studies/tradeoff/README.md, section 5.)
TEST(TradeoffFront, LowSpeedFluxHoldKeepsItsRatioAgainstDtc100us) {
  const Figures dtc = run(dtc_at(0.1, 100e-6));
  sim::Scenario s = enmpc_at(0.1, 2, 3000);
  s.controller.set("Ts", 25e-6);
  s.controller.set("schedule", std::vector<double>{1, 1, 16, 16, 32});
  s.controller.set("flux_weight", 1e7);
  s.controller.set("flux_reference", 0.04);
  s.controller.set("load_observer_time", 1e-3);
  s.controller.set("offset_time", 0.01);
  const Figures enmpc = run(s);
  expect_ratio(enmpc, dtc, 0.449);
}

}  // namespace
}  // namespace enmpc
