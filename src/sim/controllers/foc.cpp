// Controller plug-in: field-oriented control with SVPWM (what industry would use): indirect
// rotor-flux orientation on the LIM family and the induction machine (control/foc.hpp), rotor
// orientation from a position sensor on the PMSM (control/pmsm_foc.hpp); two-level inverter.

#include "enmpc/control/foc.hpp"
#include "enmpc/control/induction_tuning.hpp"
#include "enmpc/control/pmsm_foc.hpp"
#include "estimator_fields.hpp"
#include "flux_rule_fields.hpp"
#include "sim/controller_loop.hpp"

namespace enmpc::sim {
namespace {

struct FocSettings {
  FocParams<double> lim;       // the LIM family
  PmsmFocParams<double> pmsm;  // the PMSM
  bool on_pmsm = false;
  EstimatorSettings estimator;
};

using S = FocSettings;

bool on_lim_family(const Scenario&, const S& s) {
  return !s.on_pmsm;
}
bool on_pmsm(const Scenario&, const S& s) {
  return s.on_pmsm;
}

// A key of the LIM family's FOC only.
template <auto Member>
constexpr ControllerField<S> lim_number(Setting setting, const char* summary) {
  setting.condition = "on the LIM family and the induction machine";
  ControllerField<S> f = number_field<S, &S::lim, Member>(setting, summary);
  f.read = on_lim_family;
  return f;
}
// A key of the PMSM's FOC only.
template <auto Member>
constexpr ControllerField<S> pmsm_number(Setting setting, const char* summary) {
  setting.condition = "on the PMSM";
  ControllerField<S> f = number_field<S, &S::pmsm, Member>(setting, summary);
  f.read = on_pmsm;
  return f;
}
// A key both read: the LIM family's member and the PMSM's.
template <auto LimMember, auto PmsmMember>
constexpr ControllerField<S> both_number(Setting setting, const char* summary) {
  return {
      setting,
      [](S& s, const SettingValue& v) {
        s.lim.*LimMember = number_of(v);
        s.pmsm.*PmsmMember = number_of(v);
      },
      [](const S& s) -> SettingValue { return s.on_pmsm ? s.pmsm.*PmsmMember : s.lim.*LimMember; },
      summary};
}

using L = FocParams<double>;
using Q = PmsmFocParams<double>;
using FluxRule = FluxRuleFields<S, &S::lim>;

bool fixed_flux(const Scenario& s, const S& x) {
  return on_lim_family(s, x) && !FluxRule::loss_minimising(x);
}

struct FocPlugin {
  static constexpr const char* kType = "foc";
  static constexpr const char* kLabel = "FOC";
  static constexpr const char* kDescription =
      "field-oriented control with SVPWM: indirect rotor-flux orientation (LIM family, induction) "
      "or rotor orientation from a position sensor (PMSM)";
  using Settings = FocSettings;

  static constexpr ControllerField<S> kFields[] = {
      both_number<&L::carrier_frequency, &Q::carrier_frequency>(
          number_setting("carrier_frequency", "--carrier", 10, 1e6, false, false, "Hz",
                         "FOC PWM carrier (and sampling) frequency"),
          "carrier_frequency"),
      [] {
        ControllerField<S> f = lim_number<&L::rotor_flux_reference>(
            number_setting("rotor_flux_reference", nullptr, 0, 2, true, false, "Wb",
                           "FOC secondary-flux reference (flux_reference_rule = fixed)"),
            "rotor_flux_reference");
        f.setting.condition =
            "on the LIM family and the induction machine, with flux_reference_rule = \"fixed\"";
        f.read = fixed_flux;
        return f;
      }(),
      FluxRule::rule("on the LIM family and the induction machine", on_lim_family),
      FluxRule::minimum(),
      FluxRule::time(),
      lim_number<&L::speed_kp>(number_setting("speed_kp", "--speed-kp", 0, 1e7, false, false,
                                              "N/(m/s)", "FOC speed PI proportional gain"),
                               "speed_kp"),
      lim_number<&L::speed_ki>(number_setting("speed_ki", "--speed-ki", 0, 1e9, false, false, "N/m",
                                              "FOC speed PI integral gain"),
                               "speed_ki"),
      both_number<&L::force_max, &Q::torque_max>(
          number_setting("force_max", nullptr, 0, 1e5, true, false, "N",
                         "FOC force (torque) reference limit"),
          "force_max"),
      lim_number<&L::current_kp>(number_setting("current_kp", nullptr, 0, 1e5, false, false, "V/A",
                                                "FOC d/q current PI proportional gain"),
                                 "current_kp"),
      lim_number<&L::current_ki>(number_setting("current_ki", nullptr, 0, 1e9, false, false,
                                                "V/(A s)", "FOC d/q current PI integral gain"),
                                 "current_ki"),
      both_number<&L::current_max, &Q::current_max>(
          number_setting("current_limit", nullptr, 0, 1000, true, false, "A",
                         "FOC current reference limit |i*|"),
          "current_limit"),
      [] {
        ControllerField<S> f = bool_field<S, &S::lim, &L::decoupling>(
            "decoupling", "FOC speed-voltage decoupling feed-forward", "decoupling");
        f.setting.condition = "on the LIM family and the induction machine";
        f.read = on_lim_family;
        return f;
      }(),
      pmsm_number<&Q::current_bandwidth>(
          number_setting("current_bandwidth", nullptr, 0, 1e6, true, false, "rad/s",
                         "PMSM FOC current-loop bandwidth omega_c"),
          "current_bandwidth"),
      pmsm_number<&Q::speed_bandwidth>(
          number_setting("speed_bandwidth", nullptr, 0, 1e5, true, false, "rad/s",
                         "PMSM FOC speed-loop bandwidth omega_s"),
          "speed_bandwidth"),
      EstimatorFields<S, &S::estimator>::kind(),
      EstimatorFields<S, &S::estimator>::crossover(),
  };
  static constexpr auto kSettings = settings_of(kFields);
  static std::span<const ControllerField<S>> fields() { return kFields; }

  template <class MP>
  static S defaults(const Scenario& s) {
    S settings;
    if constexpr (std::is_same_v<MP, PmsmPlugin>) {
      settings.on_pmsm = true;
      settings.pmsm.model = nominal_parameters<MP>(s);
    } else if constexpr (std::is_same_v<MP, InductionPlugin>) {
      settings.lim = induction_foc_params(nominal_parameters<MP>(s), s.vdc);
    } else if constexpr (!std::is_void_v<MP>) {
      if constexpr (LimStructuredPlugin<MP>)
        settings.lim.model = MP::lim_model(nominal_parameters<MP>(s));
    }
    settings.lim.vdc = settings.pmsm.vdc = s.vdc;  // the controller knows the DC link
    return settings;
  }
  // The loss-minimising rule's ceiling is the drive's flux limit.
  static void finish(S& s, const Scenario& scenario) {
    s.lim.loss_minimising_flux.flux_max = effective_limits(scenario).flux_max;
  }
  static std::string check(const S& s, const Scenario&) {
    if (s.on_pmsm) {
      const Error e = s.pmsm.validate();
      return e == Error::kNone ? std::string() : fmt::format("machine pmsm, FOC: {}", describe(e));
    }
    const Error e = s.lim.validate();
    return e == Error::kNone ? std::string() : fmt::format("FOC: {}", describe(e));
  }
  static void json(const S& s, const Scenario& scenario, nlohmann::json& j) {
    j["model"] = s.on_pmsm ? PmsmPlugin::parameters_json(scenario.machine, s.pmsm.model)
                           : lim_parameters_json(s.lim.model);
    if (!s.on_pmsm) FluxRule::json(s, j);
  }
  static double period(const S& s) {
    return s.on_pmsm ? s.pmsm.carrier_period() : s.lim.carrier_period();
  }

  template <class MP, class CP>
  static constexpr bool kRunsOn =
      (LimStructuredPlugin<MP> ||
       std::is_same_v<MP, PmsmPlugin>)&&std::is_same_v<CP, TwoLevelPlugin>;

  // FOC measures currents and speed (and on the PMSM the rotor angle); on the LIM family the
  // run's secondary-flux estimator runs beside it for the trace.
  template <class MP, class CP>
  static auto make(const Scenario& scenario, const S& s, const typename MP::Parameters&,
                   const typename CP::Model& converter) {
    using M = typename MP::Model;
    using C = typename CP::Model;
    using Result = std::unique_ptr<BasicLoopController<M, C>>;
    if constexpr (std::is_same_v<MP, PmsmPlugin>) {
      FluxObserver<M, C> observer(converter, MP::model(plant_parameters<MP>(scenario)));
      return Result(std::make_unique<ControllerLoop<M, C, PmsmFoc<double>>>(
          PmsmFoc<double>(s.pmsm), std::move(observer), scenario.reference));
    } else {
      FluxObserver<M, C> observer(converter, s.estimator, s.lim.model, s.lim.carrier_period(),
                                  s.lim.vdc, FluxSource::kEstimated);
      return Result(std::make_unique<ControllerLoop<M, C, Foc<double>>>(
          Foc<double>(s.lim), std::move(observer), scenario.reference));
    }
  }
};

}  // namespace

extern constinit const ControllerEntry kFocController =
    controller_entry<FocPlugin>(FocPlugin::kSettings);

}  // namespace enmpc::sim
