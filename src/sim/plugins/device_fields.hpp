#pragma once
// The keys of a converter's devices, [converter.device] in a scenario file (device_losses.hpp,
// docs/converters.md): each a number written once for every converter whose parameters hold a
// DeviceParameters<double> `device`.

#include <array>
#include <cstddef>

#include <nlohmann/json.hpp>

#include "enmpc/inverter/device_losses.hpp"
#include "plugin_fields.hpp"

namespace enmpc::sim {

template <class Parameters, double DeviceParameters<double>::*Member>
constexpr PluginField<Parameters> device_field(const char* key, double low, double high,
                                               bool low_open, const char* unit, const char* help) {
  PluginField<Parameters> f{number_setting(key, nullptr, low, high, low_open, false, unit, help)};
  f.store = [](Parameters& p, double x) { p.device.*Member = x; };
  f.load = [](const Parameters& p) { return p.device.*Member; };
  return f;
}

// The nine keys, defaults those of DeviceParameters (SKM 50 GB 063 D).
template <class Parameters>
constexpr std::array<PluginField<Parameters>, 9> device_fields() {
  using D = DeviceParameters<double>;
  return {{
      device_field<Parameters, &D::e_on>(
          "device.e_on", 0, 10, false, "J",
          "IGBT turn-on energy at the reference current and voltage; default 2.5e-3"),
      device_field<Parameters, &D::e_off>(
          "device.e_off", 0, 10, false, "J",
          "IGBT turn-off energy at the reference current and voltage; default 1.8e-3"),
      device_field<Parameters, &D::e_rr>(
          "device.e_rr", 0, 10, false, "J",
          "Diode reverse-recovery energy at the reference current and voltage; default 0.24e-3"),
      device_field<Parameters, &D::reference_current>(
          "device.reference_current", 0, 1e5, true, "A",
          "Current of the switching energies' test point; default 50"),
      device_field<Parameters, &D::reference_voltage>(
          "device.reference_voltage", 0, 1e5, true, "V",
          "Voltage (physical) of the switching energies' test point; default 300"),
      device_field<Parameters, &D::igbt_threshold>("device.igbt_threshold", 0, 100, false, "V",
                                                   "IGBT threshold voltage V_CE0; default 1.4"),
      device_field<Parameters, &D::igbt_resistance>("device.igbt_resistance", 0, 100, false, "ohm",
                                                    "IGBT slope resistance; default 0.020"),
      device_field<Parameters, &D::diode_threshold>("device.diode_threshold", 0, 100, false, "V",
                                                    "Diode threshold voltage; default 0.9"),
      device_field<Parameters, &D::diode_resistance>(
          "device.diode_resistance", 0, 100, false, "ohm", "Diode slope resistance; default 0.010"),
  }};
}

template <class Parameters>
inline constexpr std::array<PluginField<Parameters>, 9> kDeviceFields = device_fields<Parameters>();

// The registry's rows of `first` followed by the device keys.
template <class Parameters, std::size_t N>
constexpr std::array<Setting, N + 9> with_device_settings(const std::array<Setting, N>& first) {
  std::array<Setting, N + 9> all{};
  for (std::size_t i = 0; i < N; ++i) all[i] = first[i];
  for (std::size_t i = 0; i < 9; ++i) all[N + i] = kDeviceFields<Parameters>[i].setting;
  return all;
}

// Every device key given in `table` overrides p's device.
template <class Parameters>
void read_device_fields(const PluginSettings& table, Parameters& p) {
  for (const PluginField<Parameters>& f : kDeviceFields<Parameters>)
    if (const std::optional<double> given = table.number(f.setting.key)) f.store(p, *given);
}

// p's device as summary.json's converter.parameters.device: {"e_on": ..., ...}, each under its
// key without "device." (settings.cpp resolves "device.e_on" through it).
template <class Parameters>
nlohmann::json device_json(const Parameters& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const PluginField<Parameters>& f : kDeviceFields<Parameters>)
    j[std::string(f.setting.key).substr(7)] = f.load(p);
  return j;
}

}  // namespace enmpc::sim
