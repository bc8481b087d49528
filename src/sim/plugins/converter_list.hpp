#pragma once
// The converters a run can choose (converter.type, --converter): one line each, the default
// first.

#include "npc3.hpp"
#include "plugin_list.hpp"
#include "two_level.hpp"

namespace enmpc::sim {

using ConverterPlugins = PluginList<TwoLevelPlugin, Npc3Plugin>;

}  // namespace enmpc::sim
