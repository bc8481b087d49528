// Controller plug-in: the paper's ENMPC (objective 13, Algorithm 1; include/enmpc/control/
// enmpc.hpp), Enmpc<Machine, Converter> in the loop adapter of controller_loop.hpp. On a
// machine whose state is the LIM's with the two-level inverter it predicts with the plain LIM
// on the fast search, with the flux estimator of eq (15); on the LIM with another converter
// and on the PMSM the generic exact search, with the neutral-point term where the converter has
// one.

#include <optional>

#include "enmpc/control/induction_tuning.hpp"
#include "flux_rule_fields.hpp"
#include "flux_source_field.hpp"
#include "sim/enmpc_loop.hpp"

namespace enmpc::sim {
namespace {

using S = EnmpcSettings;
using P = EnmpcParams<double>;
using Paper = PaperObjective<double>;
using Tradeoff = TradeoffObjective<double>;
constexpr double kBig = 1e12;
constexpr const char* kFormulations[] = {"paper", "tradeoff"};
constexpr Named<LoadKnowledge> kLoadKnowledge[] = {{"none", LoadKnowledge::kNone},
                                                   {"measured", LoadKnowledge::kMeasured}};
constexpr const char* kPrecisions[] = {"double", "float"};
using FluxRule = FluxRuleFields<S, &S::params>;

template <auto Member>
constexpr ControllerField<S> number(Setting setting, const char* summary) {
  return number_field<S, &S::params, Member>(setting, summary);
}

bool paper(const Scenario&, const S& s) {
  return !s.params.tradeoff();
}
bool tradeoff(const Scenario&, const S& s) {
  return s.params.tradeoff();
}
// A key of one objective's settings (Member of PaperObjective or TradeoffObjective): read
// with that objective only, refused with the other.
template <class Objective>
Objective* objective_of(P& p) {
  return std::get_if<Objective>(&p.objective);
}
template <class Objective>
const Objective* objective_of(const P& p) {
  return std::get_if<Objective>(&p.objective);
}
template <class Objective, double Objective::*Member>
constexpr ControllerField<S> objective_number(Setting setting, const char* summary) {
  constexpr bool kPaper = std::is_same_v<Objective, Paper>;
  setting.condition = kPaper ? "with formulation = \"paper\"" : "with formulation = \"tradeoff\"";
  return {setting,
          [](S& s, const SettingValue& v) {
            if (Objective* o = objective_of<Objective>(s.params)) o->*Member = number_of(v);
          },
          [](const S& s) -> SettingValue {
            const Objective* o = objective_of<Objective>(s.params);
            return o ? o->*Member : Objective{}.*Member;
          },
          summary, kPaper ? paper : tradeoff};
}

// Whether the run's pair runs the fast search (LIM family on two levels).
bool fast_search(const Scenario& s) {
  return with_pair(
      s,
      [&]<class MP, class CP>() {
        return LimStructuredPlugin<MP> && std::is_same_v<CP, TwoLevelPlugin>;
      },
      [] { return false; });
}
bool has_neutral_point(const Scenario& s) {
  return ConverterPlugins::with_type(
      s.converter.type, [&]<class CP>() { return HasNeutralPoint<typename CP::Model>; },
      [] { return false; });
}

struct EnmpcPlugin {
  static constexpr const char* kType = "enmpc";
  static constexpr const char* kLabel = "ENMPC";
  static constexpr const char* kDescription =
      "the paper's enumerative nonlinear MPC (objective 13, Algorithm 1), or its trade-off "
      "formulation";
  using Settings = EnmpcSettings;

  // Applied in this order: the formulation, Nu and Ts set the default schedule the others
  // keep; a given schedule is applied last.
  static constexpr ControllerField<S> kFields[] = {
      {choice_setting("formulation", "--formulation", kFormulations,
                      "ENMPC objective: paper (objective 13 as printed, with Pi E-hat^2; the "
                      "default) or tradeoff (Q e^2 + terminal flux cost + estimated load, "
                      "studies/tradeoff)"),
       [](S& s, const SettingValue& v) {
         // A new objective starts from its defaults; the same one keeps the machine's tuning.
         const bool tradeoff = choice_of(v) == "tradeoff";
         if (tradeoff && !s.params.tradeoff()) s.params.objective = Tradeoff{};
         if (!tradeoff && s.params.tradeoff()) s.params.objective = Paper{};
         set_default_schedule(s.params);
       },
       [](const S& s) -> SettingValue {
         return std::string(s.params.tradeoff() ? "tradeoff" : "paper");
       },
       "formulation"},
      {number_setting("nu", "--nu", 1, kMaxControlHorizon, false, true, "-",
                      "ENMPC control horizon Nu; default schedule Ts,Ts,4Ts,4Ts for Nu <= 2, Nu "
                      "x Ts then 4Ts,4Ts for Nu > 2 (tradeoff: then 8Ts, coarse steps scaled by "
                      "100 us / Ts)"),
       [](S& s, const SettingValue& v) {
         s.params.control_horizon = static_cast<int>(number_of(v));
         set_default_schedule(s.params);
       },
       [](const S& s) -> SettingValue { return static_cast<double>(s.params.control_horizon); },
       "Nu"},
      {number_setting("Ts", "--ts", 1e-6, 1e-2, false, false, "s",
                      "ENMPC sampling period Ts; the schedule is counted in periods: the paper "
                      "objective's default stays Ts,Ts,4Ts,4Ts, the tradeoff default keeps its "
                      "coarse steps' time (round(4 and 8 x 100 us / Ts)), a given schedule is not "
                      "rescaled (docs/controller.md)"),
       [](S& s, const SettingValue& v) {
         // A default schedule follows Ts (tradeoff); a given one is applied after every key.
         const bool follows = has_default_schedule(s.params);
         s.params.Ts = number_of(v);
         if (follows) set_default_schedule(s.params);
       },
       [](const S& s) -> SettingValue { return s.params.Ts; }, "Ts"},
      number<&P::Q>(number_setting("Q", "--q", 0, kBig, false, false, "1/(m/s)^2",
                                   "ENMPC speed-error weight Q of objective (13)"),
                    "Q"),
      objective_number<Paper, &Paper::Pi>(
          number_setting("Pi", "--pi", 0, kBig, false, false, "-",
                         "ENMPC integrated-error weight Pi of objective (13)"),
          "Pi"),
      objective_number<Paper, &Paper::K>(number_setting("K", "--k", 0, 1e9, false, false, "1/(m/s)",
                                                        "ENMPC integral gain K of eq (14)"),
                                         "K"),
      {[] {
         Setting s = number_setting(
             "pj", "--pj", 0, kBig, false, false, "-",
             "ENMPC switching weight P_j of objective (13), every j (a file may give a list "
             "P_0..P_{Nu-1}, the last repeated)");
         s.kind = SettingKind::kNumberList;
         s.max_entries = kMaxControlHorizon;
         return s;
       }(),
       [](S& s, const SettingValue& v) {
         if (const auto* list = std::get_if<std::vector<double>>(&v)) {
           for (std::size_t j = 0; j < s.params.P.size(); ++j)
             s.params.P[j] = (*list)[j < list->size() ? j : list->size() - 1];
         } else {
           s.params.P.fill(number_of(v));
         }
       },
       [](const S& s) -> SettingValue { return s.params.P[0]; }},
      objective_number<Paper, &Paper::integral_limit>(
          number_setting("integral_limit", nullptr, 0, kBig, true, false, "-",
                         "ENMPC |E| at which eq (14) stops integrating"),
          "integral_limit"),
      {number_setting("node_budget", nullptr, 0, 1e9, false, true, "nodes",
                      "ENMPC anytime mode: prediction steps allowed per control step, 0 = "
                      "unlimited (exact)"),
       [](S& s, const SettingValue& v) {
         const double x = number_of(v);
         s.params.node_budget =
             x > 0 ? std::optional<std::uint32_t>(static_cast<std::uint32_t>(x)) : std::nullopt;
       },
       [](const S& s) -> SettingValue {
         return s.params.node_budget ? static_cast<double>(*s.params.node_budget) : 0.0;
       }},
      number<&P::computation_delay>(
          number_setting("delay", "--delay", 0, 1, false, true, "periods",
                         "ENMPC computation delay: 0 (applied at once) or 1 (applied at k+1)"),
          "computation_delay_periods"),
      number<&P::current_weight>(
          number_setting("current_weight", nullptr, 0, kBig, false, false, "1/A^2",
                         "ENMPC copper-loss weight Q_i on |i_s|^2 at every predicted instant, "
                         "both objectives and every machine (0 = off; docs/controller.md)"),
          "current_weight"),
      {[] {
         Setting s = number_setting(
             "neutral_point_weight", nullptr, 0, 1e12, false, false, "1/V^2",
             "ENMPC's neutral-point balancing weight Q_np (cost Q_np v_np^2 per step); default "
             "100");
         s.condition = "on a converter with a neutral point (npc3)";
         return s;
       }(),
       [](S& s, const SettingValue& v) { s.params.neutral_point_weight = number_of(v); },
       [](const S& s) -> SettingValue { return s.params.neutral_point_weight; },
       "neutral_point_weight", [](const Scenario& s, const S&) { return has_neutral_point(s); }},
      // Before flux_weight: choosing the loss-minimising rule sets Q_lambda to the rule's
      // default, kLossMinimisingFluxWeight, for both objectives; a given flux_weight overrides it.
      [] {
        ControllerField<S> f = FluxRule::rule();
        f.apply = [](S& s, const SettingValue& v) {
          FluxRule::rule().apply(s, v);
          if (Tradeoff* o = objective_of<Tradeoff>(s.params); o && s.params.loss_minimising())
            o->flux_weight = kLossMinimisingFluxWeight;
        };
        return f;
      }(),
      // Q_lambda: the trade-off formulation's, or objective (13)'s with the loss-minimising rule.
      {[] {
         Setting s = number_setting(
             "flux_weight", nullptr, 0, kBig, false, false, "1/Wb^2",
             "ENMPC terminal flux-magnitude weight Q_lambda: the trade-off formulation's, or "
             "objective (13)'s with flux_reference_rule = loss-minimising (default 1e6; 1e8 with "
             "loss-minimising)");
         s.condition =
             "with formulation = \"tradeoff\" or flux_reference_rule = \"loss-minimising\"";
         return s;
       }(),
       [](S& s, const SettingValue& v) {
         if (Tradeoff* o = objective_of<Tradeoff>(s.params)) o->flux_weight = number_of(v);
         if (Paper* o = objective_of<Paper>(s.params)) o->flux_weight = number_of(v);
       },
       [](const S& s) -> SettingValue {
         if (const Tradeoff* o = objective_of<Tradeoff>(s.params)) return o->flux_weight;
         const Paper* o = objective_of<Paper>(s.params);
         return o && s.params.loss_minimising() ? o->flux_weight : Tradeoff{}.flux_weight;
       },
       "flux_weight",
       [](const Scenario&, const S& s) {
         return s.params.tradeoff() || s.params.loss_minimising();
       }},
      [] {
        ControllerField<S> f = objective_number<Tradeoff, &Tradeoff::flux_reference>(
            number_setting("flux_reference", nullptr, 0, 10, false, false, "Wb",
                           "ENMPC trade-off formulation: secondary-flux magnitude lambda* to hold "
                           "(flux_reference_rule = fixed)"),
            "flux_reference");
        f.setting.condition = "with formulation = \"tradeoff\" and flux_reference_rule = \"fixed\"";
        f.read = [](const Scenario&, const S& s) {
          return s.params.tradeoff() && !s.params.loss_minimising();
        };
        return f;
      }(),
      FluxRule::minimum(),
      FluxRule::time(),
      objective_number<Tradeoff, &Tradeoff::offset_time>(
          number_setting("offset_time", nullptr, 0, 100, false, false, "s",
                         "ENMPC trade-off formulation: time constant of the offset-removing "
                         "reference shift, 0 = off"),
          "offset_time"),
      objective_number<Tradeoff, &Tradeoff::load_observer_time>(
          number_setting("load_observer_time", nullptr, 0, 10, true, false, "s",
                         "ENMPC trade-off formulation: time constant of the load-force observer"),
          "load_observer_time"),
      {number_setting("flux_max", nullptr, 0, 10, true, false, "Wb",
                      "This run's secondary-flux limit (overrides limits.flux_max)"),
       [](S&, const SettingValue&) {},  // read by effective_limits()
       [](const S& s) -> SettingValue { return s.params.flux_max; }},
      {number_setting("current_max", nullptr, 0, 1000, true, false, "A",
                      "This run's primary-current limit (overrides limits.current_max)"),
       [](S&, const SettingValue&) {},
       [](const S& s) -> SettingValue { return s.params.current_max; }},
      enum_field<S, &S::params, &P::load_knowledge, kLoadKnowledge>(
          "load_knowledge", "--load-knowledge",
          "What the ENMPC predictor knows of F_L: none (predicts F_L = 0) or measured",
          "load_knowledge"),
      bool_field<S, &S::params, &P::reference_preview>(
          "preview", "Preview the known reference w(k+j) (false holds w(k))", "reference_preview"),
      flux_source_field<S, &S::flux_source>("flux_source"),
      EstimatorFields<S, &S::estimator>::kind(),
      EstimatorFields<S, &S::estimator>::crossover(),
      {[] {
         Setting s = choice_setting(
             "precision", "--precision", kPrecisions,
             "Arithmetic of ENMPC and its flux estimator: double, or float as on a "
             "single-precision microcontroller (docs/EMBEDDED.md); the plant stays double");
         s.condition = "with the fast search (the LIM family and induction on 2l)";
         return s;
       }(),
       [](S& s, const SettingValue& v) {
         s.precision =
             choice_of(v) == "float" ? ControllerPrecision::kFloat : ControllerPrecision::kDouble;
       },
       [](const S& s) -> SettingValue {
         return std::string(s.precision == ControllerPrecision::kFloat ? "float" : "double");
       },
       nullptr, [](const Scenario& s, const S&) { return fast_search(s); }},
      {[] {
         Setting s = number_setting(
             "schedule", "--schedule", 1, kMaxStepMultiple, false, true, "Ts",
             "ENMPC prediction step lengths in Ts (e.g. 1,1,4,4): at least Nu and at most 16 "
             "steps, not rescaled by Ts; default: the one for Nu, the formulation and Ts");
         s.kind = SettingKind::kNumberList;
         s.max_entries = kMaxPredictionSteps;
         return s;
       }(),
       [](S& s, const SettingValue& v) {
         s.params.step_multiples = {};
         std::vector<double> steps;
         if (const auto* list = std::get_if<std::vector<double>>(&v)) {
           steps = *list;
         } else {
           steps = {number_of(v)};
         }
         for (std::size_t j = 0; j < steps.size() && j < s.params.step_multiples.size(); ++j)
           s.params.step_multiples[j] = static_cast<std::uint8_t>(steps[j]);
         s.params.prediction_steps = static_cast<int>(steps.size());
       },
       [](const S& s) -> SettingValue {
         std::vector<double> steps;
         for (int j = 0; j < s.params.prediction_steps; ++j)
           steps.push_back(s.params.step_multiples[j]);
         return steps;
       }},
  };
  static constexpr auto kSettings = settings_of(kFields);
  static std::span<const ControllerField<S>> fields() { return kFields; }

  template <class MP>
  static S defaults(const Scenario& s) {
    S settings;
    settings.params.neutral_point_weight = 100;  // [1/V^2], on a converter with a neutral point
    if constexpr (std::is_same_v<MP, InductionPlugin>) {
      settings.params = induction_enmpc_params<double>();
      settings.params.neutral_point_weight = 100;
    } else if constexpr (std::is_same_v<MP, PmsmPlugin>) {
      // scenarios/machines/pmsm.toml's tuning: three unit prediction steps (docs/machines.md
      // says why), Q = 1e3 /(rad/s)^2, Pi = 0.5, K = 1.5, Q_i = 1e-4 /A^2.
      settings.params.prediction_steps = 3;
      settings.params.step_multiples = {1, 1, 1};
      settings.params.Q = 1e3;
      settings.params.objective = Paper{0.5, 1.5, Paper{}.integral_limit};
      settings.params.current_weight = 1e-4;
    }
    if constexpr (LimStructuredPlugin<MP>)
      settings.model = MP::lim_model(nominal_parameters<MP>(s));
    return settings;
  }
  // The controller knows the DC link and the drive's limits.
  static void finish(S& settings, const Scenario& s) {
    settings.vdc = s.vdc;
    const DriveLimits limits = effective_limits(s);
    settings.params.flux_max = limits.flux_max;
    settings.params.current_max = limits.current_max;
    settings.params.loss_minimising_flux.flux_max = limits.flux_max;  // the rule's ceiling
  }
  static std::string check(const S& s, const Scenario& scenario) {
    if (s.params.prediction_steps < s.params.control_horizon)
      return fmt::format("controller.schedule must list {}..{} step lengths of 1..{} Ts",
                         s.params.control_horizon, kMaxPredictionSteps, kMaxStepMultiple);
    if (const Error e = s.params.validate(); e != Error::kNone)
      return fmt::format("controller: {}", describe(e));
    if (!fast_search(scenario) && s.params.loss_minimising())
      return fmt::format(
          "{} {}: controller.flux_reference_rule = \"loss-minimising\" needs ENMPC's fast search "
          "(the LIM family and induction on 2l){}",
          scenario.machine.type == "lim" ? "converter" : "machine",
          scenario.machine.type == "lim" ? scenario.converter.type : scenario.machine.type,
          scenario.machine.type == "pmsm" ? ": the PMSM's flux is its magnet's, not a reference"
                                          : "");
    if (!fast_search(scenario) && s.params.tradeoff())
      return fmt::format(
          "{} {}: ENMPC's generic search has objective (13) only: give controller.formulation = "
          "\"paper\"",
          scenario.machine.type == "lim" ? "converter" : "machine",
          scenario.machine.type == "lim" ? scenario.converter.type : scenario.machine.type);
    return {};
  }
  static void json(const S& s, const Scenario& scenario, nlohmann::json& j) {
    const P& p = s.params;
    nlohmann::json steps = nlohmann::json::array();
    for (int i = 0; i < p.prediction_steps; ++i) steps.push_back(p.step_multiples[i]);
    nlohmann::json weights = nlohmann::json::array();
    for (int i = 0; i < p.control_horizon; ++i) weights.push_back(p.P[i]);
    j["prediction_step_periods"] = steps;
    j["prediction_interval_periods"] = p.horizon_periods();
    j["P"] = weights;
    j["node_budget"] = p.node_budget ? static_cast<double>(*p.node_budget) : 0.0;
    j["model"] = MachinePlugins::with_type(
        scenario.machine.type,
        [&]<class MP>() -> nlohmann::json {
          if constexpr (LimStructuredPlugin<MP>) {
            return lim_parameters_json(s.model);
          } else {
            return MP::parameters_json(scenario.machine, nominal_parameters<MP>(scenario));
          }
        },
        [] { return nlohmann::json(); });
    // Written for float runs only, so a double run's summary has no precision key.
    if (s.precision == ControllerPrecision::kFloat) j["precision"] = "float";
    FluxRule::json(s, j);
  }
  static double period(const S& s) { return s.params.Ts; }

  // The fast search on the LIM family on two levels; the generic search on the machines it is
  // tuned for (the LIM and the PMSM) on any converter. (On the end effects or the induction
  // machine with the NPC it would predict with their plain-LIM model under settings tuned for
  // the two-level inverter, and does not start the machine: refused rather than misleading.)
  template <class MP, class CP>
  static constexpr bool kRunsOn = (LimStructuredPlugin<MP> && std::is_same_v<CP, TwoLevelPlugin>) ||
                                  std::is_same_v<MP, LimPlugin> || std::is_same_v<MP, PmsmPlugin>;

  template <class MP, class CP>
  static auto make(const Scenario& scenario, const S& s, const typename MP::Parameters& nominal,
                   const typename CP::Model& converter) {
    using M = typename MP::Model;
    using C = typename CP::Model;
    using Result = std::unique_ptr<BasicLoopController<M, C>>;
    if constexpr (LimStructuredPlugin<MP> && std::is_same_v<CP, TwoLevelPlugin>) {
      const auto loop = [&]<typename Scalar>() {
        FluxObserver<M, C, Scalar> observer(converter, s.estimator, s.model, s.params.Ts, s.vdc,
                                            s.flux_source);
        return Result(std::make_unique<ControllerLoop<M, C, LimEnmpc<Scalar>>>(
            make_lim_enmpc<Scalar>(s), std::move(observer), scenario.reference, s.params.Ts));
      };
      if (s.precision == ControllerPrecision::kFloat) return loop.template operator()<float>();
      return loop.template operator()<double>();
    } else {
      // The generic search; it predicts with the plain LIM the controllers know (the LIM), or
      // with the machine itself (the PMSM).
      using Model = std::conditional_t<LimStructuredPlugin<MP>, LimMachine<double>, M>;
      EnmpcParams<double> params = s.params;
      if constexpr (!HasNeutralPoint<C>) params.neutral_point_weight = 0;
      Enmpc<Model, C> controller;
      if constexpr (LimStructuredPlugin<MP>) {
        controller.configure(params, Model(s.model), converter);
        FluxObserver<M, C> observer(converter, s.estimator, s.model, s.params.Ts, s.vdc,
                                    s.flux_source);
        return Result(std::make_unique<ControllerLoop<M, C, Enmpc<Model, C>>>(
            std::move(controller), std::move(observer), scenario.reference));
      } else {
        controller.configure(params, MP::model(nominal), converter);
        FluxObserver<M, C> observer(converter, MP::model(plant_parameters<MP>(scenario)));
        return Result(std::make_unique<ControllerLoop<M, C, Enmpc<Model, C>>>(
            std::move(controller), std::move(observer), scenario.reference));
      }
    }
  }
};

}  // namespace

EnmpcSettings enmpc_settings(const Scenario& scenario) {
  return resolve<EnmpcPlugin>(scenario);
}

LimClosedLoop make_lim_enmpc_loop(const Scenario& scenario, EnmpcInputProbe* probe) {
  const EnmpcSettings s = enmpc_settings(scenario);
  const TwoLevelConverter<double> converter(TwoLevelPlugin::parameters(scenario));
  auto controller = std::make_unique<EnmpcLoop>(
      make_lim_enmpc<double>(s),
      FluxObserver<LimMachine<double>, TwoLevelConverter<double>>(
          converter, s.estimator, s.model, s.params.Ts, s.vdc, s.flux_source),
      scenario.reference, s.params.Ts);
  controller->set_probe(probe);
  return LimClosedLoop(LimPlugin::model(plant_parameters<LimPlugin>(scenario)),
                       TwoLevelPlugin::model(TwoLevelPlugin::parameters(scenario)),
                       std::move(controller), scenario);
}

extern constinit const ControllerEntry kEnmpcController =
    controller_entry<EnmpcPlugin>(EnmpcPlugin::kSettings);

}  // namespace enmpc::sim
