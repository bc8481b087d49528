// Plug-in: the LIM with Duncan's end effects (machine.type = "lim-end-effects",
// include/enmpc/model/lim_end_effects_machine.hpp, docs/machines.md) on the two-level inverter.
// The LIM part is the [plant] table; [machine] adds the primary length and the leakage split.
// Every controller keeps its model without end effects (the study of docs/machines.md).

#include <fmt/format.h>

#include "enmpc/model/lim_end_effects_machine.hpp"
#include "sim/closed_loop.hpp"
#include "sim/lim_structured_controller.hpp"
#include "sim/plugin_registry.hpp"
#include "sim/simulate_loop.hpp"
#include "sim/writers.hpp"

namespace enmpc::sim {
namespace {

constexpr PluginNumber kNumbers[] = {
    {"primary_length", 0, 100, true, false, "m",
     "Primary length l of Duncan's Q = l Rr / ((Lm + Llr) v); default 0.216 = 2 np h"},
    {"secondary_leakage_share", 0, 1, false, false, "-",
     "Share of Ls + Lr - 2 Lm that is secondary leakage Llr; default: Lr - Lm (the split of "
     "the [plant] table)"},
};

LimEndEffectsParameters<double> parameters_of(const Scenario& s) {
  LimEndEffectsParameters<double> p;
  p.lim = s.plant;
  p.primary_length = s.machine.number("primary_length", p.primary_length);
  if (s.machine.numbers.count("secondary_leakage_share"))
    p.secondary_leakage_share = s.machine.numbers.at("secondary_leakage_share");
  return p;
}

nlohmann::json json_of(const Scenario& s) {
  const LimEndEffectsParameters<double> p = parameters_of(s);
  nlohmann::json j = parameters_json(p.lim);
  j["primary_length"] = p.primary_length;
  j["primary_leakage"] = p.primary_leakage();      // Lls [H]
  j["secondary_leakage"] = p.secondary_leakage();  // Llr [H]
  return j;
}

std::string check(const Scenario& s) {
  const Error e = parameters_of(s).validate();
  if (e == Error::kNone) return {};
  return fmt::format("machine lim-end-effects: {}", describe(e));
}

using Loop = ClosedLoop<LimEndEffectsMachine<double>, TwoLevelConverter<double>>;

SimulationResult simulate_on_two_level(const Scenario& scenario, TraceSink* sink) {
  Loop loop(LimEndEffectsMachine<double>(parameters_of(scenario)),
            TwoLevelConverter<double>({scenario.vdc}),
            std::make_unique<LimStructuredController<LimEndEffectsMachine<double>>>(
                make_loop_controller(scenario)),
            scenario);
  return simulate_loop(loop, scenario, sink);
}

using K = ControllerKind;
constexpr K kControllers[] = {K::kEnmpc, K::kDtc, K::kFoc};  // LMPC: untested on it

}  // namespace

extern constinit const PluginEntry kLimEndEffectsMachine = {
    "lim-end-effects",
    "the LIM with Duncan's end effects (docs/machines.md); controllers keep the plain LIM model",
    kNumbers,
    {},
    json_of,
    check,
    10,
    "m/s",
    5000,
    "N",
    nullptr};

extern constinit const PairEntry kLimEndEffectsOnTwoLevel = {"lim-end-effects", "2l", kControllers,
                                                             simulate_on_two_level};

}  // namespace enmpc::sim
