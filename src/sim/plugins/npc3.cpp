// Plug-in: the three-level neutral-point-clamped inverter (converter.type = "npc3",
// include/enmpc/inverter/npc3_converter.hpp, docs/converters.md) driving the LIM, under ENMPC
// with the generic exact search (control/generic_search.hpp) and its neutral-point balancing
// term. [converter] holds the dc-link capacitance and the balancing weight; vdc stays the
// top-level key. The secondary-flux estimator (eq 15) is fed the converter's own voltage.

#include <fmt/format.h>

#include "enmpc/control/enmpc.hpp"
#include "enmpc/inverter/npc3_converter.hpp"
#include "enmpc/model/lim_machine.hpp"
#include "generic_search_period.hpp"
#include "sim/closed_loop.hpp"
#include "sim/flux_estimator.hpp"
#include "sim/plugin_registry.hpp"
#include "sim/simulate_loop.hpp"

namespace enmpc::sim {
namespace {

constexpr double kDefaultNeutralPointWeight = 100;  // [1/V^2] (i12-npc3's default)

constexpr PluginNumber kNumbers[] = {
    {"capacitance", 0, 1, true, false, "F", "Each of the two dc-link capacitors; default 1e-3"},
    {"neutral_point_weight", 0, 1e12, false, false, "1/V^2",
     "ENMPC's neutral-point balancing weight Q_np (cost Q_np v_np^2 per step); default 100"},
};

Npc3Parameters<double> parameters_of(const Scenario& s) {
  Npc3Parameters<double> p;
  p.vdc = s.vdc;
  p.capacitance = s.converter.number("capacitance", p.capacitance);
  return p;
}

nlohmann::json json_of(const Scenario& s) {
  const Npc3Parameters<double> p = parameters_of(s);
  return {{"vdc", p.vdc},
          {"capacitance", p.capacitance},
          {"neutral_point_weight",
           s.converter.number("neutral_point_weight", kDefaultNeutralPointWeight)}};
}

std::string check(const Scenario& s) {
  if (const Error e = parameters_of(s).validate(); e != Error::kNone)
    return fmt::format("converter npc3: {}", describe(e));
  if (s.controller_kind == ControllerKind::kEnmpc && s.controller.tradeoff())
    return "converter npc3: ENMPC's generic search has objective (13) only: give "
           "controller.formulation = \"paper\"";
  return {};
}

using Lim = LimMachine<double>;
using Npc3 = Npc3Converter<double>;

// ENMPC (generic exact search) with the flux estimator of the scenario, on the NPC inverter.
class GenericEnmpcLoop final : public BasicLoopController<Lim, Npc3> {
 public:
  GenericEnmpcLoop(const Scenario& s, const Npc3& converter)
      : converter_(converter),
        period_(s.controller.Ts),
        reference_(&s.reference),
        flux_source_(s.flux_source),
        estimator_(s.flux_estimator, s.controller_model, s.controller.Ts, s.vdc, s.flux_crossover) {
    EnmpcParams<double> params = s.controller;
    params.neutral_point_weight =
        s.converter.number("neutral_point_weight", kDefaultNeutralPointWeight);
    params.current_weight = s.current_weight;
    search_.search().configure(params, Lim(s.controller_model), converter);
  }
  double period() const override { return period_; }
  void sense_converter(const Npc3::State& state) override { state_ = state; }
  SwitchingPattern<double> step(double t, const LimState<double>& plant, double load) override {
    GenericSearchPeriod<Lim, Npc3>::Input input;
    input.measured = plant;
    if (flux_source_ == FluxSource::kEstimated) {
      const AlphaBeta<double> flux = estimator_.secondary_flux();
      input.measured.lambda_alpha = flux.alpha;
      input.measured.lambda_beta = flux.beta;
    }
    input.converter = state_;
    input.load = load;
    return search_.decide(input, *reference_, t, period_);
  }
  void observe(const SwitchingPattern<double>& applied, const LimState<double>& plant) override {
    // The mean voltage the converter applied, at the neutral point sensed at the period's start.
    AlphaBeta<double> mean{};
    const double total = applied.period();
    for (int i = 0; i < applied.count; ++i) {
      const AlphaBeta<double> v = converter_.voltage(applied.segments[i].state, state_);
      mean.alpha += v.alpha * applied.segments[i].duration / total;
      mean.beta += v.beta * applied.segments[i].duration / total;
    }
    estimator_.update(mean, plant);
  }
  AlphaBeta<double> secondary_flux_estimate() const override { return estimator_.secondary_flux(); }
  LoopCounters counters() const override { return search_.counters(); }

 private:
  GenericSearchPeriod<Lim, Npc3> search_;
  Npc3 converter_;
  double period_;
  const PiecewiseLinearProfile* reference_;
  FluxSource flux_source_;
  FluxEstimator estimator_;
  Npc3::State state_{};
};

SimulationResult simulate_lim_on_npc3(const Scenario& scenario, TraceSink* sink) {
  const Npc3 converter(parameters_of(scenario));
  ClosedLoop<Lim, Npc3> loop(Lim(scenario.plant), converter,
                             std::make_unique<GenericEnmpcLoop>(scenario, converter), scenario);
  return simulate_loop(loop, scenario, sink);
}

using K = ControllerKind;
constexpr K kControllers[] = {K::kEnmpc};

}  // namespace

extern constinit const PluginEntry kNpc3Converter = {
    "npc3",
    "three-level neutral-point-clamped inverter: 27 states, -1 <-> +1 forbidden, two dc-link "
    "capacitors (docs/converters.md)",
    kNumbers,
    {},
    json_of,
    check,
    0,
    nullptr,
    0,
    nullptr,
    nullptr};

extern constinit const PairEntry kLimOnNpc3 = {"lim", "npc3", kControllers, simulate_lim_on_npc3};

}  // namespace enmpc::sim
