#pragma once
// Machine plug-in: the permanent-magnet synchronous machine (machine.type = "pmsm",
// include/enmpc/model/pmsm_machine.hpp, docs/machines.md), surface or interior: speeds in rad/s
// (mechanical), loads in N m. Its controllers measure i_s, omega_m and theta_e.

#include "enmpc/model/pmsm_machine.hpp"
#include "machine_plugin.hpp"

namespace enmpc::sim {

struct PmsmPlugin {
  static constexpr const char* kType = "pmsm";
  static constexpr const char* kDescription =
      "permanent-magnet synchronous machine, surface or interior (docs/machines.md): rad/s, N m";
  static constexpr MachineUnits kUnits = kRotaryUnits;
  static constexpr const char* kFluxName = "stator flux";
  using Parameters = PmsmParameters<double>;
  // The names of the state's entries (Model::State::to_array()), in the machine's units.
  static constexpr const char* kStateNames[] = {"i_d", "i_q", "omega_m", "theta_e"};
  using Model = PmsmMachine<double>;

  static constexpr PluginField<Parameters> kFields[] = {
      {number_setting("Rs", nullptr, 0, 100, true, false, "ohm",
                      "Stator resistance; default per variant (docs/machines.md)"),
       &Parameters::Rs},
      {number_setting("Ld", nullptr, 0, 10, true, false, "H", "d-axis inductance"),
       &Parameters::Ld},
      {number_setting("Lq", nullptr, 0, 10, true, false, "H", "q-axis inductance"),
       &Parameters::Lq},
      {number_setting("psi_pm", nullptr, 0, 100, false, false, "Wb",
                      "Magnet flux linkage (peak per phase)"),
       &Parameters::psi_pm},
      {number_setting("pole_pairs", nullptr, 1, 50, false, true, "-", "Pole pairs p"),
       &Parameters::pole_pairs},
      {number_setting("J", nullptr, 0, 1e4, true, false, "kg m^2", "Rotor inertia"),
       &Parameters::J},
      {number_setting("B", nullptr, 0, 1e4, false, false, "N m s", "Viscous friction; default 0"),
       &Parameters::B},
  };
  static constexpr const char* kVariants[] = {"surface", "interior"};
  static constexpr Setting kVariant = [] {
    Setting s{"variant", nullptr, SettingKind::kChoice};
    s.allowed = kVariants;
    s.help =
        "surface: Modelica SM_PermanentMagnetData (default); interior: GEM's default PMSM; the "
        "other keys override its values";
    return s;
  }();
  static constexpr auto kSettings = [] {
    std::array<Setting, std::size(kFields) + 1> all{};
    std::size_t i = 0;
    for (const auto& f : kFields) all[i++] = f.setting;
    all[i] = kVariant;
    return all;
  }();

  static constexpr std::span<const Setting> settings() { return kSettings; }
  static std::string variant(const PluginSettings& machine) {
    return machine.choice_or("variant", "surface");
  }
  static Parameters defaults(const PluginSettings& machine) {
    return variant(machine) == "interior" ? interior_pmsm_parameters<double>()
                                          : surface_pmsm_parameters<double>();
  }
  static Parameters apply(const PluginSettings& table, Parameters p) {
    read_fields(table, kFields, p);
    return p;
  }
  static Parameters scale_rs(Parameters p, double scale) {
    p.Rs *= scale;
    return p;
  }
  static Model model(const Parameters& p) { return Model(p); }
  // The nominal current of each variant's source, phase rms: the Modelica SM_PermanentMagnetData
  // 100 A rms (surface); GEM's nominal i = 240 A, a dq amplitude, 240/sqrt 2 A rms (interior).
  // The harmonic current flows through the stator inductances; their mean for an interior
  // machine (the floor is then an approximation: docs/DRIVE_QUALITY.md).
  static double harmonic_inductance(const Parameters& p) { return 0.5 * (p.Ld + p.Lq); }
  static double rated_current(const Parameters& p) {
    return p.surface() ? 100.0 : 240.0 / std::numbers::sqrt2;
  }
  static std::string check(const Parameters& p) { return message_of(p.validate()); }
  static nlohmann::json parameters_json(const PluginSettings& machine, const Parameters& p) {
    nlohmann::json j = {{"variant", variant(machine)}};
    write_fields(p, kFields, j);
    return j;
  }
  // scenarios/machines/pmsm.toml's experiment: 0 -> 100 rad/s in 0.2 s, load 100 -> 200 N m at
  // 0.5 s, current limit 300 A; settled within +-0.15 rad/s (0.15 % of the reference, as the
  // LIM's 3 mm/s is of 2 m/s).
  static void experiment(Scenario& s) {
    s.reference = ramp_then_hold(100.0, 0.2);
    s.settle_band = 0.15;
    s.load = StepProfile(100.0, {{0.5, 200.0}});
    s.limits.current_max = 300;
  }
};

}  // namespace enmpc::sim
