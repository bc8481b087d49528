// The drive's energy balance (docs/model.md): for every machine x converter pair the controller
// table allows, the closed loop's ledger (StepOutcome::energy) closes,
//   dc_input = inverter losses + capacitor change + copper + other + magnetic change
//              + mechanical output (+ the end-effect model's quasi-static gap),
// to 1e-6 of the DC input over the run; the ledger's DC input is checked against the link
// voltage times the rail current computed here from the switch states and the phase currents
// of the sub-step points; the power terms add up at every state and the magnetic power is the
// derivative of the stored energy; switching and conduction losses of known transitions and
// currents equal the datasheet arithmetic done by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "enmpc/inverter/device_losses.hpp"
#include "enmpc/inverter/npc3_converter.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "enmpc/model/induction_machine.hpp"
#include "enmpc/model/lim_end_effects_machine.hpp"
#include "enmpc/model/lim_machine.hpp"
#include "enmpc/model/pmsm_machine.hpp"
#include "sim/closed_loop.hpp"
#include "sim/controller_table.hpp"
#include "sim/controllers/controller_plugin.hpp"
#include "sim/enmpc_loop.hpp"
#include "sim/error_quadrature.hpp"
#include "sim/overrides.hpp"
#include "sim/plugin_registry.hpp"
#include "sim/scenario_file.hpp"

namespace enmpc::sim {
namespace {

// Open loop: each period, the allowed switch state nearest a vector of amplitude Vdc at the
// angle of a reference rotating at f [Hz] for a share m of the period (its position in the
// period varying), the allowed state nearest zero for the rest: a mean voltage of about
// m Vdc. Not a good drive; a deterministic one that moves current, flux, speed and (NPC, through
// its medium vectors) the neutral point, with state changes inside the period and at its start.
template <Machine M, Converter C>
class RotatingVectorController : public BasicLoopController<M, C> {
 public:
  RotatingVectorController(const C& converter, double vdc, double m, double f, double period)
      : converter_(converter), vdc_(vdc), m_(m), f_(f), period_(period) {}
  double period() const override { return period_; }
  void sense_converter(const typename C::State& s) override { state_ = s; }
  SwitchingPattern<double> step(double t, const typename M::State&, double) override {
    const double angle = 2 * std::numbers::pi * f_ * (t + period_ / 2);
    const AlphaBeta<double> active{vdc_ * std::cos(angle), vdc_ * std::sin(angle)};
    const bool active_first = std::sin(97.0 * t) > 0;
    SwitchingPattern<double> p;
    for (int i = 0; i < 2; ++i) {
      const bool is_active = (i == 0) == active_first;
      const AlphaBeta<double> target = is_active ? active : AlphaBeta<double>{};
      p.segments[i] = {nearest(target), (is_active ? m_ : 1 - m_) * period_};
    }
    p.count = 2;
    return p;
  }
  void observe(const SwitchingPattern<double>&, const typename M::State&) override {}
  AlphaBeta<double> secondary_flux_estimate() const override { return {}; }
  LoopCounters counters() const override { return {}; }

 private:
  SwitchIndex nearest(AlphaBeta<double> target) {
    SwitchIndex best = applied_;
    double best_distance = INFINITY;
    for (int u = 0; u < C::kStateCount; ++u) {
      const SwitchIndex candidate = static_cast<SwitchIndex>(u);
      if (!converter_.allowed(applied_, candidate)) continue;
      const AlphaBeta<double> v = converter_.voltage(candidate, state_);
      const double distance = std::hypot(v.alpha - target.alpha, v.beta - target.beta);
      if (distance < best_distance) best = candidate, best_distance = distance;
    }
    applied_ = best;
    return best;
  }

  C converter_;
  double vdc_, m_, f_, period_;
  typename C::State state_{};
  SwitchIndex applied_ = C::kInitialState;
};

// The rail current i_dc of a switch state from the phase currents, written here from the
// circuits (docs/model.md), not taken from the converters: two levels, the legs up; NPC, the
// legs at P plus half the neutral-point current.
double rail_current(const std::string& converter, SwitchIndex u, ThreePhase<double> i) {
  const double phase[] = {i.a, i.b, i.c};
  double rail = 0;
  if (converter == "2l") {
    const SwitchVector s = kSwitchStates[u];
    const int up[] = {s.u1, s.u2, s.u3};
    for (int leg = 0; leg < 3; ++leg) rail += up[leg] * phase[leg];
  } else {
    const LegLevels l = npc3_levels(u);
    const int level[] = {l.a, l.b, l.c};
    for (int leg = 0; leg < 3; ++leg)
      rail += level[leg] == 1 ? phase[leg] : (level[leg] == 0 ? phase[leg] / 2 : 0.0);
  }
  return rail;
}

// Leg levels of a switch state, either converter.
std::array<int, 3> levels_of(const std::string& converter, SwitchIndex u) {
  if (converter == "2l") {
    const SwitchVector s = kSwitchStates[u];
    return {s.u1, s.u2, s.u3};
  }
  const LegLevels l = npc3_levels(u);
  return {l.a, l.b, l.c};
}

// The points of a run: the DC energy by Simpson over each segment's sub-step points (an
// independent quadrature of the rail power), and the switching energy of every state change,
// with the phase current at the instant, by the datasheet arithmetic of the default device.
class DcSideSink : public PlantPointSink {
 public:
  DcSideSink(std::string converter, double link_voltage, SwitchIndex initial)
      : converter_(std::move(converter)), link_(link_voltage), previous_(initial) {}
  void point(const PlantPoint& p) override {
    const ThreePhase<double> i = to_three_phase(p.primary_current);
    dc_energy += quadrature_weight(p.j, p.n) * p.dt * link_ * rail_current(converter_, p.u, i);
    if (p.j == 0 && p.u != previous_) {
      const std::array<int, 3> from = levels_of(converter_, previous_),
                               to = levels_of(converter_, p.u);
      const double phase[] = {i.a, i.b, i.c};
      const double commutated = converter_ == "2l" ? link_ : link_ / 2;  // [V]
      for (int leg = 0; leg < 3; ++leg) {
        const int step = to[leg] - from[leg];
        if (step == 0) continue;
        // SKM 50 GB 063 D at 300 V, 50 A: E_on 2.5 mJ, E_off 1.8 mJ, E_rr 0.24 mJ.
        const double reference = step * phase[leg] > 0 ? 2.5e-3 + 0.24e-3 : 1.8e-3;
        switching += std::abs(step) * reference * std::fabs(phase[leg]) / 50 * commutated / 300;
      }
      previous_ = p.u;
    }
    // The machine's power at the point adds up (power_flows.hpp) and is (3/2) v.i.
    const double input =
        1.5 * (p.voltage.alpha * p.primary_current.alpha + p.voltage.beta * p.primary_current.beta);
    worst_input_error = std::max(worst_input_error, std::fabs(p.power.electrical_input - input));
    const PowerFlows<double>& f = p.power;
    const double sum = f.stator_copper + f.secondary_copper + f.other_loss + f.magnetic_power +
                       f.mechanical_output + f.quasi_static_gap;
    worst_identity_error = std::max(worst_identity_error, std::fabs(f.electrical_input - sum) /
                                                              (1 + std::fabs(f.electrical_input)));
  }
  double dc_energy = 0, switching = 0;  // [J]
  double worst_input_error = 0;         // [W]
  double worst_identity_error = 0;      // relative
 private:
  std::string converter_;
  double link_;
  SwitchIndex previous_;
};

struct BalanceRun {
  std::string what;
  EnergyLedger total;
  double sink_dc = 0, sink_switching = 0;
  double worst_input_error = 0, worst_identity_error = 0;
  double peak_neutral_point = 0;
  bool failed = false;
  std::string failure;
};

// Every machine x converter pair some controller of the table runs on.
std::vector<std::pair<std::string, std::string>> allowed_pairs() {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const MachineEntry& m : machine_entries())
    for (const ConverterEntry& c : converter_entries())
      for (const ControllerEntry* k : controller_entries())
        if (k->runs_on(m.type, c.type)) {
          pairs.emplace_back(m.type, c.type);
          break;
        }
  return pairs;
}

BalanceRun run_pair(const std::string& machine, const std::string& converter, double duration) {
  Scenario s;
  select_machine(s, machine);
  s.converter = {converter, {}};
  s.duration = duration;
  BalanceRun run;
  run.what = fmt::format("{} on {}", machine, converter);
  with_pair(
      s,
      [&]<class MP, class CP>() {
        using MachineModel = typename MP::Model;
        using ConverterModel = typename CP::Model;
        const ConverterModel c = CP::model(CP::parameters(s));
        // Half the link's amplitude at 50 Hz: tens of amperes on the induction machines; a
        // tenth on the PMSM, whose 1.3 mH would take hundreds.
        const double m = machine == "pmsm" ? 0.1 : 0.5;
        auto controller = std::make_unique<RotatingVectorController<MachineModel, ConverterModel>>(
            c, s.vdc, m, 50.0, 1e-4);
        ClosedLoop<MachineModel, ConverterModel> loop(MP::model(plant_parameters<MP>(s)), c,
                                                      std::move(controller), s);
        EXPECT_FALSE(loop.energy_accounting()) << run.what;  // off unless asked for
        loop.set_energy_accounting(true);
        EXPECT_TRUE(loop.energy_accounting()) << run.what;
        DcSideSink sink(converter, double(c.link_voltage()), ConverterModel::kInitialState);
        loop.set_point_sink(&sink);
        const long steps = std::lround(duration / loop.period());
        for (long k = 0; k < steps; ++k) {
          const StepOutcome& o = loop.step();
          run.total += o.energy;
          run.peak_neutral_point = std::max(run.peak_neutral_point, o.peak_neutral_point);
          if (o.failed) {
            run.failed = true;
            run.failure = o.failure;
            break;
          }
        }
        run.sink_dc = sink.dc_energy;
        run.sink_switching = sink.switching;
        run.worst_input_error = sink.worst_input_error;
        run.worst_identity_error = sink.worst_identity_error;
        return 0;
      },
      [] { return 0; });
  return run;
}

void print(const BalanceRun& r) {
  const EnergyLedger& e = r.total;
  std::printf(
      "%-22s dc %.6g J  sw %.4g  cond %.4g  cap %.4g  Cu_s %.5g  Cu_r %.5g  other %.4g  mag %.4g  "
      "mech %.5g  fric %.4g  gap %.3g  residual %.3g (%.2g rel)\n",
      r.what.c_str(), e.dc_input, e.switching_loss, e.conduction_loss, e.capacitor_energy,
      e.stator_copper, e.secondary_copper, e.other_loss, e.magnetic_energy, e.mechanical_output,
      e.friction, e.quasi_static_gap, e.residual(), e.residual() / e.dc_input);
}

TEST(EnergyBalance, EveryAllowedPairClosesItsLedgerAndItsDcSide) {
  const auto pairs = allowed_pairs();
  EXPECT_EQ(pairs.size(), 6u);  // four machines on 2l, the LIM and the PMSM on npc3
  for (const auto& [machine, converter] : pairs) {
    const BalanceRun r = run_pair(machine, converter, 0.05);
    print(r);
    std::printf("%-22s Simpson over the sub-step points vs the RK4 stages: %.2g of the input\n",
                r.what.c_str(),
                (r.total.dc_input - r.total.inverter_loss() - r.sink_dc) / r.total.dc_input);
    ASSERT_FALSE(r.failed) << r.what << ": " << r.failure;
    const EnergyLedger& e = r.total;
    ASSERT_GT(e.dc_input, 1.0) << r.what;  // the run moves energy
    EXPECT_LE(std::fabs(e.residual()), 1e-6 * e.dc_input) << r.what;
    // The ideal converter's DC energy (the link supplies the device losses besides), against
    // Simpson over the sub-step points of the rail power computed here: another quadrature,
    // so they agree to its error (4e-6 of the input on the PMSM, whose currents move 3e5 A/s).
    const double ideal = e.dc_input - e.switching_loss - e.conduction_loss;
    EXPECT_NEAR(ideal, r.sink_dc, 2e-5 * e.dc_input) << r.what;
    EXPECT_NEAR(e.switching_loss, r.sink_switching, 1e-9 * e.switching_loss + 1e-12) << r.what;
    EXPECT_GT(e.switching_loss, 0) << r.what;
    EXPECT_GT(e.conduction_loss, 0) << r.what;
    EXPECT_LT(r.worst_input_error, 1e-9 * e.dc_input) << r.what;
    EXPECT_LT(r.worst_identity_error, 1e-9) << r.what;
    if (converter == "npc3") {
      // The neutral point moved, so the capacitor term carries weight in the balance.
      EXPECT_GT(r.peak_neutral_point, 0.1) << r.what;
      EXPECT_NE(e.capacitor_energy, 0) << r.what;
    } else {
      EXPECT_EQ(e.capacitor_energy, 0) << r.what;
    }
    if (machine == "lim-end-effects") {
      EXPECT_GT(e.other_loss, 0) << r.what;
      EXPECT_NE(e.quasi_static_gap, 0) << r.what;
    } else {
      EXPECT_EQ(e.quasi_static_gap, 0) << r.what;
      EXPECT_EQ(e.other_loss, 0) << r.what;
    }
    if (machine == "pmsm") {
      EXPECT_EQ(e.secondary_copper, 0) << r.what;
    }
  }
}

// The paper's closed loop itself (the default run's ENMPC on the LIM and the two-level
// inverter), through the ramp and the load step.
TEST(EnergyBalance, ThePapersClosedLoopClosesItsLedger) {
  Scenario s;
  s.duration = 0.6;
  LimClosedLoop loop = make_lim_enmpc_loop(s);
  loop.set_energy_accounting(true);
  EnergyLedger total;
  const long steps = std::lround(s.duration / loop.period());
  for (long k = 0; k < steps; ++k) {
    const StepOutcome& o = loop.step();
    ASSERT_FALSE(o.failed) << o.failure;
    total += o.energy;
  }
  // Accounting observes, it does not steer: the same run without it ends in the same state,
  // bit for bit, with an empty ledger.
  LimClosedLoop plain = make_lim_enmpc_loop(s);
  for (long k = 0; k < steps; ++k) {
    const StepOutcome& o = plain.step();
    ASSERT_EQ(o.energy.dc_input, 0);
  }
  EXPECT_EQ(plain.plant().to_array(), loop.plant().to_array());
  BalanceRun r;
  r.what = "paper ENMPC lim on 2l";
  r.total = total;
  print(r);
  EXPECT_GT(total.mechanical_output, 0);
  EXPECT_GT(total.friction, 0);
  EXPECT_LE(std::fabs(total.residual()), 1e-6 * total.dc_input);
}

// At any state the terms of power_flows() add up to the electrical input, the magnetic power
// is the time derivative of magnetic_energy() along dx (central differences), and the
// mechanical output is the electrical equations' conversion term: kf of eq (7) is
// power-consistent with p = (3/2) v.i.
template <class M>
void check_power_identity(const M& machine, const typename M::State& x, AlphaBeta<double> v,
                          double load, const char* what) {
  const typename M::State dx = machine.derivative(x, v, load);
  const PowerFlows<double> p = machine.power_flows(x, v, load);
  const double sum = p.stator_copper + p.secondary_copper + p.other_loss + p.magnetic_power +
                     p.mechanical_output + p.quasi_static_gap;
  EXPECT_NEAR(p.electrical_input, sum, 1e-10 * (std::fabs(p.electrical_input) + 1)) << what;
  const auto shifted = [&](double h) {
    auto a = x.to_array();
    const auto d = dx.to_array();
    for (std::size_t k = 0; k < a.size(); ++k) a[k] += h * d[k];
    return M::State::from_array(a);
  };
  const double h = 1e-7;  // [s]
  const double derivative =
      (machine.magnetic_energy(shifted(h)) - machine.magnetic_energy(shifted(-h))) / (2 * h);
  EXPECT_NEAR(p.magnetic_power, derivative, 1e-5 * (std::fabs(p.magnetic_power) + 1)) << what;
  EXPECT_NEAR(p.mechanical_output, machine.thrust(x) * machine.speed(x), 1e-9) << what;
}

TEST(EnergyBalance, PowerFlowsAddUpAndTheMagneticPowerIsTheStoredEnergysDerivative) {
  const LimState<double> lim_state{12.0, -7.0, 0.21, 0.13, 1.7};
  const AlphaBeta<double> v{230.0, -140.0};
  check_power_identity(LimMachine<double>(), lim_state, v, 350.0, "lim");
  check_power_identity(InductionMachine<double>(), LimState<double>{9.0, 4.0, 0.5, -0.3, 150.0}, v,
                       10.0, "induction");
  const LimEndEffectsMachine<double> end_effects;
  for (double speed : {0.0, 0.3, 2.0, -3.0, 10.0}) {
    LimState<double> x = lim_state;
    x.v = speed;
    check_power_identity(end_effects, x, v, 350.0, "lim-end-effects");
  }
  check_power_identity(PmsmMachine<double>(), PmsmState<double>{-20.0, 80.0, 60.0, 1.1}, v, 100.0,
                       "pmsm");
  check_power_identity(PmsmMachine<double>(interior_pmsm_parameters<double>()),
                       PmsmState<double>{-60.0, 120.0, 200.0, -2.0}, v, 30.0, "interior pmsm");

  // kf of eq (7): F v = (3/2) omega_r (Lm/Lr) (lambda x i), the conversion term of eqs (1-4).
  const LimParameters<double> p;
  const double omega_r = p.np * std::numbers::pi / p.h * lim_state.v;
  const double cross =
      lim_state.lambda_alpha * lim_state.i_beta - lim_state.lambda_beta * lim_state.i_alpha;
  EXPECT_NEAR(LimMachine<double>().thrust(lim_state) * lim_state.v,
              1.5 * omega_r * p.Lm / p.Lr * cross, 1e-9);
  // Table 2's printed kf = 592 would leave (593.39 - 592)/593.39 = 0.23 % of the conversion
  // term unaccounted.
  EXPECT_NEAR(p.kf(), 593.39, 0.01);

  // The secondary current: psi_r = Lr i_r + Lm i_s.
  const AlphaBeta<double> ir = LimMachine<double>().secondary_current(lim_state);
  EXPECT_NEAR(p.Lr * ir.alpha + p.Lm * lim_state.i_alpha, lim_state.lambda_alpha, 1e-12);
  EXPECT_NEAR(p.Lr * ir.beta + p.Lm * lim_state.i_beta, lim_state.lambda_beta, 1e-12);
  const AlphaBeta<double> none = PmsmMachine<double>().secondary_current({1, 2, 3, 4});
  EXPECT_EQ(none.alpha, 0);
  EXPECT_EQ(none.beta, 0);
}

// Phase currents (10, -4, -6) A with the default device (SKM 50 GB 063 D: E_on 2.5, E_off 1.8,
// E_rr 0.24 mJ at 300 V, 50 A) on the default 400 V of eq (9), a 600 V physical link.
constexpr ThreePhase<double> kCurrents{10.0, -4.0, -6.0};

TEST(EnergyBalance, SwitchingLossOfAKnownSequenceByHand) {
  const TwoLevelConverter<double> two_level;
  EXPECT_DOUBLE_EQ(two_level.link_voltage(), 600.0);
  // (0,0,0) -> (1,0,0): leg a up with i_a = +10 A, the upper IGBT turns on against the lower
  // diode: (2.5 + 0.24) mJ x 10/50 x 600/300.
  EXPECT_NEAR(two_level.switching_energy(kZeroLow, 0, kCurrents), 2.74e-3 * 0.2 * 2, 1e-15);
  // (1,0,0) -> (1,1,0): leg b up with i_b = -4 A, the lower IGBT turns off: 1.8 mJ x 4/50 x 2.
  EXPECT_NEAR(two_level.switching_energy(0, 3, kCurrents), 1.8e-3 * 0.08 * 2, 1e-15);
  // (1,1,0) -> (0,0,0): leg a down with +10 A (turn-off, 1.8 mJ x 0.2 x 2), leg b down with
  // -4 A (the lower IGBT turns on, 2.74 mJ x 0.08 x 2).
  EXPECT_NEAR(two_level.switching_energy(3, kZeroLow, kCurrents),
              1.8e-3 * 0.2 * 2 + 2.74e-3 * 0.08 * 2, 1e-15);
  EXPECT_EQ(two_level.switching_energy(3, 3, kCurrents), 0);
  // NPC: each step commutates Vdc/2 = 300 V physical. (0,0,0) -> (+1,0,0): 2.74 mJ x 0.2 x 1;
  // (+1,0,0) -> (+1,0,-1): leg c down with -6 A, an IGBT turns on: 2.74 mJ x 0.12 x 1.
  const Npc3Converter<double> npc;
  EXPECT_DOUBLE_EQ(npc.link_voltage(), 600.0);
  const SwitchIndex zero = 13, a_up = npc3_index({1, 0, 0}), c_down = npc3_index({1, 0, -1});
  EXPECT_NEAR(npc.switching_energy(zero, a_up, kCurrents), 2.74e-3 * 0.2, 1e-15);
  EXPECT_NEAR(npc.switching_energy(a_up, c_down, kCurrents), 2.74e-3 * 0.12, 1e-15);
  // Back (+1,0,-1) -> (0,0,0): leg a turns off (+10 A: 1.8 mJ x 0.2), leg c with -6 A going up
  // turns an IGBT off (1.8 mJ x 0.12).
  EXPECT_NEAR(npc.switching_energy(c_down, zero, kCurrents), 1.8e-3 * 0.2 + 1.8e-3 * 0.12, 1e-15);
}

TEST(EnergyBalance, ConductionLossOfAConstantCurrentByHand) {
  // IGBT 1.4 V + 20 mOhm, diode 0.9 V + 10 mOhm.
  const double igbt_10 = (1.4 + 0.2) * 10, igbt_4 = (1.4 + 0.08) * 4, igbt_6 = (1.4 + 0.12) * 6;
  const double diode_10 = (0.9 + 0.1) * 10, diode_4 = (0.9 + 0.04) * 4, diode_6 = (0.9 + 0.06) * 6;
  const TwoLevelConverter<double> two_level;
  // (1,0,0): a up carrying +10 A (upper IGBT); b and c down carrying -4, -6 A (lower IGBTs).
  EXPECT_NEAR(two_level.conduction_loss(0, kCurrents), igbt_10 + igbt_4 + igbt_6, 1e-12);
  // (0,0,0): a down carrying +10 A (lower diode).
  EXPECT_NEAR(two_level.conduction_loss(kZeroLow, kCurrents), diode_10 + igbt_4 + igbt_6, 1e-12);
  // (1,1,1): b and c up carrying negative current (upper diodes).
  EXPECT_NEAR(two_level.conduction_loss(kZeroHigh, kCurrents), igbt_10 + diode_4 + diode_6, 1e-12);
  const Npc3Converter<double> npc;
  // (+1,0,-1): a two IGBTs; b at O one IGBT and one clamping diode; c two lower IGBTs (-6 A).
  EXPECT_NEAR(npc.conduction_loss(npc3_index({1, 0, -1}), kCurrents),
              2 * igbt_10 + (igbt_4 + diode_4) + 2 * igbt_6, 1e-12);
  // (-1,+1,0): a two lower diodes (+10 A), b two upper diodes (-4 A), c IGBT + diode.
  EXPECT_NEAR(npc.conduction_loss(npc3_index({-1, 1, 0}), kCurrents),
              2 * diode_10 + 2 * diode_4 + (igbt_6 + diode_6), 1e-12);
  // Over a held period the loop's conduction energy is the power times the time: a constant
  // current is a state the loop cannot hold, so the function is the check.
}

TEST(EnergyBalance, DeviceParametersAreValidated) {
  DeviceParameters<double> d;
  EXPECT_EQ(d.validate(), Error::kNone);
  d.e_off = -1e-3;
  EXPECT_EQ(d.validate(), Error::kDeviceNegativeEnergy);
  d = {};
  d.reference_current = 0;
  EXPECT_EQ(d.validate(), Error::kDeviceNonPositiveReference);
  d = {};
  d.diode_resistance = NAN;
  EXPECT_EQ(d.validate(), Error::kDeviceNegativeConduction);
  TwoLevelParameters<double> two_level;
  two_level.device.igbt_threshold = -0.1;
  EXPECT_EQ(two_level.validate(), Error::kDeviceNegativeConduction);
}

// [converter.device] in a scenario file and --set converter.device.<key> reach the converter's
// parameters on both converters; a bad value is one line naming the key and the range.
TEST(EnergyBalance, DeviceKeysReachTheConverterAndBadValuesAreNamed) {
  for (const char* converter : {"2l", "npc3"}) {
    ScenarioFile file;
    std::string error;
    const std::string text = fmt::format(
        "[converter]\ntype = \"{}\"\n[converter.device]\ne_on = 1.5e-3\ndiode_threshold = 0.7\n"
        "[[controller]]\ntype = \"enmpc\"\n",
        converter);
    ASSERT_TRUE(parse_scenario(text, "device.toml", file, error)) << error;
    ASSERT_EQ(file.runs.size(), 1u);
    std::vector<Scenario> runs = file.runs;
    EXPECT_EQ(apply_setting_text(runs, "converter.device.e_off", "2e-3", "--set"), "");
    const Scenario& s = runs.front();
    with_pair(
        s,
        [&]<class MP, class CP>() {
          const auto p = CP::parameters(s);
          EXPECT_EQ(p.device.e_on, 1.5e-3) << converter;
          EXPECT_EQ(p.device.diode_threshold, 0.7) << converter;
          EXPECT_EQ(p.device.e_off, 2e-3) << converter;
          EXPECT_EQ(p.device.e_rr, DeviceParameters<double>{}.e_rr) << converter;
          return 0;
        },
        [] { return 0; });
    const std::string bad = fmt::format(
        "[converter]\ntype = \"{}\"\n[converter.device]\nigbt_resistance = -0.01\n"
        "[[controller]]\ntype = \"enmpc\"\n",
        converter);
    EXPECT_FALSE(parse_scenario(bad, "bad.toml", file, error));
    EXPECT_NE(error.find("converter.device.igbt_resistance"), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    const std::string unknown = fmt::format(
        "[converter]\ntype = \"{}\"\n[converter.device]\nvce_sat = 2\n[[controller]]\n"
        "type = \"enmpc\"\n",
        converter);
    EXPECT_FALSE(parse_scenario(unknown, "unknown.toml", file, error));
    EXPECT_NE(error.find("converter.device.vce_sat"), std::string::npos) << error;
    EXPECT_NE(apply_setting_text(runs, "converter.device.e_rr", "-1", "--set"), "");
  }
}

// The neutral point moves as the physical circuit says: dv_np/dt = -i_np/(2C) in physical
// volts, i.e. -i_np/(3C) on eq (9)'s scale of v_np.
TEST(EnergyBalance, NeutralPointDriftIsPowerConsistent) {
  const Npc3Converter<double> npc;                // C = 1 mF
  const SwitchIndex u = npc3_index({0, -1, -1});  // leg a at O: i_np = i_a
  const double rate = npc.neutral_point_rate(u, kCurrents);
  EXPECT_NEAR(rate, -10.0 / (3 * 1e-3), 1e-9);
  // The power the legs at O take from the neutral point, k v_np i_np, is what the capacitors
  // lose: d/dt (C/2)(v_C1^2 + v_C2^2) = -k v_np i_np (k = 3/2, physical volts).
  const Npc3Converter<double>::State s{5.0};
  const double h = 1e-6;
  const double power =
      (npc.capacitor_energy({s.v_np + h * rate}) - npc.capacitor_energy({s.v_np - h * rate})) /
      (2 * h);
  EXPECT_NEAR(power, -1.5 * s.v_np * 10.0, 1e-6);
}

}  // namespace
}  // namespace enmpc::sim
