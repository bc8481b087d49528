#pragma once
// Machine plug-in: the rotary squirrel-cage induction machine (machine.type = "induction",
// include/enmpc/model/induction_machine.hpp, docs/machines.md): speeds in rad/s (mechanical),
// loads in N m. The LIM's controllers control it through InductionParameters::as_lim_parameters(),
// starting from control/induction_tuning.hpp's settings, which their plug-ins evaluate on the
// run's nominal machine (the [machine] keys over these defaults), not on Krause's.

#include "enmpc/model/induction_machine.hpp"
#include "lim.hpp"

namespace enmpc::sim {

struct InductionPlugin {
  static constexpr const char* kType = "induction";
  static constexpr const char* kDescription =
      "rotary squirrel-cage induction machine (Krause's 3 hp; docs/machines.md): rad/s, N m";
  static constexpr MachineUnits kUnits = kRotaryUnits;
  static constexpr const char* kFluxName = "rotor flux";
  using Parameters = InductionParameters<double>;
  // The names of the state's entries (Model::State::to_array()), in the machine's units.
  static constexpr const char* kStateNames[] = {"i_alpha", "i_beta", "lambda_alpha", "lambda_beta",
                                                "omega_m"};
  using Model = InductionMachine<double>;

  static constexpr PluginField<Parameters> kFields[] = {
      {number_setting("Rs", nullptr, 0, 100, true, false, "ohm",
                      "Stator resistance; default 0.435 (Krause's 3 hp)"),
       &Parameters::Rs},
      {number_setting("Rr", nullptr, 0, 100, true, false, "ohm",
                      "Rotor resistance referred to the stator; default 0.816"),
       &Parameters::Rr},
      {number_setting("Ls", nullptr, 0, 10, true, false, "H",
                      "Stator inductance Lls + Lm; default (0.754 + 26.13)/(120 pi)"),
       &Parameters::Ls},
      {number_setting("Lr", nullptr, 0, 10, true, false, "H",
                      "Rotor inductance Llr + Lm; default (0.754 + 26.13)/(120 pi)"),
       &Parameters::Lr},
      {number_setting("Lm", nullptr, 0, 10, true, false, "H",
                      "Magnetising inductance; default 26.13/(120 pi)"),
       &Parameters::Lm},
      {number_setting("pole_pairs", nullptr, 1, 50, false, true, "-", "Pole pairs p; default 2"),
       &Parameters::pole_pairs},
      {number_setting("J", nullptr, 0, 1e4, true, false, "kg m^2", "Rotor inertia; default 0.089"),
       &Parameters::J},
      {number_setting("B", nullptr, 0, 1e4, false, false, "N m s",
                      "Viscous friction; default 0 (not given by Krause)"),
       &Parameters::B},
  };
  static constexpr auto kSettings = field_settings(kFields);

  static constexpr std::span<const Setting> settings() { return kSettings; }
  static Parameters defaults(const PluginSettings&) { return {}; }
  static Parameters apply(const PluginSettings& table, Parameters p) {
    read_fields(table, kFields, p);
    return p;
  }
  static Parameters scale_rs(Parameters p, double scale) {
    p.Rs *= scale;
    return p;
  }
  static Model model(const Parameters& p) { return Model(p); }
  static std::string check(const Parameters& p) { return message_of(p.validate()); }
  static nlohmann::json parameters_json(const PluginSettings&, const Parameters& p) {
    nlohmann::json j = nlohmann::json::object();
    write_fields(p, kFields, j);
    return j;
  }
  static LimParameters<double> lim_model(const Parameters& p) { return p.as_lim_parameters(); }
  // Krause's 3 hp machine at its rating (220 V line, 60 Hz, 1710 r/min, slip 0.05): the
  // per-phase equivalent circuit of the default parameters draws 8.84 A rms.
  static double rated_current(const Parameters&) { return 8.84; }
  // The total leakage sigma Ls: the harmonic current's inductance.
  static double harmonic_inductance(const Parameters& p) { return p.sigma() * p.Ls; }
  // scenarios/machines/induction.toml's experiment: 0 -> 100 rad/s in 0.5 s, load 5 -> 10 N m
  // at 0.7 s, rotor flux limit 0.6 Wb, current limit 30 A (control/induction_tuning.hpp);
  // settled within +-0.15 rad/s (0.15 % of the reference, as the LIM's 3 mm/s is of 2 m/s).
  static void experiment(Scenario& s) {
    s.reference = ramp_then_hold(100.0, 0.5);
    s.settle_band = 0.15;
    s.load = StepProfile(5.0, {{0.7, 10.0}});
    s.limits = {0.6, 30.0};
  }
};

}  // namespace enmpc::sim
