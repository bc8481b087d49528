#include "controller_table.hpp"

namespace enmpc::sim {

// Each defined in src/sim/controllers/<type>.cpp.
extern const ControllerEntry kEnmpcController;
extern const ControllerEntry kDtcController;
extern const ControllerEntry kFocController;
extern const ControllerEntry kLmpcController;
extern const ControllerEntry kFcsMpcController;

namespace {

// The table: a controller is one line here, the default first.
constinit const ControllerEntry* const kControllers[] = {
    &kEnmpcController, &kDtcController, &kFocController, &kLmpcController, &kFcsMpcController};

}  // namespace

std::span<const ControllerEntry* const> controller_entries() {
  return kControllers;
}

const ControllerEntry* find_controller(const std::string& type) {
  for (const ControllerEntry* e : kControllers)
    if (type == e->type) return e;
  return nullptr;
}

std::vector<std::string> controller_types() {
  std::vector<std::string> types;
  for (const ControllerEntry* e : kControllers) types.emplace_back(e->type);
  return types;
}

}  // namespace enmpc::sim
