#include "run_options.hpp"

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "enmpc/control/enmpc_params.hpp"

namespace enmpc::app {
namespace {

// One flag's allowed interval; NaN and infinities are never allowed.
struct Range {
  const char* flag;
  double value;
  double low, high;
  bool low_open;  // (low, high] rather than [low, high]
  const char* unit;
};

std::string check(const Range& r) {
  const bool inside = std::isfinite(r.value) && (r.low_open ? r.value > r.low : r.value >= r.low) &&
                      r.value <= r.high;
  if (inside) return {};
  return fmt::format("{} must be a finite number in {}{}, {}] {} (got {})", r.flag,
                     r.low_open ? "(" : "[", r.low, r.high, r.unit, r.value);
}

bool parse_schedule(const std::string& text, EnmpcParams<double>& params) {
  std::stringstream stream(text);
  std::string item;
  int count = 0;
  params.step_multiples = {};
  while (std::getline(stream, item, ',')) {
    if (count == kMaxPredictionSteps) return false;
    std::size_t used = 0;
    int value = 0;
    try {
      value = std::stoi(item, &used);
    } catch (...) {
      return false;
    }
    if (used != item.size() || value < 1 || value > kMaxStepMultiple) return false;
    params.step_multiples[count++] = static_cast<std::uint8_t>(value);
  }
  params.prediction_steps = count;
  return count > 0;
}

}  // namespace

void add_run_options(CLI::App& cmd, RunOptions& o) {
  const EnmpcParams<double> d;
  o.vdc = sim::Scenario{}.vdc;
  o.q = d.Q;
  o.pi = d.Pi;
  o.k = d.K;
  o.pj = d.P[0];
  o.integral_limit = d.integral_limit;
  o.flux_max = d.flux_max;
  o.current_max = d.current_max;

  cmd.add_option("--out", o.out, "Folder for trace.csv and summary.json")->capture_default_str();
  cmd.add_flag("--quiet", o.quiet, "Print nothing but errors");
  cmd.add_option("--speed", o.speed, "Final speed reference w [m/s], in [-10, 10]")
      ->capture_default_str();
  cmd.add_option("--ramp-time", o.ramp_time, "Time of the 0 -> speed ramp [s], in [0, 100]")
      ->capture_default_str();
  cmd.add_option("--duration", o.duration, "Simulated time [s], in (0, 3600]")
      ->capture_default_str();
  cmd.add_option("--load", o.load_initial, "Load force F_L before the step [N], in [-5000, 5000]")
      ->capture_default_str();
  cmd.add_option("--load-step", o.load_step, "Load force F_L after the step [N], in [-5000, 5000]")
      ->capture_default_str();
  cmd.add_option("--load-step-time", o.load_step_time, "Time of the load step [s], in [0, 3600]")
      ->capture_default_str();
  cmd.add_option("--vdc", o.vdc, "DC-link voltage Vdc of eq (9) [V], in (0, 10000]")
      ->capture_default_str();
  cmd.add_option(
         "--nu", o.nu,
         fmt::format("Control horizon Nu [-], in 1..{}; schedule Ts,Ts,4Ts,4Ts for Nu <= 2, "
                     "Nu x Ts then 4Ts,4Ts for Nu > 2",
                     kMaxControlHorizon))
      ->capture_default_str();
  cmd.add_option("--schedule", o.schedule,
                 "Prediction step lengths in Ts, comma-separated (e.g. 1,1,4,4); at least Nu "
                 "and at most 16 steps of 1..100 Ts; default: the one for Nu");
  cmd.add_option("--q", o.q, "Speed-error weight Q of objective (13) [1/(m/s)^2], >= 0")
      ->capture_default_str();
  cmd.add_option("--pi", o.pi, "Integrated-error weight Pi of objective (13) [-], >= 0")
      ->capture_default_str();
  cmd.add_option("--k", o.k, "Integral gain K of eq (14) [1/(m/s)], >= 0")->capture_default_str();
  cmd.add_option("--pj", o.pj, "Switching weight P_j of objective (13), all j [-], >= 0")
      ->capture_default_str();
  cmd.add_option("--integral-limit", o.integral_limit,
                 "|E| at which eq (14) stops integrating [-], > 0")
      ->capture_default_str();
  cmd.add_option("--flux-max", o.flux_max, "Secondary-flux limit [Wb], in (0, 10]")
      ->capture_default_str();
  cmd.add_option("--current-max", o.current_max, "Primary-current limit [A], in (0, 1000]")
      ->capture_default_str();
  cmd.add_option("--rs-scale", o.rs_scale,
                 "Plant Rs = scale x Table 2 Rs; the controller keeps the nominal Rs [-], in "
                 "(0, 10]")
      ->capture_default_str();
  cmd.add_option("--substeps", o.substeps, "Plant RK4 sub-steps per Ts [-], in 1..1000")
      ->capture_default_str();
  cmd.add_flag("--true-flux", o.true_flux,
               "Give the controller the true secondary flux instead of the eq (15) estimate");
  cmd.add_option("--load-knowledge", o.load_knowledge,
                 "What the predictor knows of F_L: none (predicts F_L = 0) or measured")
      ->capture_default_str();
  cmd.add_option("--integral-prediction", o.integral_prediction,
                 "E-hat over a step of n Ts: scaled (n K (w - v)), per-step (K (w - v)) or frozen")
      ->capture_default_str();
  cmd.add_flag("--no-preview", o.no_preview,
               "Hold w(k) over the horizon instead of previewing the known reference w(k+j)");
  cmd.add_option("--delay", o.delay,
                 "Computation delay in periods: 0 (applied at once) or 1 (applied at k+1)")
      ->capture_default_str();
  cmd.add_option("--settle-band", o.settle_band,
                 "Settled: the windowed speed error stays within +- this [m/s], in (0, 10]")
      ->capture_default_str();
  cmd.add_option("--settle-window", o.settle_window,
                 "Window over which the speed error is averaged for settling [s], in [0, 1]")
      ->capture_default_str();
}

std::string check_run_options(const RunOptions& o) {
  const Range ranges[] = {
      {"--speed", o.speed, -10, 10, false, "m/s"},
      {"--ramp-time", o.ramp_time, 0, 100, false, "s"},
      {"--duration", o.duration, 0, 3600, true, "s"},
      {"--load", o.load_initial, -5000, 5000, false, "N"},
      {"--load-step", o.load_step, -5000, 5000, false, "N"},
      {"--load-step-time", o.load_step_time, 0, 3600, false, "s"},
      {"--vdc", o.vdc, 0, 10000, true, "V"},
      {"--q", o.q, 0, 1e12, false, "1/(m/s)^2"},
      {"--pi", o.pi, 0, 1e12, false, "-"},
      {"--k", o.k, 0, 1e9, false, "1/(m/s)"},
      {"--pj", o.pj, 0, 1e12, false, "-"},
      {"--integral-limit", o.integral_limit, 0, 1e12, true, "-"},
      {"--flux-max", o.flux_max, 0, 10, true, "Wb"},
      {"--current-max", o.current_max, 0, 1000, true, "A"},
      {"--rs-scale", o.rs_scale, 0, 10, true, "-"},
      {"--settle-band", o.settle_band, 0, 10, true, "m/s"},
      {"--settle-window", o.settle_window, 0, 1, false, "s"},
  };
  for (const Range& r : ranges)
    if (std::string error = check(r); !error.empty()) return error;
  if (o.nu < 1 || o.nu > kMaxControlHorizon)
    return fmt::format("--nu must be an integer in 1..{} (got {})", kMaxControlHorizon, o.nu);
  if (o.substeps < 1 || o.substeps > 1000)
    return fmt::format("--substeps must be an integer in 1..1000 (got {})", o.substeps);
  if (o.delay != 0 && o.delay != 1) return fmt::format("--delay must be 0 or 1 (got {})", o.delay);
  if (o.load_knowledge != "none" && o.load_knowledge != "measured")
    return fmt::format("--load-knowledge must be none or measured (got {})", o.load_knowledge);
  if (o.integral_prediction != "scaled" && o.integral_prediction != "per-step" &&
      o.integral_prediction != "frozen")
    return fmt::format("--integral-prediction must be scaled, per-step or frozen (got {})",
                       o.integral_prediction);
  if (!o.schedule.empty()) {
    EnmpcParams<double> probe;
    if (!parse_schedule(o.schedule, probe) || probe.prediction_steps < o.nu)
      return fmt::format(
          "--schedule must list {}..16 step lengths of 1..100 Ts separated by commas (got {})",
          o.nu, o.schedule);
  }
  if (o.out.empty()) return "--out must name a folder";
  return {};
}

sim::Scenario scenario_from(const RunOptions& o) {
  sim::Scenario s;
  s.name = "run";
  s.reference = sim::ramp_then_hold(o.speed, o.ramp_time);
  s.load = sim::StepProfile(o.load_initial, {{o.load_step_time, o.load_step}});
  s.duration = o.duration;
  s.plant.Rs *= o.rs_scale;
  s.plant_substeps = o.substeps;
  s.flux_source = o.true_flux ? sim::FluxSource::kTrue : sim::FluxSource::kEstimated;
  s.settle_band = o.settle_band;
  s.settle_window = o.settle_window;

  s.vdc = o.vdc;
  EnmpcParams<double>& c = s.controller;
  c.control_horizon = o.nu;
  if (o.schedule.empty()) {
    set_default_schedule(c);
  } else {
    parse_schedule(o.schedule, c);
  }
  c.Q = o.q;
  c.Pi = o.pi;
  c.K = o.k;
  c.P.fill(o.pj);
  c.integral_limit = o.integral_limit;
  c.flux_max = o.flux_max;
  c.current_max = o.current_max;
  c.load_knowledge =
      o.load_knowledge == "measured" ? LoadKnowledge::kMeasured : LoadKnowledge::kNone;
  c.integral_prediction = o.integral_prediction == "per-step" ? IntegralPrediction::kPerStep
                          : o.integral_prediction == "frozen"
                              ? IntegralPrediction::kFrozen
                              : IntegralPrediction::kScaledByStepLength;
  c.reference_preview = !o.no_preview;
  c.computation_delay = o.delay;
  return s;
}

}  // namespace enmpc::app
