#include "loop_controller.hpp"

#include "baseline_loops.hpp"
#include "enmpc_loop.hpp"

namespace enmpc::sim {

std::unique_ptr<LoopController> make_loop_controller(const Scenario& scenario) {
  switch (scenario.controller_kind) {
    case ControllerKind::kEnmpc:
      if (scenario.controller_precision == ControllerPrecision::kFloat)
        return std::make_unique<BasicEnmpcLoop<float>>(scenario);
      return std::make_unique<EnmpcLoop>(scenario);
    case ControllerKind::kDtc:
      return std::make_unique<DtcLoop>(scenario);
    case ControllerKind::kFoc:
      return std::make_unique<FocLoop>(scenario);
  }
  return std::make_unique<EnmpcLoop>(scenario);
}

}  // namespace enmpc::sim
