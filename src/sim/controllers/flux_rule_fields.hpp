#pragma once
// The keys of the loss-minimising flux reference (control/loss_minimising_flux.hpp) that every
// controller with a flux reference has (FOC and DTC on the LIM family, ENMPC on the fast
// search): the rule, the floor and the lag. Params is the controller's settings struct, with
// members flux_reference_rule and loss_minimising_flux; Outer the Settings member holding it.
// The rule's ceiling is not a key: it is the run's flux limit (limits.flux_max).

#include "controller_plugin.hpp"
#include "enmpc/control/loss_minimising_flux.hpp"

namespace enmpc::sim {

inline constexpr Named<FluxReferenceRule> kFluxReferenceRules[] = {
    {"fixed", FluxReferenceRule::kFixed}, {"loss-minimising", FluxReferenceRule::kLossMinimising}};

inline constexpr const char* kLossMinimisingCondition =
    "with flux_reference_rule = \"loss-minimising\"";

template <class Settings, auto Outer>
struct FluxRuleFields {
  using Read = bool (*)(const Scenario&, const Settings&);

  static bool loss_minimising(const Settings& s) {
    return (s.*Outer).flux_reference_rule == FluxReferenceRule::kLossMinimising;
  }

  // flux_reference_rule, read where `read` says (nullptr: always).
  static constexpr ControllerField<Settings> rule(const char* condition = nullptr,
                                                  Read read = nullptr) {
    ControllerField<Settings> f{
        choice_setting(
            "flux_reference_rule", "--flux-reference-rule", kNamesOf<kFluxReferenceRules>,
            "Where the flux reference comes from: fixed (the controller's flux setting, "
            "the default) or loss-minimising (lambda_r*(F) minimising the copper loss at "
            "the controller's own thrust: FOC's speed-PI output, DTC's and ENMPC's force "
            "estimate; clamped to [flux_reference_min, the flux limit] and lagged at Lr/Rr; "
            "docs/controller.md)"),
        [](Settings& x, const SettingValue& v) {
          for (const auto& n : kFluxReferenceRules)
            if (choice_of(v) == n.name) (x.*Outer).flux_reference_rule = n.value;
        },
        [](const Settings& x) -> SettingValue {
          return std::string(loss_minimising(x) ? "loss-minimising" : "fixed");
        },
        nullptr,  // written by json(), with the rule only: a fixed run's summary is unchanged
        read};
    f.setting.condition = condition;
    return f;
  }
  static constexpr ControllerField<Settings> minimum() {
    ControllerField<Settings> f{
        number_setting("flux_reference_min", nullptr, 0, 2, true, false, "Wb",
                       "Floor of the loss-minimising secondary-flux reference (default 0.056 Wb, "
                       "Table 2's rated secondary flux)"),
        [](Settings& x, const SettingValue& v) {
          (x.*Outer).loss_minimising_flux.flux_min = number_of(v);
        },
        [](const Settings& x) -> SettingValue { return (x.*Outer).loss_minimising_flux.flux_min; },
        nullptr, [](const Scenario&, const Settings& x) { return loss_minimising(x); }};
    f.setting.condition = kLossMinimisingCondition;
    return f;
  }
  static constexpr ControllerField<Settings> time() {
    ControllerField<Settings> f{
        number_setting("flux_reference_time", nullptr, 0, 10, false, false, "s",
                       "Time constant of the loss-minimising flux reference's first-order lag; "
                       "0 (default) = the secondary time constant Lr/Rr of the model"),
        [](Settings& x, const SettingValue& v) {
          (x.*Outer).loss_minimising_flux.time_constant = number_of(v);
        },
        [](const Settings& x) -> SettingValue {
          return (x.*Outer).loss_minimising_flux.time_constant;
        },
        nullptr, [](const Scenario&, const Settings& x) { return loss_minimising(x); }};
    f.setting.condition = kLossMinimisingCondition;
    return f;
  }

  // summary.json's entries: none with the fixed rule.
  static void json(const Settings& s, nlohmann::json& j) {
    if (!loss_minimising(s)) return;
    const auto& p = (s.*Outer).loss_minimising_flux;
    j["flux_reference_rule"] = "loss-minimising";
    j["flux_reference_min"] = p.flux_min;
    j["flux_reference_max"] = p.flux_max;
    j["flux_reference_time"] = p.time_constant;
  }
};

}  // namespace enmpc::sim
