#pragma once
// Converter plug-in: the paper's two-level three-phase inverter (converter.type = "2l", eqs 8-10,
// Table 1), the default. Its one parameter is the run's vdc.

#include "converter_plugin.hpp"
#include "enmpc/inverter/two_level_converter.hpp"

namespace enmpc::sim {

struct TwoLevelPlugin {
  static constexpr const char* kType = "2l";
  static constexpr const char* kDescription =
      "the paper's two-level three-phase inverter (eqs 8-10, Table 1), 8 switch states";
  using Model = TwoLevelConverter<double>;
  using Parameters = Model::Parameters;

  static constexpr std::span<const Setting> settings() { return {}; }
  static Parameters parameters(const Scenario& s) { return {s.vdc}; }
  static Model model(const Parameters& p) { return Model(p); }
  static std::string check(const Parameters&) { return {}; }  // vdc is checked by the run
  static nlohmann::json parameters_json(const Parameters& p) { return {{"vdc", p.vdc}}; }
  static std::vector<std::pair<std::string, double>> state_values(const Model::State&) {
    return {};
  }
};

}  // namespace enmpc::sim
