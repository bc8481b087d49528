#include "simulation.hpp"

#include "controller_table.hpp"
#include "plugin_registry.hpp"

namespace enmpc::sim {

SimulationResult simulate(const Scenario& scenario, TraceSink* sink) {
  const ControllerEntry* controller = find_controller(scenario.controller.type);
  if (!controller) {
    SimulationResult refused;
    refused.failed = true;
    refused.failure = check_plugins(scenario);
    return refused;
  }
  return controller->simulate(scenario, sink);
}

}  // namespace enmpc::sim
