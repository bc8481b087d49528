#pragma once
// Converter plug-in: the three-level neutral-point-clamped inverter (converter.type = "npc3",
// include/enmpc/inverter/npc3_converter.hpp, docs/converters.md): 27 states, -1 <-> +1 forbidden,
// two dc-link capacitors. [converter] holds the capacitance, [converter.device] the devices
// (device_fields.hpp); vdc stays the run's.

#include <fmt/format.h>

#include "converter_plugin.hpp"
#include "device_fields.hpp"
#include "enmpc/inverter/npc3_converter.hpp"

namespace enmpc::sim {

struct Npc3Plugin {
  static constexpr const char* kType = "npc3";
  static constexpr const char* kDescription =
      "three-level neutral-point-clamped inverter: 27 states, -1 <-> +1 forbidden, two dc-link "
      "capacitors (docs/converters.md)";
  using Model = Npc3Converter<double>;
  using Parameters = Npc3Parameters<double>;

  static constexpr PluginField<Parameters> kFields[] = {
      {number_setting("capacitance", nullptr, 0, 1, true, false, "F",
                      "Each of the two dc-link capacitors; default 1e-3"),
       &Parameters::capacitance},
  };
  static constexpr auto kSettings = with_device_settings<Parameters>(field_settings(kFields));

  static constexpr std::span<const Setting> settings() { return kSettings; }
  static Parameters parameters(const Scenario& s) {
    Parameters p;
    p.vdc = s.vdc;
    read_fields(s.converter, kFields, p);
    read_device_fields(s.converter, p);
    return p;
  }
  static Model model(const Parameters& p) { return Model(p); }
  static std::string check(const Parameters& p) { return message_of(p.validate()); }
  static nlohmann::json parameters_json(const Parameters& p) {
    return {{"vdc", p.vdc}, {"capacitance", p.capacitance}, {"device", device_json(p)}};
  }
  static std::vector<std::pair<std::string, double>> state_values(const Model::State& s) {
    return {{"v_np", s.v_np}};  // [V]
  }
};

}  // namespace enmpc::sim
