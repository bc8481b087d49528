// Plug-in: the rotary squirrel-cage induction machine (machine.type = "induction",
// include/enmpc/model/induction_machine.hpp, docs/machines.md) on the two-level inverter. The
// LIM's controllers (ENMPC with the fast search, DTC, FOC) control it through
// InductionParameters::as_lim_parameters(): speeds in rad/s (mechanical), loads in N m. They
// start from control/induction_tuning.hpp's settings (the scenario's keys override them) and
// know the machine of the [machine] table. LMPC is refused (untested on it).

#include <fmt/format.h>

#include "enmpc/control/induction_tuning.hpp"
#include "enmpc/model/induction_machine.hpp"
#include "plugin_fields.hpp"
#include "sim/closed_loop.hpp"
#include "sim/lim_structured_controller.hpp"
#include "sim/plugin_registry.hpp"
#include "sim/simulate_loop.hpp"

namespace enmpc::sim {
namespace {

using Parameters = InductionParameters<double>;
constexpr PluginField<Parameters> kFields[] = {
    {{"Rs", 0, 100, true, false, "ohm", "Stator resistance; default 0.435 (Krause's 3 hp)"},
     &Parameters::Rs},
    {{"Rr", 0, 100, true, false, "ohm", "Rotor resistance referred to the stator; default 0.816"},
     &Parameters::Rr},
    {{"Ls", 0, 10, true, false, "H",
      "Stator inductance Lls + Lm; default (0.754 + 26.13)/(120 pi)"},
     &Parameters::Ls},
    {{"Lr", 0, 10, true, false, "H", "Rotor inductance Llr + Lm; default (0.754 + 26.13)/(120 pi)"},
     &Parameters::Lr},
    {{"Lm", 0, 10, true, false, "H", "Magnetising inductance; default 26.13/(120 pi)"},
     &Parameters::Lm},
    {{"pole_pairs", 1, 50, false, true, "-", "Pole pairs p; default 2"}, &Parameters::pole_pairs},
    {{"J", 0, 1e4, true, false, "kg m^2", "Rotor inertia; default 0.089"}, &Parameters::J},
    {{"B", 0, 1e4, false, false, "N m s", "Viscous friction; default 0 (not given by Krause)"},
     &Parameters::B},
};
constexpr auto kNumbers = plugin_numbers(kFields);

Parameters parameters_of(const Scenario& s) {
  Parameters p;
  read_fields(s.machine, kFields, p);
  return p;
}

nlohmann::json json_of(const Scenario& s) {
  nlohmann::json j = nlohmann::json::object();
  write_fields(parameters_of(s), kFields, j);
  return j;
}

std::string check(const Scenario& s) {
  const Error e = parameters_of(s).validate();
  if (e == Error::kNone) return {};
  return fmt::format("machine induction: {}", describe(e));
}

// machine.type = "induction" alone runs scenarios/machines/induction.toml's experiment: 0 ->
// 100 rad/s in 0.5 s, load 5 -> 10 N m at 0.7 s, with the settings of induction_tuning.hpp.
void defaults(Scenario& s) {
  const InductionParameters<double> m;
  s.controller = induction_enmpc_params<double>();
  s.controller_model = m.as_lim_parameters();
  s.dtc = induction_dtc_params(m, s.vdc);
  s.foc = induction_foc_params(m, s.vdc);
  s.reference = ramp_then_hold(100.0, 0.5);
  s.load = StepProfile(5.0, {{0.7, 10.0}});
}

using Loop = ClosedLoop<InductionMachine<double>, TwoLevelConverter<double>>;

SimulationResult simulate_on_two_level(const Scenario& scenario, TraceSink* sink) {
  // The controllers (and their flux estimator) know the machine of the [machine] table.
  Scenario run = scenario;
  const InductionParameters<double> machine = parameters_of(scenario);
  run.controller_model = run.dtc.model = run.foc.model = machine.as_lim_parameters();
  Loop loop(InductionMachine<double>(machine), TwoLevelConverter<double>({run.vdc}),
            std::make_unique<LimStructuredController<InductionMachine<double>>>(
                make_loop_controller(run)),
            run);
  return simulate_loop(loop, run, sink);
}

using K = ControllerKind;
constexpr K kControllers[] = {K::kEnmpc, K::kDtc, K::kFoc};  // LMPC: untested on it

}  // namespace

extern constinit const PluginEntry kInductionMachine = {
    "induction",
    "rotary squirrel-cage induction machine (Krause's 3 hp; docs/machines.md): rad/s, N m",
    kNumbers,
    {},
    json_of,
    check,
    1e4,
    "rad/s",
    1e5,
    "N m",
    defaults};

extern constinit const PairEntry kInductionOnTwoLevel = {"induction", "2l", kControllers,
                                                         simulate_on_two_level};

}  // namespace enmpc::sim
