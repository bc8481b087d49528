#pragma once
// Converter plug-in: the paper's two-level three-phase inverter (converter.type = "2l", eqs 8-10,
// Table 1), the default. Its parameters are the run's vdc and its devices ([converter.device],
// device_fields.hpp).

#include "converter_plugin.hpp"
#include "device_fields.hpp"
#include "enmpc/inverter/two_level_converter.hpp"

namespace enmpc::sim {

struct TwoLevelPlugin {
  static constexpr const char* kType = "2l";
  static constexpr const char* kDescription =
      "the paper's two-level three-phase inverter (eqs 8-10, Table 1), 8 switch states";
  using Model = TwoLevelConverter<double>;
  using Parameters = Model::Parameters;

  static constexpr auto kSettings = with_device_settings<Parameters>(std::array<Setting, 0>{});

  static constexpr std::span<const Setting> settings() { return kSettings; }
  static Parameters parameters(const Scenario& s) {
    Parameters p;
    p.vdc = s.vdc;
    read_device_fields(s.converter, p);
    return p;
  }
  static Model model(const Parameters& p) { return Model(p); }
  // vdc is checked by the run; the device keys' ranges by the key table.
  static std::string check(const Parameters& p) { return message_of(p.device.validate()); }
  static nlohmann::json parameters_json(const Parameters& p) {
    return {{"vdc", p.vdc}, {"device", device_json(p)}};
  }
  static std::vector<std::pair<std::string, double>> state_values(const Model::State&) {
    return {};
  }
};

}  // namespace enmpc::sim
