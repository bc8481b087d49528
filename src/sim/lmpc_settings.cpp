#include "lmpc_settings.hpp"

namespace enmpc::sim {
namespace {

using S = Scenario;
constexpr double kBig = 1e12;
constexpr SettingScope kL = SettingScope::kLmpc;

const NumberSetting kNumbers[] = {
    {"controller.carrier_frequency", "--lmpc-carrier", kL, 100, 1e5, false, false, "Hz",
     "LMPC PWM carrier (and sampling) frequency",
     [](S& s, double x) { s.lmpc.carrier_frequency = x; },
     [](const S& s) { return s.lmpc.carrier_frequency; }},
    {"controller.n", "--lmpc-n", kL, 1, kLmpcMaxPredictionSteps, false, true, "periods",
     "LMPC prediction horizon N (>= Nu)",
     [](S& s, double x) { s.lmpc.prediction_steps = static_cast<int>(x); },
     [](const S& s) { return static_cast<double>(s.lmpc.prediction_steps); }},
    {"controller.nu", "--lmpc-nu", kL, 1, kLmpcMaxControlHorizon, false, true, "moves",
     "LMPC control horizon Nu (voltage moves, held after the last)",
     [](S& s, double x) { s.lmpc.control_horizon = static_cast<int>(x); },
     [](const S& s) { return static_cast<double>(s.lmpc.control_horizon); }},
    {"controller.Q", nullptr, kL, 0, kBig, false, false, "1/(m/s)^2", "LMPC speed-error weight Q",
     [](S& s, double x) { s.lmpc.Q = x; }, [](const S& s) { return s.lmpc.Q; }},
    {"controller.Pi", nullptr, kL, 0, kBig, false, false, "-", "LMPC integrated-error weight Pi",
     [](S& s, double x) { s.lmpc.Pi = x; }, [](const S& s) { return s.lmpc.Pi; }},
    {"controller.K", nullptr, kL, 0, 1e9, false, false, "1/(m/s)",
     "LMPC integral gain K per period (eq 14)", [](S& s, double x) { s.lmpc.K = x; },
     [](const S& s) { return s.lmpc.K; }},
    {"controller.integral_limit", nullptr, kL, 0, kBig, true, false, "-",
     "LMPC |E| at which eq (14) stops integrating",
     [](S& s, double x) { s.lmpc.integral_limit = x; },
     [](const S& s) { return s.lmpc.integral_limit; }},
    {"controller.flux_reference", nullptr, kL, 0, 2, true, false, "Wb",
     "LMPC secondary-flux magnitude reference", [](S& s, double x) { s.lmpc.flux_reference = x; },
     [](const S& s) { return s.lmpc.flux_reference; }},
    {"controller.flux_weight", nullptr, kL, 0, kBig, false, false, "1/Wb^2",
     "LMPC weight on the flux-magnitude error", [](S& s, double x) { s.lmpc.flux_weight = x; },
     [](const S& s) { return s.lmpc.flux_weight; }},
    {"controller.R", nullptr, kL, 0, kBig, true, false, "1/V^2",
     "LMPC voltage-increment weight R (> 0)", [](S& s, double x) { s.lmpc.R = x; },
     [](const S& s) { return s.lmpc.R; }},
    {"controller.polygon_sides", nullptr, kL, kLmpcMinPolygonSides, kLmpcMaxPolygonSides, false,
     true, "-", "LMPC sides of the polygons inscribed in the flux and current circles",
     [](S& s, double x) { s.lmpc.polygon_sides = static_cast<int>(x); },
     [](const S& s) { return static_cast<double>(s.lmpc.polygon_sides); }},
    {"controller.slack_linear", nullptr, kL, 0, kBig, false, false, "-",
     "LMPC linear weight on each limit slack (fraction of the limit)",
     [](S& s, double x) { s.lmpc.slack_linear = x; },
     [](const S& s) { return s.lmpc.slack_linear; }},
    {"controller.slack_quadratic", nullptr, kL, 0, kBig, true, false, "-",
     "LMPC quadratic weight on each limit slack (> 0)",
     [](S& s, double x) { s.lmpc.slack_quadratic = x; },
     [](const S& s) { return s.lmpc.slack_quadratic; }},
    {"controller.max_iterations", "--lmpc-max-iterations", kL, 1, 100000, false, true, "-",
     "LMPC solver iteration limit; beyond it the fallback voltage applies",
     [](S& s, double x) { s.lmpc.max_iterations = static_cast<int>(x); },
     [](const S& s) { return static_cast<double>(s.lmpc.max_iterations); }},
    {"controller.tolerance", nullptr, kL, 0, 1e-3, true, false, "-",
     "LMPC solver convergence tolerance (Ipopt tol)", [](S& s, double x) { s.lmpc.tolerance = x; },
     [](const S& s) { return s.lmpc.tolerance; }},
};

std::string yes_no(bool b) {
  return b ? "true" : "false";
}

const ChoiceSetting kChoices[] = {
    {"controller.solver",
     "--lmpc-solver",
     kL,
     {"ipopt", "active-set"},
     "LMPC QP solver: ipopt (interior point) or active-set (tailored dense Goldfarb-Idnani)",
     [](S& s, const std::string& x) {
       s.lmpc.solver = x == "active-set" ? LmpcSolver::kActiveSet : LmpcSolver::kIpopt;
     },
     [](const S& s) -> std::string {
       return s.lmpc.solver == LmpcSolver::kActiveSet ? "active-set" : "ipopt";
     }},
    {"controller.discretisation",
     nullptr,
     kL,
     {"zoh", "euler"},
     "LMPC discretisation of the linearised model: zoh (matrix exponential) or euler",
     [](S& s, const std::string& x) {
       s.lmpc.discretisation =
           x == "euler" ? LmpcDiscretisation::kEuler : LmpcDiscretisation::kZeroOrderHold;
     },
     [](const S& s) -> std::string {
       return s.lmpc.discretisation == LmpcDiscretisation::kEuler ? "euler" : "zoh";
     }},
    {"controller.warm_start",
     nullptr,
     kL,
     {"true", "false"},
     "LMPC: start the solver from the previous solution, shifted",
     [](S& s, const std::string& x) { s.lmpc.warm_start = x == "true"; },
     [](const S& s) { return yes_no(s.lmpc.warm_start); }},
    {"controller.preview",
     nullptr,
     kL,
     {"true", "false"},
     "LMPC: preview the known reference w(k+j) (false holds w(k))",
     [](S& s, const std::string& x) { s.lmpc.reference_preview = x == "true"; },
     [](const S& s) { return yes_no(s.lmpc.reference_preview); }},
    {"controller.load_knowledge",
     nullptr,
     kL,
     {"none", "measured"},
     "What the LMPC predictor knows of F_L: none (predicts F_L = 0) or measured",
     [](S& s, const std::string& x) {
       s.lmpc.load_knowledge =
           x == "measured" ? LmpcLoadKnowledge::kMeasured : LmpcLoadKnowledge::kNone;
     },
     [](const S& s) -> std::string {
       return s.lmpc.load_knowledge == LmpcLoadKnowledge::kMeasured ? "measured" : "none";
     }},
    {"controller.flux_source",
     nullptr,
     kL,
     {"estimated", "true"},
     "Flux given to the LMPC: the estimator's (Fig. 2) or the plant's true flux",
     [](S& s, const std::string& x) {
       s.flux_source = x == "true" ? FluxSource::kTrue : FluxSource::kEstimated;
     },
     [](const S& s) -> std::string {
       return s.flux_source == FluxSource::kTrue ? "true" : "estimated";
     }},
};

}  // namespace

std::span<const NumberSetting> lmpc_number_settings() {
  return kNumbers;
}
std::span<const ChoiceSetting> lmpc_choice_settings() {
  return kChoices;
}

nlohmann::json lmpc_json(const LmpcParams<double>& p) {
  return {
      {"type", "lmpc"},
      {"carrier_frequency", p.carrier_frequency},
      {"N", p.prediction_steps},
      {"Nu", p.control_horizon},
      {"discretisation", p.discretisation == LmpcDiscretisation::kEuler ? "euler" : "zoh"},
      {"Q", p.Q},
      {"Pi", p.Pi},
      {"K", p.K},
      {"integral_limit", p.integral_limit},
      {"flux_reference", p.flux_reference},
      {"flux_weight", p.flux_weight},
      {"R", p.R},
      {"polygon_sides", p.polygon_sides},
      {"slack_linear", p.slack_linear},
      {"slack_quadratic", p.slack_quadratic},
      {"load_knowledge", p.load_knowledge == LmpcLoadKnowledge::kMeasured ? "measured" : "none"},
      {"reference_preview", p.reference_preview},
      {"solver", p.solver == LmpcSolver::kActiveSet ? "active-set" : "ipopt"},
      {"max_iterations", p.max_iterations},
      {"tolerance", p.tolerance},
      {"warm_start", p.warm_start},
      {"model",
       {{"Rs", p.model.Rs},
        {"Rr", p.model.Rr},
        {"Ls", p.model.Ls},
        {"Lr", p.model.Lr},
        {"Lm", p.model.Lm},
        {"h", p.model.h},
        {"M", p.model.M},
        {"D", p.model.D},
        {"np", p.model.np}}}};
}

}  // namespace enmpc::sim
