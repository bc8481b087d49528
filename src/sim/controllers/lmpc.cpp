// Controller plug-in: the linearised continuous-set MPC with SVPWM, the paper's "MPC of [10]"
// (docs/lmpc.md; its QP in include/enmpc/control/lmpc_*.hpp, its solvers in src/sim/lmpc_*), on
// the LIM and the two-level inverter.

#include "flux_source_field.hpp"
#include "sim/lmpc_loop.hpp"

namespace enmpc::sim {
namespace {

using S = LmpcSettings;
using P = LmpcParams<double>;
constexpr Named<LmpcSolver> kSolvers[] = {{"ipopt", LmpcSolver::kIpopt},
                                          {"active-set", LmpcSolver::kActiveSet}};
constexpr Named<LmpcDiscretisation> kDiscretisations[] = {
    {"zoh", LmpcDiscretisation::kZeroOrderHold}, {"euler", LmpcDiscretisation::kEuler}};
constexpr Named<LmpcLoadKnowledge> kLoadKnowledge[] = {{"none", LmpcLoadKnowledge::kNone},
                                                       {"measured", LmpcLoadKnowledge::kMeasured}};
constexpr double kBig = 1e12;

template <auto Member>
constexpr ControllerField<S> number(Setting setting, const char* summary) {
  return number_field<S, &S::params, Member>(setting, summary);
}

struct LmpcPlugin {
  static constexpr const char* kType = "lmpc";
  static constexpr const char* kLabel = "LMPC";
  static constexpr const char* kDescription =
      "the linearised continuous-set MPC of [10] with SVPWM (docs/lmpc.md)";
  using Settings = LmpcSettings;

  static constexpr ControllerField<S> kFields[] = {
      number<&P::carrier_frequency>(
          number_setting("carrier_frequency", "--carrier", 100, 1e5, false, false, "Hz",
                         "LMPC PWM carrier (and sampling) frequency"),
          "carrier_frequency"),
      number<&P::prediction_steps>(number_setting("n", nullptr, 1, kLmpcMaxPredictionSteps,
                                                  false, true, "periods",
                                                  "LMPC prediction horizon N (>= Nu)"),
                                   "N"),
      number<&P::control_horizon>(
          number_setting("nu", "--nu", 1, kLmpcMaxControlHorizon, false, true, "moves",
                         "LMPC control horizon Nu (voltage moves, held after the last)"),
          "Nu"),
      number<&P::Q>(number_setting("Q", "--q", 0, kBig, false, false, "1/(m/s)^2",
                                   "LMPC speed-error weight Q"),
                    "Q"),
      number<&P::Pi>(number_setting("Pi", "--pi", 0, kBig, false, false, "-",
                                    "LMPC integrated-error weight Pi"),
                     "Pi"),
      number<&P::K>(number_setting("K", "--k", 0, 1e9, false, false, "1/(m/s)",
                                   "LMPC integral gain K per period (eq 14)"),
                    "K"),
      number<&P::integral_limit>(number_setting("integral_limit", nullptr, 0, kBig, true, false,
                                                "-", "LMPC |E| at which eq (14) stops integrating"),
                                 "integral_limit"),
      number<&P::flux_reference>(number_setting("flux_reference", nullptr, 0, 2, true, false, "Wb",
                                                "LMPC secondary-flux magnitude reference"),
                                 "flux_reference"),
      number<&P::flux_weight>(number_setting("flux_weight", nullptr, 0, kBig, false, false,
                                             "1/Wb^2", "LMPC weight on the flux-magnitude error"),
                              "flux_weight"),
      number<&P::R>(number_setting("R", nullptr, 0, kBig, true, false, "1/V^2",
                                   "LMPC voltage-increment weight R (> 0)"),
                    "R"),
      number<&P::polygon_sides>(
          number_setting("polygon_sides", nullptr, kLmpcMinPolygonSides, kLmpcMaxPolygonSides,
                         false, true, "-",
                         "LMPC sides of the polygons inscribed in the flux and current circles"),
          "polygon_sides"),
      number<&P::slack_linear>(
          number_setting("slack_linear", nullptr, 0, kBig, false, false, "-",
                         "LMPC linear weight on each limit slack (fraction of the limit)"),
          "slack_linear"),
      number<&P::slack_quadratic>(number_setting("slack_quadratic", nullptr, 0, kBig, true, false,
                                                 "-",
                                                 "LMPC quadratic weight on each limit slack (> 0)"),
                                  "slack_quadratic"),
      number<&P::max_iterations>(
          number_setting("max_iterations", nullptr, 1, 100000, false, true, "-",
                         "LMPC solver iteration limit; beyond it the fallback voltage applies"),
          "max_iterations"),
      number<&P::tolerance>(number_setting("tolerance", nullptr, 0, 1e-3, true, false, "-",
                                           "LMPC solver convergence tolerance (Ipopt tol)"),
                            "tolerance"),
      enum_field<S, &S::params, &P::solver, kSolvers>(
          "solver", nullptr,
          "LMPC QP solver: ipopt (interior point) or active-set (tailored dense Goldfarb-Idnani)",
          "solver"),
      enum_field<S, &S::params, &P::discretisation, kDiscretisations>(
          "discretisation", nullptr,
          "LMPC discretisation of the linearised model: zoh (matrix exponential) or euler",
          "discretisation"),
      bool_field<S, &S::params, &P::warm_start>(
          "warm_start", "LMPC: start the solver from the previous solution, shifted", "warm_start"),
      bool_field<S, &S::params, &P::reference_preview>(
          "preview", "LMPC: preview the known reference w(k+j) (false holds w(k))",
          "reference_preview"),
      enum_field<S, &S::params, &P::load_knowledge, kLoadKnowledge>(
          "load_knowledge", "--load-knowledge",
          "What the LMPC predictor knows of F_L: none (predicts F_L = 0) or measured",
          "load_knowledge"),
      flux_source_field<S, &S::flux_source>(nullptr),
      EstimatorFields<S, &S::estimator>::kind(),
      EstimatorFields<S, &S::estimator>::crossover(),
  };
  static constexpr auto kSettings = settings_of(kFields);
  static std::span<const ControllerField<S>> fields() { return kFields; }

  template <class MP>
  static S defaults(const Scenario& s) {
    S settings;
    if constexpr (!std::is_void_v<MP>) {
      if constexpr (LimStructuredPlugin<MP>)
        settings.params.model = MP::lim_model(nominal_parameters<MP>(s));
    }
    return settings;
  }
  // The controller knows the DC link and the drive's limits.
  static void finish(S& settings, const Scenario& s) {
    settings.params.vdc = s.vdc;
    const DriveLimits limits = effective_limits(s);
    settings.params.flux_max = limits.flux_max;
    settings.params.current_max = limits.current_max;
  }
  static std::string check(const S& s, const Scenario&) {
    const Error e = s.params.validate();
    return e == Error::kNone ? std::string() : fmt::format("controller: {}", describe(e));
  }
  static void json(const S& s, const Scenario&, nlohmann::json& j) {
    const LimParameters<double>& m = s.params.model;
    j["model"] = {{"Rs", m.Rs}, {"Rr", m.Rr}, {"Ls", m.Ls}, {"Lr", m.Lr}, {"Lm", m.Lm},
                  {"h", m.h},   {"M", m.M},   {"D", m.D},   {"np", m.np}};
  }
  static double period(const S& s) { return s.params.period(); }

  template <class MP, class CP>
  static constexpr bool kRunsOn =
      std::is_same_v<MP, LimPlugin> && std::is_same_v<CP, TwoLevelPlugin>;

  template <class MP, class CP>
  static auto make(const Scenario& scenario, const S& s, const typename MP::Parameters&,
                   const typename CP::Model&) {
    return std::unique_ptr<LoopController>(std::make_unique<LmpcLoop>(s, scenario.reference));
  }
};

}  // namespace

// The resolved settings of a run's LMPC (tests and `enmpc bench` build its QPs from them).
LmpcSettings lmpc_settings(const Scenario& scenario) {
  return resolve<LmpcPlugin>(scenario);
}

extern constinit const ControllerEntry kLmpcController =
    controller_entry<LmpcPlugin>(LmpcPlugin::kSettings);

}  // namespace enmpc::sim
