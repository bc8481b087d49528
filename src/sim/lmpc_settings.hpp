#pragma once
// The settings of the linearised MPC (type = "lmpc"), appended to the tables of settings.hpp,
// and their JSON form for summary.json.

#include <span>

#include <nlohmann/json.hpp>

#include "settings.hpp"

namespace enmpc::sim {

std::span<const NumberSetting> lmpc_number_settings();
std::span<const ChoiceSetting> lmpc_choice_settings();
nlohmann::json lmpc_json(const LmpcParams<double>& params);

}  // namespace enmpc::sim
