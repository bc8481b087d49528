#pragma once
// Machine plug-in: the paper's linear induction motor (machine.type = "lim", eqs 1-7, Table 2),
// the default. Its keys are Table 2's.

#include <fmt/format.h>

#include "enmpc/model/lim_machine.hpp"
#include "machine_plugin.hpp"

namespace enmpc::sim {

// Table 2's keys of a LIM, shared with the machines built on it (lim-end-effects).
template <class Parameters, LimParameters<double> Parameters::*lim>
struct LimFields {
  template <double LimParameters<double>::*member>
  static constexpr PluginField<Parameters> field(Setting setting) {
    return {setting, nullptr, [](Parameters& p, double x) { (p.*lim).*member = x; },
            [](const Parameters& p) { return (p.*lim).*member; }};
  }
  using L = LimParameters<double>;
  static constexpr PluginField<Parameters> kFields[] = {
      field<&L::Rs>(
          number_setting("Rs", nullptr, 0, 1e3, true, false, "ohm", "Primary resistance Rs")),
      field<&L::Rr>(
          number_setting("Rr", nullptr, 0, 1e3, true, false, "ohm", "Secondary resistance Rr")),
      field<&L::Ls>(
          number_setting("Ls", nullptr, 0, 10, true, false, "H", "Primary inductance Ls")),
      field<&L::Lr>(
          number_setting("Lr", nullptr, 0, 10, true, false, "H", "Secondary inductance Lr")),
      field<&L::Lm>(
          number_setting("Lm", nullptr, 0, 10, true, false, "H", "Magnetizing inductance Lm")),
      field<&L::h>(number_setting("h", nullptr, 0, 10, true, false, "m", "Pole pitch h")),
      field<&L::M>(number_setting("M", nullptr, 0, 1e6, true, false, "kg", "Mover mass M")),
      field<&L::D>(number_setting("D", nullptr, 0, 1e6, false, false, "kg/s",
                                  "Viscous friction and iron-loss coefficient D")),
      field<&L::np>(number_setting("np", nullptr, 1, 100, false, true, "-", "Pole pairs np")),
  };
};

// Table 2's parameters with their derived constants (summary.json).
inline nlohmann::json lim_parameters_json(const LimParameters<double>& p) {
  return {{"Rs", p.Rs}, {"Rr", p.Rr},         {"Ls", p.Ls},   {"Lr", p.Lr},
          {"Lm", p.Lm}, {"h", p.h},           {"M", p.M},     {"D", p.D},
          {"np", p.np}, {"sigma", p.sigma()}, {"Tr", p.Tr()}, {"kf", p.kf()}};
}

// The paper's LIM nameplate current, phase rms [A] (Section V: 3-phase, 8-pole, 3 kW, 180 V, 14.2
// A).
inline constexpr double kLimRatedCurrent = 14.2;

struct LimPlugin {
  static constexpr const char* kType = "lim";
  static constexpr const char* kDescription =
      "the paper's linear induction motor (eqs 1-7), Table 2 unless [machine] or [plant] says "
      "otherwise";
  static constexpr MachineUnits kUnits = kLinearUnits;
  static constexpr const char* kFluxName = "secondary flux";
  using Parameters = LimParameters<double>;
  // The names of the state's entries (Model::State::to_array()), in the machine's units.
  static constexpr const char* kStateNames[] = {"i_alpha", "i_beta", "lambda_alpha", "lambda_beta",
                                                "v"};
  using Model = LimMachine<double>;

  // Parameters seen as a struct with one LimParameters member: the LIM itself.
  struct Self {
    LimParameters<double> lim;
  };
  static constexpr auto& fields() { return LimFields<Self, &Self::lim>::kFields; }
  static constexpr auto kSettings = field_settings(LimFields<Self, &Self::lim>::kFields);

  static constexpr std::span<const Setting> settings() { return kSettings; }
  static Parameters defaults(const PluginSettings&) { return {}; }  // Table 2
  static Parameters apply(const PluginSettings& table, Parameters p) {
    Self self{p};
    read_fields(table, fields(), self);
    return self.lim;
  }
  static Parameters scale_rs(Parameters p, double scale) {
    p.Rs *= scale;
    return p;
  }
  static Model model(const Parameters& p) { return Model(p); }
  static std::string check(const Parameters& p) { return message_of(p.validate()); }
  static nlohmann::json parameters_json(const PluginSettings&, const Parameters& p) {
    return lim_parameters_json(p);
  }
  static LimParameters<double> lim_model(const Parameters& p) { return p; }
  // The nameplate's 14.2 A (Section V of the paper: 3 kW, 180 V, 14.2 A), phase rms.
  static double rated_current(const Parameters&) { return kLimRatedCurrent; }
  // What the harmonic voltages drive the harmonic current through: the total leakage sigma Ls.
  static double harmonic_inductance(const Parameters& p) { return p.sigma() * p.Ls; }
  static void experiment(Scenario&) {}  // the paper's: Scenario's defaults
};

}  // namespace enmpc::sim
