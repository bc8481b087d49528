// Controller plug-in: the long-horizon current FCS-MPC with sphere decoding
// (control/fcs_mpc.hpp) on the LIM family and the induction machine, two-level inverter. Its
// outer loop is FOC's (same speed PI, same flux reference), so a comparison with FOC differs in
// the inner current loop only.

#include "enmpc/control/fcs_mpc.hpp"
#include "enmpc/control/induction_tuning.hpp"
#include "estimator_fields.hpp"
#include "flux_rule_fields.hpp"
#include "flux_source_field.hpp"
#include "sim/controller_loop.hpp"
#include "sim/fcs_mpc_loop.hpp"

namespace enmpc::sim {
namespace {

struct FcsMpcSettings {
  FcsMpcParams<double> params;
  EstimatorSettings estimator;
  FluxSource flux_source = FluxSource::kEstimated;
};

using S = FcsMpcSettings;
using P = FcsMpcParams<double>;
using FluxRule = FluxRuleFields<S, &S::params>;

template <auto Member>
constexpr ControllerField<S> number(Setting setting, const char* summary) {
  return number_field<S, &S::params, Member>(setting, summary);
}

bool fixed_flux(const Scenario&, const S& x) {
  return !FluxRule::loss_minimising(x);
}

struct FcsMpcPlugin {
  static constexpr const char* kType = "fcs-mpc";
  static constexpr const char* kLabel = "FCS-MPC";
  static constexpr const char* kDescription =
      "long-horizon current FCS-MPC (Geyer & Quevedo 2014): sum |i* - i|^2 + lambda_u |du|^2 "
      "over N periods, solved exactly by a sphere decoder; FOC's speed loop and flux";
  using Settings = FcsMpcSettings;

  static constexpr ControllerField<S> kFields[] = {
      number<&P::sampling_period>(number_setting("sampling_period", nullptr, 1e-6, 1e-2, false,
                                                 false, "s", "FCS-MPC sampling period Ts"),
                                  "sampling_period"),
      number<&P::horizon>(number_setting("horizon", nullptr, 1, kFcsMpcMaxHorizon, false, true,
                                         "periods", "FCS-MPC prediction horizon N"),
                          "horizon"),
      number<&P::long_steps>(
          number_setting("long_steps", nullptr, 0, kFcsMpcMaxHorizon, false, true, "steps",
                         "FCS-MPC multi-rate horizon: how many of the N steps, the last ones, "
                         "are long_step_periods Ts long"),
          "long_steps"),
      number<&P::long_step_periods>(
          number_setting("long_step_periods", nullptr, 1, 64, false, true, "periods",
                         "FCS-MPC length of a long horizon step in Ts"),
          "long_step_periods"),
      number<&P::switching_weight>(
          number_setting("switching_weight", nullptr, 0, 1e6, true, false, "A^2",
                         "FCS-MPC weight lambda_u of one leg transition against the squared "
                         "current error"),
          "switching_weight"),
      number<&P::prediction_substeps>(
          number_setting("prediction_substeps", nullptr, 1, 16, false, true, "-",
                         "FCS-MPC RK4 steps per period in the prediction"),
          "prediction_substeps"),
      [] {
        ControllerField<S> f = number<&P::rotor_flux_reference>(
            number_setting("rotor_flux_reference", nullptr, 0, 2, true, false, "Wb",
                           "FCS-MPC secondary-flux reference (flux_reference_rule = fixed)"),
            "rotor_flux_reference");
        f.setting.condition = "with flux_reference_rule = \"fixed\"";
        f.read = fixed_flux;
        return f;
      }(),
      FluxRule::rule(),
      FluxRule::minimum(),
      FluxRule::time(),
      number<&P::speed_kp>(number_setting("speed_kp", "--speed-kp", 0, 1e7, false, false, "N/(m/s)",
                                          "FCS-MPC speed PI proportional gain"),
                           "speed_kp"),
      number<&P::speed_ki>(number_setting("speed_ki", "--speed-ki", 0, 1e9, false, false, "N/m",
                                          "FCS-MPC speed PI integral gain"),
                           "speed_ki"),
      number<&P::force_max>(number_setting("force_max", nullptr, 0, 1e5, true, false, "N",
                                           "FCS-MPC force (torque) reference limit"),
                            "force_max"),
      number<&P::current_max>(number_setting("current_limit", nullptr, 0, 1000, true, false, "A",
                                             "FCS-MPC current reference limit |i*|"),
                              "current_limit"),
      number<&P::node_budget>(
          number_setting("node_budget", nullptr, 0, 1e9, false, true, "nodes",
                         "FCS-MPC sphere-decoder nodes per step after the first leaf, 0 = "
                         "unlimited (exact)"),
          "node_budget"),
      number<&P::computation_delay>(
          number_setting("delay", "--delay", 0, 1, false, true, "periods",
                         "FCS-MPC computation delay: 0 (applied at once) or 1 (applied at k+1, "
                         "compensated in the prediction)"),
          "computation_delay_periods"),
      flux_source_field<S, &S::flux_source>("flux_source"),
      EstimatorFields<S, &S::estimator>::kind(),
      EstimatorFields<S, &S::estimator>::crossover(),
  };
  static constexpr auto kSettings = settings_of(kFields);
  static std::span<const ControllerField<S>> fields() { return kFields; }

  template <class MP>
  static S defaults(const Scenario& s) {
    S settings;
    if constexpr (std::is_same_v<MP, InductionPlugin>) {
      // The induction machine's FOC tuning (control/induction_tuning.hpp): its speed loop and
      // flux.
      const FocParams<double> foc = induction_foc_params(nominal_parameters<MP>(s), s.vdc);
      settings.params.model = foc.model;
      settings.params.rotor_flux_reference = foc.rotor_flux_reference;
      settings.params.speed_kp = foc.speed_kp;
      settings.params.speed_ki = foc.speed_ki;
      settings.params.force_max = foc.force_max;
      settings.params.current_max = foc.current_max;
    } else if constexpr (!std::is_void_v<MP>) {
      if constexpr (LimStructuredPlugin<MP>)
        settings.params.model = MP::lim_model(nominal_parameters<MP>(s));
    }
    settings.params.vdc = s.vdc;
    return settings;
  }
  static void finish(S& s, const Scenario& scenario) {
    s.params.loss_minimising_flux.flux_max = effective_limits(scenario).flux_max;
  }
  static std::string check(const S& s, const Scenario&) {
    const Error e = s.params.validate();
    return e == Error::kNone ? std::string() : fmt::format("FCS-MPC: {}", describe(e));
  }
  static void json(const S& s, const Scenario&, nlohmann::json& j) {
    j["model"] = lim_parameters_json(s.params.model);
    FluxRule::json(s, j);
  }
  static double period(const S& s) { return s.params.sampling_period; }

  template <class MP, class CP>
  static constexpr bool kRunsOn = LimStructuredPlugin<MP>&& std::is_same_v<CP, TwoLevelPlugin>;

  template <class MP, class CP>
  static auto make(const Scenario& scenario, const S& s, const typename MP::Parameters&,
                   const typename CP::Model& converter) {
    using M = typename MP::Model;
    using C = typename CP::Model;
    FluxObserver<M, C> observer(converter, s.estimator, s.params.model, s.params.sampling_period,
                                s.params.vdc, s.flux_source);
    return std::unique_ptr<BasicLoopController<M, C>>(
        std::make_unique<ControllerLoop<M, C, FcsMpc<double>>>(
            FcsMpc<double>(s.params), std::move(observer), scenario.reference));
  }
};

class Recorder final : public StepProbe<FcsMpc<double>> {
 public:
  explicit Recorder(std::vector<LimMeasurement<double>>& inputs) : inputs_(inputs) {}
  void before_step(const LimMeasurement<double>& input, const FcsMpc<double>&) override {
    inputs_.push_back(input);
  }

 private:
  std::vector<LimMeasurement<double>>& inputs_;
};

}  // namespace

FcsMpcParams<double> fcs_mpc_params(const Scenario& scenario) {
  return resolve<FcsMpcPlugin>(scenario).params;
}

std::vector<LimMeasurement<double>> record_fcs_mpc_inputs(const Scenario& scenario) {
  using M = LimMachine<double>;
  using C = TwoLevelConverter<double>;
  const S s = resolve<FcsMpcPlugin>(scenario);
  const C converter(TwoLevelPlugin::parameters(scenario));
  std::vector<LimMeasurement<double>> inputs;
  Recorder recorder(inputs);
  auto controller = std::make_unique<ControllerLoop<M, C, FcsMpc<double>>>(
      FcsMpc<double>(s.params),
      FluxObserver<M, C>(converter, s.estimator, s.params.model, s.params.sampling_period,
                         s.params.vdc, s.flux_source),
      scenario.reference);
  controller->set_probe(&recorder);
  ClosedLoop<M, C> loop(LimPlugin::model(plant_parameters<LimPlugin>(scenario)),
                        TwoLevelPlugin::model(TwoLevelPlugin::parameters(scenario)),
                        std::move(controller), scenario);
  const long steps = step_count(scenario);
  inputs.reserve(static_cast<std::size_t>(steps));
  for (long k = 0; k < steps; ++k)
    if (loop.step().failed) break;
  return inputs;
}

extern constinit const ControllerEntry kFcsMpcController =
    controller_entry<FcsMpcPlugin>(FcsMpcPlugin::kSettings);

}  // namespace enmpc::sim
