#pragma once
// The machines a run can choose (machine.type, --machine): one line each, the default first.

#include "induction.hpp"
#include "lim.hpp"
#include "lim_end_effects.hpp"
#include "plugin_list.hpp"
#include "pmsm.hpp"

namespace enmpc::sim {

using MachinePlugins = PluginList<LimPlugin, LimEndEffectsPlugin, InductionPlugin, PmsmPlugin>;

}  // namespace enmpc::sim
