#include "loop_controller.hpp"

#include "enmpc_loop.hpp"

namespace enmpc::sim {

std::unique_ptr<LoopController> make_loop_controller(const Scenario& scenario) {
  switch (scenario.controller_kind) {
    case ControllerKind::kEnmpc:
      return std::make_unique<EnmpcLoop>(scenario);
  }
  return std::make_unique<EnmpcLoop>(scenario);
}

}  // namespace enmpc::sim
