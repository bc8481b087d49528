#include "simulation.hpp"

#include "closed_loop.hpp"
#include "plugin_registry.hpp"
#include "simulate_loop.hpp"

namespace enmpc::sim {

LimClosedLoop make_lim_closed_loop(const Scenario& scenario,
                                   std::unique_ptr<LoopController> controller) {
  return LimClosedLoop(LimMachine<double>(scenario.plant),
                       TwoLevelConverter<double>({scenario.vdc}), std::move(controller), scenario);
}

LimClosedLoop make_lim_closed_loop(const Scenario& scenario) {
  return make_lim_closed_loop(scenario, make_loop_controller(scenario));
}

SimulationResult simulate_lim_on_two_level(const Scenario& scenario, TraceSink* sink) {
  LimClosedLoop loop = make_lim_closed_loop(scenario);
  return simulate_loop(loop, scenario, sink);
}

SimulationResult simulate(const Scenario& scenario, TraceSink* sink) {
  return simulate_pair(scenario, sink);
}

}  // namespace enmpc::sim
