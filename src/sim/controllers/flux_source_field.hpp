#pragma once
// The flux_source key of the controllers that predict from the secondary flux (ENMPC, LMPC):
// the estimator's (Fig. 2) or, for studies, the plant's true flux.

#include "estimator_fields.hpp"

namespace enmpc::sim {

inline constexpr const char* kFluxSources[] = {"estimated", "true"};

template <class Settings, FluxSource Settings::*source>
constexpr ControllerField<Settings> flux_source_field(const char* summary) {
  Setting s = choice_setting(
      "flux_source", nullptr, kFluxSources,
      "Flux given to the controller: the estimator's (Fig. 2) or the plant's true flux (flag "
      "--true-flux)");
  s.condition = "on a machine with a flux estimator (the LIM family, induction)";
  return {s,
          [](Settings& x, const SettingValue& v) {
            x.*source = choice_of(v) == "true" ? FluxSource::kTrue : FluxSource::kEstimated;
          },
          [](const Settings& x) -> SettingValue {
            return std::string(x.*source == FluxSource::kTrue ? "true" : "estimated");
          },
          summary, [](const Scenario& run, const Settings&) { return runs_estimator(run); }};
}

}  // namespace enmpc::sim
