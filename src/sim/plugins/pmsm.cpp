// Plug-in: the permanent-magnet synchronous machine (machine.type = "pmsm",
// include/enmpc/model/pmsm_machine.hpp, docs/machines.md), surface or interior, on the two-level
// inverter: speeds in rad/s (mechanical), loads in N m. Controllers: FOC (control/pmsm_foc.hpp,
// rotor angle from a position sensor) and ENMPC by the generic exact search
// (control/enmpc.hpp on generic_search.hpp, objective (13) plus the copper-loss weight
// controller.current_weight). DTC and LMPC are not defined on it. Both controllers measure
// i_s, omega_m and theta_e; the trace's flux-estimate columns are the stator flux
// PmsmMachine::flux() of the true state (no estimator runs: nothing uses one).

#include <fmt/format.h>

#include "enmpc/control/enmpc.hpp"
#include "enmpc/control/pmsm_foc.hpp"
#include "enmpc/inverter/npc3_converter.hpp"
#include "enmpc/model/pmsm_machine.hpp"
#include "generic_search_period.hpp"
#include "plugin_fields.hpp"
#include "sim/closed_loop.hpp"
#include "sim/plugin_registry.hpp"
#include "sim/simulate_loop.hpp"

namespace enmpc::sim {
namespace {

using Pmsm = PmsmMachine<double>;
using TwoLevel = TwoLevelConverter<double>;
using Npc3 = Npc3Converter<double>;
constexpr double kDefaultNeutralPointWeight = 100;  // [1/V^2], as src/sim/plugins/npc3.cpp

using Parameters = PmsmParameters<double>;
constexpr PluginField<Parameters> kFields[] = {
    {{"Rs", 0, 100, true, false, "ohm",
      "Stator resistance; default per variant (docs/machines.md)"},
     &Parameters::Rs},
    {{"Ld", 0, 10, true, false, "H", "d-axis inductance"}, &Parameters::Ld},
    {{"Lq", 0, 10, true, false, "H", "q-axis inductance"}, &Parameters::Lq},
    {{"psi_pm", 0, 100, false, false, "Wb", "Magnet flux linkage (peak per phase)"},
     &Parameters::psi_pm},
    {{"pole_pairs", 1, 50, false, true, "-", "Pole pairs p"}, &Parameters::pole_pairs},
    {{"J", 0, 1e4, true, false, "kg m^2", "Rotor inertia"}, &Parameters::J},
    {{"B", 0, 1e4, false, false, "N m s", "Viscous friction; default 0"}, &Parameters::B},
};
constexpr auto kNumbers = plugin_numbers(kFields);
constexpr const char* kVariants[] = {"surface", "interior"};
constexpr PluginChoice kChoices[] = {
    {"variant", kVariants,
     "surface: Modelica SM_PermanentMagnetData (default); interior: GEM's default PMSM; the "
     "other keys override its values"},
};

Parameters parameters_of(const Scenario& s) {
  Parameters p = s.machine.choice("variant", "surface") == "interior"
                     ? interior_pmsm_parameters<double>()
                     : surface_pmsm_parameters<double>();
  read_fields(s.machine, kFields, p);
  return p;
}

nlohmann::json json_of(const Scenario& s) {
  nlohmann::json j = {{"variant", s.machine.choice("variant", "surface")}};
  write_fields(parameters_of(s), kFields, j);
  return j;
}

PmsmFocParams<double> foc_params_of(const Scenario& s) {
  PmsmFocParams<double> p;
  p.model = parameters_of(s);
  p.vdc = s.vdc;
  p.carrier_frequency = s.foc.carrier_frequency;
  p.torque_max = s.foc.force_max;
  p.current_max = s.foc.current_max;
  return p;
}

std::string check(const Scenario& s) {
  if (const Error e = parameters_of(s).validate(); e != Error::kNone)
    return fmt::format("machine pmsm: {}", describe(e));
  if (s.controller_kind == ControllerKind::kFoc)
    if (const Error e = foc_params_of(s).validate(); e != Error::kNone)
      return fmt::format("machine pmsm, FOC: {}", describe(e));
  if (s.controller_kind == ControllerKind::kEnmpc && s.controller.tradeoff())
    return "machine pmsm: ENMPC's generic search has objective (13) only: give "
           "controller.formulation = \"paper\"";
  return {};
}

// machine.type = "pmsm" alone runs scenarios/machines/pmsm.toml's experiment: 0 -> 100 rad/s in
// 0.2 s, load 100 -> 200 N m at 0.5 s, current limit 300 A; ENMPC with three unit prediction
// steps (docs/machines.md says why), Q = 1e3 /(rad/s)^2, Pi = 0.5, K = 1.5, Q_i = 1e-4 /A^2.
void defaults(Scenario& s) {
  EnmpcParams<double> p;  // the paper's objective (13)
  p.prediction_steps = 3;
  p.step_multiples = {1, 1, 1};
  p.Q = 1e3;
  p.objective = PaperObjective<double>{0.5, 1.5, PaperObjective<double>{}.integral_limit};
  p.current_max = 300;
  s.controller = p;
  s.current_weight = 1e-4;
  const PmsmFocParams<double> foc;
  s.foc.carrier_frequency = foc.carrier_frequency;
  s.foc.force_max = foc.torque_max;
  s.foc.current_max = foc.current_max;
  s.reference = ramp_then_hold(100.0, 0.2);
  s.load = StepProfile(100.0, {{0.5, 200.0}});
}

// FOC with SVPWM, as pmsm_foc.hpp.
class FocLoop final : public BasicLoopController<Pmsm, TwoLevel> {
 public:
  FocLoop(const Scenario& s, const Pmsm& machine)
      : machine_(machine), controller_(foc_params_of(s)), reference_(&s.reference) {}
  double period() const override { return controller_.carrier_period(); }
  SwitchingPattern<double> step(double t, const PmsmState<double>& plant, double) override {
    flux_ = machine_.flux(plant);
    return controller_
        .step({machine_.primary_current(plant), plant.omega_m, plant.theta_e, (*reference_)(t)})
        .pattern;
  }
  void observe(const SwitchingPattern<double>&, const PmsmState<double>& plant) override {
    flux_ = machine_.flux(plant);
  }
  AlphaBeta<double> secondary_flux_estimate() const override { return flux_; }
  LoopCounters counters() const override {
    return {0, static_cast<long>(controller_.fault_steps()), 0, 0};
  }

 private:
  Pmsm machine_;
  PmsmFoc<double> controller_;
  const PiecewiseLinearProfile* reference_;
  AlphaBeta<double> flux_{};
};

// ENMPC by the generic exact search on the measured state (i_d, i_q, omega_m, theta_e), on the
// two-level or the NPC inverter (whose neutral point it senses and balances, weight Q_np).
template <Converter C>
class EnmpcLoop final : public BasicLoopController<Pmsm, C> {
 public:
  EnmpcLoop(const Scenario& s, const Pmsm& machine, const C& converter, double neutral_point_weight)
      : machine_(machine), period_(s.controller.Ts), reference_(&s.reference) {
    EnmpcParams<double> params = s.controller;
    params.neutral_point_weight = neutral_point_weight;
    params.current_weight = s.current_weight;
    search_.search().configure(params, machine, converter);
  }
  double period() const override { return period_; }
  void sense_converter(const typename C::State& state) override { state_ = state; }
  SwitchingPattern<double> step(double t, const PmsmState<double>& plant, double load) override {
    typename GenericSearchPeriod<Pmsm, C>::Input input;
    input.measured = plant;
    input.converter = state_;
    input.load = load;
    flux_ = machine_.flux(plant);
    return search_.decide(input, *reference_, t, period_);
  }
  void observe(const SwitchingPattern<double>&, const PmsmState<double>& plant) override {
    flux_ = machine_.flux(plant);
  }
  AlphaBeta<double> secondary_flux_estimate() const override { return flux_; }
  LoopCounters counters() const override { return search_.counters(); }

 private:
  Pmsm machine_;
  GenericSearchPeriod<Pmsm, C> search_;
  typename C::State state_{};
  double period_;
  const PiecewiseLinearProfile* reference_;
  AlphaBeta<double> flux_{};
};

SimulationResult simulate_on_two_level(const Scenario& scenario, TraceSink* sink) {
  const Pmsm machine(parameters_of(scenario));
  const TwoLevel converter({scenario.vdc});
  std::unique_ptr<BasicLoopController<Pmsm, TwoLevel>> controller;
  if (scenario.controller_kind == ControllerKind::kFoc)
    controller = std::make_unique<FocLoop>(scenario, machine);
  else
    controller = std::make_unique<EnmpcLoop<TwoLevel>>(scenario, machine, converter, 0.0);
  ClosedLoop<Pmsm, TwoLevel> loop(machine, converter, std::move(controller), scenario);
  return simulate_loop(loop, scenario, sink);
}

SimulationResult simulate_on_npc3(const Scenario& scenario, TraceSink* sink) {
  const Pmsm machine(parameters_of(scenario));
  Npc3Parameters<double> npc3;
  npc3.vdc = scenario.vdc;
  npc3.capacitance = scenario.converter.number("capacitance", npc3.capacitance);
  const Npc3 converter(npc3);
  ClosedLoop<Pmsm, Npc3> loop(
      machine, converter,
      std::make_unique<EnmpcLoop<Npc3>>(
          scenario, machine, converter,
          scenario.converter.number("neutral_point_weight", kDefaultNeutralPointWeight)),
      scenario);
  return simulate_loop(loop, scenario, sink);
}

using K = ControllerKind;
constexpr K kControllers[] = {K::kEnmpc, K::kFoc};  // DTC, LMPC: not defined on it
constexpr K kNpc3Controllers[] = {K::kEnmpc};       // the generic search only

}  // namespace

extern constinit const PluginEntry kPmsmMachine = {
    "pmsm",
    "permanent-magnet synchronous machine, surface or interior (docs/machines.md): rad/s, N m",
    kNumbers,
    kChoices,
    json_of,
    check,
    1e4,
    "rad/s",
    1e5,
    "N m",
    defaults};

extern constinit const PairEntry kPmsmOnTwoLevel = {"pmsm", "2l", kControllers,
                                                    simulate_on_two_level};
extern constinit const PairEntry kPmsmOnNpc3 = {"pmsm", "npc3", kNpc3Controllers, simulate_on_npc3};

}  // namespace enmpc::sim
