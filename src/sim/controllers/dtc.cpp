// Controller plug-in: classical DTC with a PI speed loop (the paper's baseline, its ref. [29];
// include/enmpc/control/dtc.hpp), on the LIM family and the induction machine with the
// two-level inverter.

#include "enmpc/control/dtc.hpp"
#include "enmpc/control/induction_tuning.hpp"
#include "estimator_fields.hpp"
#include "flux_rule_fields.hpp"
#include "sim/controller_loop.hpp"

namespace enmpc::sim {
namespace {

struct DtcSettings {
  DtcParams<double> params;
  EstimatorSettings estimator;
};

constexpr Named<DtcForceLimit> kForceLimits[] = {{"mean", DtcForceLimit::kMeanForce},
                                                 {"reference", DtcForceLimit::kReference}};

struct DtcPlugin {
  static constexpr const char* kType = "dtc";
  static constexpr const char* kLabel = "DTC";
  static constexpr const char* kDescription =
      "classical DTC (Takahashi's table, hysteresis bands) with a PI speed loop: the paper's "
      "baseline";
  using Settings = DtcSettings;
  using S = DtcSettings;
  using P = DtcParams<double>;
  using FluxRule = FluxRuleFields<S, &S::params>;

  static constexpr ControllerField<S> kFields[] = {
      number_field<S, &S::params, &P::Ts>(
          number_setting("period", "--ts", 1e-6, 1e-2, false, false, "s", "DTC sampling period"),
          "Ts"),
      [] {
        ControllerField<S> f = number_field<S, &S::params, &P::flux_reference>(
            number_setting("flux_reference", nullptr, 0, 2, true, false, "Wb",
                           "DTC primary-flux reference (flux_reference_rule = fixed)"),
            "flux_reference");
        f.setting.condition = "with flux_reference_rule = \"fixed\"";
        f.read = [](const Scenario&, const S& x) { return !FluxRule::loss_minimising(x); };
        return f;
      }(),
      FluxRule::rule(),
      FluxRule::minimum(),
      FluxRule::time(),
      number_field<S, &S::params, &P::flux_band>(
          number_setting("flux_band", "--flux-band", 0, 1, false, false, "Wb",
                         "DTC flux comparator half-width"),
          "flux_band"),
      number_field<S, &S::params, &P::force_band>(
          number_setting("force_band", "--force-band", 0, 5000, false, false, "N",
                         "DTC force comparator half-width"),
          "force_band"),
      number_field<S, &S::params, &P::speed_kp>(
          number_setting("speed_kp", "--speed-kp", 0, 1e7, false, false, "N/(m/s)",
                         "DTC speed PI proportional gain"),
          "speed_kp"),
      number_field<S, &S::params, &P::speed_ki>(
          number_setting("speed_ki", "--speed-ki", 0, 1e9, false, false, "N/m",
                         "DTC speed PI integral gain"),
          "speed_ki"),
      number_field<S, &S::params, &P::force_max>(
          number_setting("force_max", nullptr, 0, 1e5, true, false, "N",
                         "DTC force limit (on the mean force or on F*: force_limit)"),
          "force_max"),
      enum_field<S, &S::params, &P::force_limit, kForceLimits>(
          "force_limit", nullptr,
          "What the DTC force limit bounds: mean (the speed PI may ask force_max + force_band, so "
          "the hysteresis's mean force reaches force_max; the default) or reference (F* <= "
          "force_max; studies/baselines)",
          "force_limit"),
      EstimatorFields<S, &S::estimator>::kind(),
      EstimatorFields<S, &S::estimator>::crossover(),
  };
  static constexpr auto kSettings = settings_of(kFields);
  static std::span<const ControllerField<S>> fields() { return kFields; }

  template <class MP>
  static S defaults(const Scenario& s) {
    S settings;
    if constexpr (std::is_same_v<MP, InductionPlugin>) {
      settings.params = induction_dtc_params(nominal_parameters<MP>(s), s.vdc);
    } else if constexpr (!std::is_void_v<MP>) {
      if constexpr (LimStructuredPlugin<MP>)
        settings.params.model = MP::lim_model(nominal_parameters<MP>(s));
    }
    settings.params.vdc = s.vdc;  // the controller knows the DC link
    return settings;
  }
  // The loss-minimising rule's ceiling is the drive's flux limit.
  static void finish(S& s, const Scenario& scenario) {
    s.params.loss_minimising_flux.flux_max = effective_limits(scenario).flux_max;
  }
  static std::string check(const S& s, const Scenario&) {
    const Error e = s.params.validate();
    return e == Error::kNone ? std::string() : fmt::format("DTC: {}", describe(e));
  }
  static void json(const S& s, const Scenario&, nlohmann::json& j) {
    j["model"] = lim_parameters_json(s.params.model);
    FluxRule::json(s, j);
  }
  static double period(const S& s) { return s.params.Ts; }

  template <class MP, class CP>
  static constexpr bool kRunsOn = LimStructuredPlugin<MP>&& std::is_same_v<CP, TwoLevelPlugin>;

  // DTC measures currents and speed only (it integrates its own primary flux, eq 15); the
  // run's secondary-flux estimator runs beside it for the trace.
  template <class MP, class CP>
  static auto make(const Scenario& scenario, const S& s, const typename MP::Parameters&,
                   const typename CP::Model& converter) {
    using M = typename MP::Model;
    using C = typename CP::Model;
    FluxObserver<M, C> observer(converter, s.estimator, s.params.model, s.params.Ts, s.params.vdc,
                                FluxSource::kEstimated);
    return std::unique_ptr<BasicLoopController<M, C>>(
        std::make_unique<ControllerLoop<M, C, Dtc<double>>>(
            Dtc<double>(s.params), std::move(observer), scenario.reference));
  }
};

}  // namespace

extern constinit const ControllerEntry kDtcController =
    controller_entry<DtcPlugin>(DtcPlugin::kSettings);

}  // namespace enmpc::sim
