#pragma once
// Machine plug-in: the LIM with Duncan's end effects (machine.type = "lim-end-effects",
// include/enmpc/model/lim_end_effects_machine.hpp, docs/machines.md). Its keys are Table 2's and
// the primary length and leakage split; every controller predicts with the plain LIM of those
// parameters (the study of docs/machines.md).

#include "enmpc/model/lim_end_effects_machine.hpp"
#include "lim.hpp"

namespace enmpc::sim {

struct LimEndEffectsPlugin {
  static constexpr const char* kType = "lim-end-effects";
  static constexpr const char* kDescription =
      "the LIM with Duncan's end effects (docs/machines.md); controllers keep the plain LIM model";
  static constexpr MachineUnits kUnits = kLinearUnits;
  static constexpr const char* kFluxName = "secondary flux";
  using Parameters = LimEndEffectsParameters<double>;
  // The names of the state's entries (Model::State::to_array()), in the machine's units.
  static constexpr const char* kStateNames[] = {"i_alpha", "i_beta", "lambda_alpha", "lambda_beta",
                                                "v"};
  using Model = LimEndEffectsMachine<double>;

  using Lim = LimFields<Parameters, &Parameters::lim>;
  static constexpr PluginField<Parameters> kOwnFields[] = {
      {number_setting(
           "primary_length", nullptr, 0, 100, true, false, "m",
           "Primary length l of Duncan's Q = l Rr / ((Lm + Llr) v); default 0.216 = 2 np h"),
       &Parameters::primary_length},
      {number_setting(
           "secondary_leakage_share", nullptr, 0, 1, false, false, "-",
           "Share of Ls + Lr - 2 Lm that is secondary leakage Llr; default: Lr - Lm (the "
           "split of the LIM keys)"),
       nullptr, [](Parameters& p, double x) { p.secondary_leakage_share = x; },
       [](const Parameters& p) { return p.secondary_leakage_share.value_or(0.0); }},
  };
  static constexpr auto kSettings = [] {
    std::array<Setting, std::size(Lim::kFields) + std::size(kOwnFields)> all{};
    std::size_t i = 0;
    for (const auto& f : Lim::kFields) all[i++] = f.setting;
    for (const auto& f : kOwnFields) all[i++] = f.setting;
    return all;
  }();

  static constexpr std::span<const Setting> settings() { return kSettings; }
  static Parameters defaults(const PluginSettings&) { return {}; }
  static Parameters apply(const PluginSettings& table, Parameters p) {
    read_fields(table, Lim::kFields, p);
    read_fields(table, kOwnFields, p);
    return p;
  }
  static Parameters scale_rs(Parameters p, double scale) {
    p.lim.Rs *= scale;
    return p;
  }
  static Model model(const Parameters& p) { return Model(p); }
  static std::string check(const Parameters& p) { return message_of(p.validate()); }
  static nlohmann::json parameters_json(const PluginSettings&, const Parameters& p) {
    nlohmann::json j = lim_parameters_json(p.lim);
    j["primary_length"] = p.primary_length;
    j["primary_leakage"] = p.primary_leakage();      // Lls [H]
    j["secondary_leakage"] = p.secondary_leakage();  // Llr [H]
    return j;
  }
  // The controllers' model: the LIM part as it is (the leakage split is the plant's).
  static LimParameters<double> lim_model(const Parameters& p) { return p.lim; }
  static double rated_current(const Parameters&) { return kLimRatedCurrent; }  // the LIM's
  static double harmonic_inductance(const Parameters& p) { return p.lim.sigma() * p.lim.Ls; }
  static void experiment(Scenario&) {}  // the paper's
};

}  // namespace enmpc::sim
