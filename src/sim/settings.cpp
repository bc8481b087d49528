#include "settings.hpp"

#include "lmpc_settings.hpp"
#include "one_line.hpp"
#include "plugin_registry.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <variant>

#include <fmt/format.h>

namespace enmpc::sim {
namespace {

using S = Scenario;
constexpr double kBig = 1e12;

// The settings of one ENMPC objective. The table applies a setting to the runs of its scope only
// (in_scope), which hold that objective; a run of the other is left as it is, and its getter
// reports the objective's default.
template <class Objective>
void set_in(S& s, double Objective::*field, double x) {
  if (Objective* o = std::get_if<Objective>(&s.controller.objective)) o->*field = x;
}
template <class Objective>
double get_in(const S& s, double Objective::*field) {
  const Objective* o = std::get_if<Objective>(&s.controller.objective);
  return o ? o->*field : Objective{}.*field;
}
using Paper = PaperObjective<double>;
using Tradeoff = TradeoffObjective<double>;

// Lambdas without captures convert to the function pointers of the table.
const NumberSetting kNumbers[] = {
    {"duration", "--duration", SettingScope::kRun, 0, 3600, true, false, "s", "Simulated time",
     [](S& s, double x) { s.duration = x; }, [](const S& s) { return s.duration; }},
    {"vdc", "--vdc", SettingScope::kRun, 0, 10000, true, false, "V",
     "DC-link voltage Vdc of eq (9) (active-vector amplitude)", [](S& s, double x) { s.vdc = x; },
     [](const S& s) { return s.vdc; }},
    {"reference.speed", "--speed", SettingScope::kRun, -10, 10, false, false, "m/s",
     "Final speed reference w (ramp from 0, then hold)",
     [](S& s, double x) {
       const auto& p = s.reference.points();
       s.reference = ramp_then_hold(x, p.size() == 2 ? p[1].t : 0.2);
     },
     [](const S& s) { return s.reference.points().back().value; }},
    {"reference.ramp_time", "--ramp-time", SettingScope::kRun, 0, 100, false, false, "s",
     "Time of the 0 -> speed ramp",
     [](S& s, double x) { s.reference = ramp_then_hold(s.reference.points().back().value, x); },
     [](const S& s) { return s.reference.settled_from(); }},
    {"load.initial", "--load", SettingScope::kRun, -5000, 5000, false, false, "N",
     "Load force F_L before the step",
     [](S& s, double x) { s.load = StepProfile(x, s.load.steps()); },
     [](const S& s) { return s.load.initial(); }},
    {"load.step", "--load-step", SettingScope::kRun, -5000, 5000, false, false, "N",
     "Load force F_L after the step",
     [](S& s, double x) {
       const double t = s.load.steps().empty() ? 0.5 : s.load.steps()[0].t;
       s.load = StepProfile(s.load.initial(), {{t, x}});
     },
     [](const S& s) {
       return s.load.steps().empty() ? s.load.initial() : s.load.steps()[0].value;
     }},
    {"load.step_time", "--load-step-time", SettingScope::kRun, 0, 3600, false, false, "s",
     "Time of the load step",
     [](S& s, double x) {
       const double f = s.load.steps().empty() ? s.load.initial() : s.load.steps()[0].value;
       s.load = StepProfile(s.load.initial(), {{x, f}});
     },
     [](const S& s) { return s.load.steps().empty() ? 0.0 : s.load.steps()[0].t; }},
    {"plant.rs_scale", "--rs-scale", SettingScope::kRun, 0, 10, true, false, "-",
     "Plant Rs = scale x Table 2 Rs; the controller keeps the nominal Rs",
     [](S& s, double x) { s.plant.Rs = LimParameters<double>{}.Rs * x; },
     [](const S& s) { return s.plant.Rs / LimParameters<double>{}.Rs; }},
    {"plant.substeps", "--substeps", SettingScope::kRun, 1, 1000, false, true, "-",
     "Plant RK4 sub-steps per control period",
     [](S& s, double x) { s.plant_substeps = static_cast<int>(x); },
     [](const S& s) { return static_cast<double>(s.plant_substeps); }},
    {"plant.Rs", nullptr, SettingScope::kRun, 0, 1e3, true, false, "ohm", "Plant Rs",
     [](S& s, double x) { s.plant.Rs = x; }, [](const S& s) { return s.plant.Rs; }},
    {"plant.Rr", nullptr, SettingScope::kRun, 0, 1e3, true, false, "ohm", "Plant Rr",
     [](S& s, double x) { s.plant.Rr = x; }, [](const S& s) { return s.plant.Rr; }},
    {"plant.Ls", nullptr, SettingScope::kRun, 0, 10, true, false, "H", "Plant Ls",
     [](S& s, double x) { s.plant.Ls = x; }, [](const S& s) { return s.plant.Ls; }},
    {"plant.Lr", nullptr, SettingScope::kRun, 0, 10, true, false, "H", "Plant Lr",
     [](S& s, double x) { s.plant.Lr = x; }, [](const S& s) { return s.plant.Lr; }},
    {"plant.Lm", nullptr, SettingScope::kRun, 0, 10, true, false, "H", "Plant Lm",
     [](S& s, double x) { s.plant.Lm = x; }, [](const S& s) { return s.plant.Lm; }},
    {"plant.h", nullptr, SettingScope::kRun, 0, 10, true, false, "m", "Plant pole pitch",
     [](S& s, double x) { s.plant.h = x; }, [](const S& s) { return s.plant.h; }},
    {"plant.M", nullptr, SettingScope::kRun, 0, 1e6, true, false, "kg", "Plant mover mass",
     [](S& s, double x) { s.plant.M = x; }, [](const S& s) { return s.plant.M; }},
    {"plant.D", nullptr, SettingScope::kRun, 0, 1e6, false, false, "kg/s", "Plant friction",
     [](S& s, double x) { s.plant.D = x; }, [](const S& s) { return s.plant.D; }},
    {"plant.np", nullptr, SettingScope::kRun, 1, 100, false, true, "-", "Plant pole pairs",
     [](S& s, double x) { s.plant.np = x; }, [](const S& s) { return s.plant.np; }},
    {"limits.flux_max", "--flux-max", SettingScope::kRun, 0, 10, true, false, "Wb",
     "Secondary-flux limit (ENMPC constraint; checked for every controller)",
     [](S& s, double x) { s.controller.flux_max = x; },
     [](const S& s) { return s.controller.flux_max; }},
    {"limits.current_max", "--current-max", SettingScope::kRun, 0, 1000, true, false, "A",
     "Primary-current limit (ENMPC constraint; checked for every controller)",
     [](S& s, double x) { s.controller.current_max = x; },
     [](const S& s) { return s.controller.current_max; }},
    {"controller.flux_max", nullptr, SettingScope::kEnmpc, 0, 10, true, false, "Wb",
     "This controller's secondary-flux limit (overrides limits.flux_max)",
     [](S& s, double x) { s.controller.flux_max = x; },
     [](const S& s) { return s.controller.flux_max; }},
    {"controller.current_max", nullptr, SettingScope::kEnmpc, 0, 1000, true, false, "A",
     "This controller's primary-current limit (overrides limits.current_max)",
     [](S& s, double x) { s.controller.current_max = x; },
     [](const S& s) { return s.controller.current_max; }},
    {"metrics.settle_band", "--settle-band", SettingScope::kRun, 0, 10, true, false, "m/s",
     "Settled: the windowed speed error stays within +- this",
     [](S& s, double x) { s.settle_band = x; }, [](const S& s) { return s.settle_band; }},
    {"metrics.settle_window", "--settle-window", SettingScope::kRun, 0, 1, false, false, "s",
     "Window over which the speed error is averaged for settling",
     [](S& s, double x) { s.settle_window = x; }, [](const S& s) { return s.settle_window; }},
    {"controller.nu", "--nu", SettingScope::kEnmpc, 1, kMaxControlHorizon, false, true, "-",
     "ENMPC control horizon Nu; default schedule Ts,Ts,4Ts,4Ts for Nu <= 2, Nu x Ts then "
     "4Ts,4Ts for Nu > 2 (tradeoff: then 8Ts, coarse steps scaled by 100 us / Ts)",
     [](S& s, double x) {
       s.controller.control_horizon = static_cast<int>(x);
       set_default_schedule(s.controller);
     },
     [](const S& s) { return static_cast<double>(s.controller.control_horizon); }},
    {"controller.Ts", "--ts", SettingScope::kEnmpc, 1e-6, 1e-2, false, false, "s",
     "ENMPC sampling period Ts; the schedule is counted in periods: the paper objective's "
     "default stays Ts,Ts,4Ts,4Ts, the tradeoff default keeps its coarse steps' time "
     "(round(4 and 8 x 100 us / Ts)), a given --schedule is not rescaled (docs/controller.md)",
     [](S& s, double x) {
       // A default schedule follows Ts (tradeoff), whatever the order of the keys; a given one
       // (controller.schedule, applied after every key) stays as given.
       const bool follows = has_default_schedule(s.controller);
       s.controller.Ts = x;
       if (follows) set_default_schedule(s.controller);
     },
     [](const S& s) { return s.controller.Ts; }},
    {"controller.Q", "--q", SettingScope::kEnmpc, 0, kBig, false, false, "1/(m/s)^2",
     "ENMPC speed-error weight Q of objective (13)", [](S& s, double x) { s.controller.Q = x; },
     [](const S& s) { return s.controller.Q; }},
    {"controller.Pi", "--pi", SettingScope::kEnmpcPaper, 0, kBig, false, false, "-",
     "ENMPC objective (13): integrated-error weight Pi",
     [](S& s, double x) { set_in(s, &Paper::Pi, x); },
     [](const S& s) { return get_in(s, &Paper::Pi); }},
    {"controller.K", "--k", SettingScope::kEnmpcPaper, 0, 1e9, false, false, "1/(m/s)",
     "ENMPC objective (13): integral gain K of eq (14)",
     [](S& s, double x) { set_in(s, &Paper::K, x); },
     [](const S& s) { return get_in(s, &Paper::K); }},
    {"controller.pj", "--pj", SettingScope::kEnmpc, 0, kBig, false, false, "-",
     "ENMPC switching weight P_j of objective (13), every j (a file may give a list)",
     [](S& s, double x) { s.controller.P.fill(x); }, [](const S& s) { return s.controller.P[0]; }},
    {"controller.integral_limit", "--integral-limit", SettingScope::kEnmpcPaper, 0, kBig, true,
     false, "-", "ENMPC objective (13): |E| at which eq (14) stops integrating",
     [](S& s, double x) { set_in(s, &Paper::integral_limit, x); },
     [](const S& s) { return get_in(s, &Paper::integral_limit); }},
    {"controller.node_budget", "--node-budget", SettingScope::kEnmpc, 0, 1e9, false, true, "nodes",
     "ENMPC anytime mode: prediction steps allowed per control step, 0 = unlimited (exact)",
     [](S& s, double x) {
       s.controller.node_budget =
           x > 0 ? std::optional<std::uint32_t>(static_cast<std::uint32_t>(x)) : std::nullopt;
     },
     [](const S& s) {
       return s.controller.node_budget ? static_cast<double>(*s.controller.node_budget) : 0.0;
     }},
    {"controller.delay", "--delay", SettingScope::kEnmpc, 0, 1, false, true, "periods",
     "ENMPC computation delay: 0 (applied at once) or 1 (applied at k+1)",
     [](S& s, double x) { s.controller.computation_delay = static_cast<int>(x); },
     [](const S& s) { return static_cast<double>(s.controller.computation_delay); }},
    {"controller.current_weight", "--current-weight", SettingScope::kEnmpc, 0, kBig, false, false,
     "1/A^2",
     "ENMPC copper-loss weight Q_i on |i_s|^2 at every predicted instant, both objectives and "
     "every machine (0 = off; docs/controller.md)",
     [](S& s, double x) { s.current_weight = x; }, [](const S& s) { return s.current_weight; }},
    {"controller.flux_weight", "--flux-weight", SettingScope::kEnmpcTradeoff, 0, kBig, false, false,
     "1/Wb^2", "ENMPC trade-off formulation: terminal flux-magnitude weight Q_lambda",
     [](S& s, double x) { set_in(s, &Tradeoff::flux_weight, x); },
     [](const S& s) { return get_in(s, &Tradeoff::flux_weight); }},
    {"controller.flux_reference", "--flux-reference", SettingScope::kEnmpcTradeoff, 0, 10, false,
     false, "Wb", "ENMPC trade-off formulation: secondary-flux magnitude lambda* to hold",
     [](S& s, double x) { set_in(s, &Tradeoff::flux_reference, x); },
     [](const S& s) { return get_in(s, &Tradeoff::flux_reference); }},
    {"controller.offset_time", "--offset-time", SettingScope::kEnmpcTradeoff, 0, 100, false, false,
     "s",
     "ENMPC trade-off formulation: time constant of the offset-removing reference shift, 0 = off",
     [](S& s, double x) { set_in(s, &Tradeoff::offset_time, x); },
     [](const S& s) { return get_in(s, &Tradeoff::offset_time); }},
    {"controller.load_observer_time", "--load-observer-time", SettingScope::kEnmpcTradeoff, 0, 10,
     true, false, "s", "ENMPC trade-off formulation: time constant of the load-force observer",
     [](S& s, double x) { set_in(s, &Tradeoff::load_observer_time, x); },
     [](const S& s) { return get_in(s, &Tradeoff::load_observer_time); }},
    {"controller.flux_crossover", nullptr, SettingScope::kAnyController, 0, 1e5, true, false,
     "rad/s", "Crossover of the drift-safe flux estimator (current-model-blend)",
     [](S& s, double x) { s.flux_crossover = x; }, [](const S& s) { return s.flux_crossover; }},
    {"controller.period", nullptr, SettingScope::kDtc, 1e-6, 1e-2, false, false, "s",
     "DTC sampling period", [](S& s, double x) { s.dtc.Ts = x; },
     [](const S& s) { return s.dtc.Ts; }},
    {"controller.flux_reference", nullptr, SettingScope::kDtc, 0, 2, true, false, "Wb",
     "DTC primary-flux reference", [](S& s, double x) { s.dtc.flux_reference = x; },
     [](const S& s) { return s.dtc.flux_reference; }},
    {"controller.flux_band", "--flux-band", SettingScope::kDtc, 0, 1, false, false, "Wb",
     "DTC flux comparator half-width", [](S& s, double x) { s.dtc.flux_band = x; },
     [](const S& s) { return s.dtc.flux_band; }},
    {"controller.force_band", "--force-band", SettingScope::kDtc, 0, 5000, false, false, "N",
     "DTC force comparator half-width", [](S& s, double x) { s.dtc.force_band = x; },
     [](const S& s) { return s.dtc.force_band; }},
    {"controller.speed_kp", nullptr, SettingScope::kDtc, 0, 1e7, false, false, "N/(m/s)",
     "DTC speed PI proportional gain", [](S& s, double x) { s.dtc.speed_kp = x; },
     [](const S& s) { return s.dtc.speed_kp; }},
    {"controller.speed_ki", nullptr, SettingScope::kDtc, 0, 1e9, false, false, "N/m",
     "DTC speed PI integral gain", [](S& s, double x) { s.dtc.speed_ki = x; },
     [](const S& s) { return s.dtc.speed_ki; }},
    {"controller.force_max", nullptr, SettingScope::kDtc, 0, 1e5, true, false, "N",
     "DTC force limit (on the mean force or on F*: controller.force_limit)",
     [](S& s, double x) { s.dtc.force_max = x; }, [](const S& s) { return s.dtc.force_max; }},
    {"controller.carrier_frequency", nullptr, SettingScope::kFoc, 10, 1e6, false, false, "Hz",
     "FOC PWM carrier (and sampling) frequency",
     [](S& s, double x) { s.foc.carrier_frequency = x; },
     [](const S& s) { return s.foc.carrier_frequency; }},
    {"controller.rotor_flux_reference", nullptr, SettingScope::kFoc, 0, 2, true, false, "Wb",
     "FOC secondary-flux reference", [](S& s, double x) { s.foc.rotor_flux_reference = x; },
     [](const S& s) { return s.foc.rotor_flux_reference; }},
    {"controller.speed_kp", nullptr, SettingScope::kFoc, 0, 1e7, false, false, "N/(m/s)",
     "FOC speed PI proportional gain", [](S& s, double x) { s.foc.speed_kp = x; },
     [](const S& s) { return s.foc.speed_kp; }},
    {"controller.speed_ki", nullptr, SettingScope::kFoc, 0, 1e9, false, false, "N/m",
     "FOC speed PI integral gain", [](S& s, double x) { s.foc.speed_ki = x; },
     [](const S& s) { return s.foc.speed_ki; }},
    {"controller.force_max", nullptr, SettingScope::kFoc, 0, 1e5, true, false, "N",
     "FOC force reference limit", [](S& s, double x) { s.foc.force_max = x; },
     [](const S& s) { return s.foc.force_max; }},
    {"controller.current_kp", nullptr, SettingScope::kFoc, 0, 1e5, false, false, "V/A",
     "FOC d/q current PI proportional gain", [](S& s, double x) { s.foc.current_kp = x; },
     [](const S& s) { return s.foc.current_kp; }},
    {"controller.current_ki", nullptr, SettingScope::kFoc, 0, 1e9, false, false, "V/(A s)",
     "FOC d/q current PI integral gain", [](S& s, double x) { s.foc.current_ki = x; },
     [](const S& s) { return s.foc.current_ki; }},
    {"controller.current_limit", nullptr, SettingScope::kFoc, 0, 1000, true, false, "A",
     "FOC current reference limit |i*|", [](S& s, double x) { s.foc.current_max = x; },
     [](const S& s) { return s.foc.current_max; }},
};

const ChoiceSetting kChoices[] = {
    {"controller.load_knowledge",
     "--load-knowledge",
     SettingScope::kEnmpc,
     {"none", "measured"},
     "What the ENMPC predictor knows of F_L: none (predicts F_L = 0) or measured",
     [](S& s, const std::string& x) {
       s.controller.load_knowledge =
           x == "measured" ? LoadKnowledge::kMeasured : LoadKnowledge::kNone;
     },
     [](const S& s) -> std::string {
       return s.controller.load_knowledge == LoadKnowledge::kMeasured ? "measured" : "none";
     }},

    {"controller.formulation",
     "--formulation",
     SettingScope::kEnmpc,
     {"paper", "tradeoff"},
     "ENMPC objective: paper (objective 13 as printed, with Pi E-hat^2; the default) or "
     "tradeoff (Q e^2 + terminal flux cost + estimated load, docs/TRADEOFF.md); each has its "
     "own settings, applied after this one",
     [](S& s, const std::string& x) {
       // Another objective starts from its defaults; the same one keeps its settings.
       if ((x == "tradeoff") != s.controller.tradeoff()) {
         if (x == "tradeoff") {
           s.controller.objective = Tradeoff{};
         } else {
           s.controller.objective = Paper{};
         }
       }
       // The schedule follows the formulation; a given schedule is applied after every key.
       set_default_schedule(s.controller);
     },
     [](const S& s) -> std::string { return s.controller.tradeoff() ? "tradeoff" : "paper"; }},
    {"controller.flux_source",
     nullptr,
     SettingScope::kEnmpc,
     {"estimated", "true"},
     "Flux given to ENMPC: the estimator's (Fig. 2) or the plant's true flux (flag --true-flux)",
     [](S& s, const std::string& x) {
       s.flux_source = x == "true" ? FluxSource::kTrue : FluxSource::kEstimated;
     },
     [](const S& s) -> std::string {
       return s.flux_source == FluxSource::kTrue ? "true" : "estimated";
     }},
    {"controller.preview",
     nullptr,
     SettingScope::kEnmpc,
     {"true", "false"},
     "Preview the known reference w(k+j) (flag --no-preview holds w(k))",
     [](S& s, const std::string& x) { s.controller.reference_preview = x == "true"; },
     [](const S& s) -> std::string { return s.controller.reference_preview ? "true" : "false"; }},
    {"controller.flux_estimator",
     "--flux-estimator",
     SettingScope::kAnyController,
     {"voltage-model", "current-model-blend"},
     "Secondary-flux estimator: voltage-model (eq 15) or the drift-safe current-model-blend",
     [](S& s, const std::string& x) {
       s.flux_estimator = x == "current-model-blend" ? FluxEstimatorKind::kCurrentModelBlend
                                                     : FluxEstimatorKind::kVoltageModel;
     },
     [](const S& s) -> std::string { return flux_estimator_name(s.flux_estimator); }},
    {"controller.decoupling",
     nullptr,
     SettingScope::kFoc,
     {"true", "false"},
     "FOC speed-voltage decoupling feed-forward",
     [](S& s, const std::string& x) { s.foc.decoupling = x == "true"; },
     [](const S& s) -> std::string { return s.foc.decoupling ? "true" : "false"; }},
    {"controller.force_limit",
     nullptr,
     SettingScope::kDtc,
     {"mean", "reference"},
     "What the DTC force limit bounds: mean (the speed PI may ask force_max + force_band, so "
     "the hysteresis's mean force reaches force_max; the default) or reference (F* <= "
     "force_max, the former behaviour; docs/baselines.md)",
     [](S& s, const std::string& x) {
       s.dtc.force_limit = x == "reference" ? DtcForceLimit::kReference : DtcForceLimit::kMeanForce;
     },
     [](const S& s) -> std::string {
       return s.dtc.force_limit == DtcForceLimit::kReference ? "reference" : "mean";
     }},
    {"controller.precision",
     "--precision",
     SettingScope::kEnmpc,
     {"double", "float"},
     "Arithmetic of ENMPC and its flux estimator: double, or float as on a single-precision "
     "microcontroller (docs/EMBEDDED.md); the plant stays double",
     [](S& s, const std::string& x) {
       s.controller_precision =
           x == "float" ? ControllerPrecision::kFloat : ControllerPrecision::kDouble;
     },
     [](const S& s) -> std::string {
       return s.controller_precision == ControllerPrecision::kFloat ? "float" : "double";
     }},
    // The plug-ins (issue 12, plugin_registry.hpp): their tables' other keys are theirs.
    {"machine.type", "--machine", SettingScope::kRun, machine_types(),
     "Machine of the plant: lim (the paper's LIM, the default) or another of "
     "docs/scenarios.md's machines; its parameters are the [machine] table",
     [](S& s, const std::string& x) {
       if (x == s.machine.type) return;
       s.machine = {x, {}, {}};
       // A machine with its own controller settings starts from them (keys given after
       // machine.type override them: the scenario file and the flags apply it first).
       if (const PluginEntry* e = find_machine(x); e && e->defaults) e->defaults(s);
     },
     [](const S& s) { return s.machine.type; }},
    {"converter.type", "--converter", SettingScope::kRun, converter_types(),
     "Converter driving it: 2l (the paper's two-level inverter, the default) or another of "
     "docs/scenarios.md's converters; its parameters are the [converter] table",
     [](S& s, const std::string& x) {
       if (x != s.converter.type) s.converter = {x, {}, {}};
     },
     [](const S& s) { return s.converter.type; }},
};

}  // namespace

// The tables above, then the linearised MPC's (lmpc_settings.cpp).
template <typename T, std::size_t Size>
std::vector<T> joined(const T (&own)[Size], std::span<const T> more) {
  std::vector<T> all(std::begin(own), std::end(own));
  all.insert(all.end(), more.begin(), more.end());
  return all;
}

std::span<const NumberSetting> number_settings() {
  static const std::vector<NumberSetting> all = joined(kNumbers, lmpc_number_settings());
  return all;
}
std::span<const ChoiceSetting> choice_settings() {
  static const std::vector<ChoiceSetting> all = joined(kChoices, lmpc_choice_settings());
  return all;
}

std::string range_text(const NumberSetting& s) {
  if (s.integer)
    return fmt::format("{}..{}{}", s.low, s.high,
                       std::string(s.unit) == "-" ? "" : fmt::format(" {}", s.unit));
  return fmt::format("{}{}, {}]{}", s.low_open ? "(" : "[", s.low, s.high,
                     std::string(s.unit) == "-" ? "" : fmt::format(" {}", s.unit));
}

std::string check_number(const NumberSetting& s, double value) {
  const bool inside = std::isfinite(value) && (s.low_open ? value > s.low : value >= s.low) &&
                      value <= s.high && (!s.integer || value == std::floor(value));
  if (inside) return {};
  return fmt::format("must be {} in {} (got {})", s.integer ? "an integer" : "a finite number",
                     range_text(s), value);
}

std::string check_number_text(const NumberSetting& s, const std::string& text, double& value) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  value = std::strtod(begin, &end);
  const bool number = !text.empty() && end == begin + text.size() && !std::isspace(text[0]);
  if (!number)
    return fmt::format("must be {} in {} (got {})", s.integer ? "an integer" : "a finite number",
                       range_text(s), one_line(text));
  return check_number(s, value);
}

const NumberSetting& number_setting_of_flag(const std::string& flag) {
  for (const NumberSetting& s : number_settings())
    if (s.flag && flag == s.flag) return s;
  std::abort();  // a programming error: the flag is not in the table
}

std::string check_choice(const ChoiceSetting& s, const std::string& value) {
  for (const std::string& allowed : s.allowed)
    if (value == allowed) return {};
  std::string list;
  for (std::size_t i = 0; i < s.allowed.size(); ++i)
    list += (i == 0 ? "" : i + 1 == s.allowed.size() ? " or " : ", ") + s.allowed[i];
  return fmt::format("must be {} (got {})", list, one_line(value));
}

std::string check_schedule(const std::vector<int>& steps, int control_horizon) {
  const bool sizes = static_cast<int>(steps.size()) >= control_horizon &&
                     static_cast<int>(steps.size()) <= kMaxPredictionSteps;
  bool lengths = true;
  for (int n : steps) lengths = lengths && n >= 1 && n <= kMaxStepMultiple;
  if (sizes && lengths) return {};
  return fmt::format("must list {}..{} step lengths of 1..{} Ts", control_horizon,
                     kMaxPredictionSteps, kMaxStepMultiple);
}

void set_schedule(EnmpcParams<double>& params, const std::vector<int>& steps) {
  params.step_multiples = {};
  for (std::size_t j = 0; j < steps.size(); ++j)
    params.step_multiples[j] = static_cast<std::uint8_t>(steps[j]);
  params.prediction_steps = static_cast<int>(steps.size());
}

bool in_scope(const Scenario& run, SettingScope scope) {
  switch (scope) {
    case SettingScope::kRun:
      return true;
    case SettingScope::kEnmpc:
      return run.controller_kind == ControllerKind::kEnmpc;
    case SettingScope::kEnmpcPaper:
      return run.controller_kind == ControllerKind::kEnmpc && !run.controller.tradeoff();
    case SettingScope::kEnmpcTradeoff:
      return run.controller_kind == ControllerKind::kEnmpc && run.controller.tradeoff();
    case SettingScope::kDtc:
      return run.controller_kind == ControllerKind::kDtc;
    case SettingScope::kFoc:
      return run.controller_kind == ControllerKind::kFoc;
    case SettingScope::kLmpc:
      return run.controller_kind == ControllerKind::kLmpc;
    case SettingScope::kAnyController:
      return true;
  }
  return false;
}

const char* formulation_of(SettingScope scope) {
  return scope == SettingScope::kEnmpcPaper      ? "paper"
         : scope == SettingScope::kEnmpcTradeoff ? "tradeoff"
                                                 : nullptr;
}

}  // namespace enmpc::sim
