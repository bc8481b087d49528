#include "metrics.hpp"

#include "plugin_registry.hpp"

#include <cmath>

#include <fmt/format.h>

namespace enmpc::sim {
namespace {

void null_with(Metrics& m, double Metrics::*field, std::string_view key,
               const std::shared_ptr<const std::string>& why) {
  m.*field = std::numeric_limits<double>::quiet_NaN();
  m.null_reasons.push_back({key, why});
}

// The window figures that cannot be had: from the evaluation start when the run ends before
// it, from the load step when the run ends before that (docs/metrics.md "Empty window").
void null_empty_windows(const Scenario& scenario, const RunStatistics& s, Metrics& m) {
  if (s.error_samples == 0) {
    const auto why = std::make_shared<const std::string>(fmt::format(
        "the evaluation window is empty: the run ends at {:.4g} s, before the reference ramp "
        "does at {:.4g} s (error_evaluation_start; give a longer duration)",
        m.simulated_time, m.evaluation_start));
    null_with(m, &Metrics::rms_speed_error, "rms_speed_error", why);
    null_with(m, &Metrics::max_speed_error, "max_speed_error", why);
    null_with(m, &Metrics::ripple_rms, "ripple_rms", why);
    // The continuous ones are NaN already; their reason says the same.
    m.null_reasons.push_back({"rms_speed_error_continuous", why});
    m.null_reasons.push_back({"ripple_rms_continuous", why});
    m.null_reasons.push_back({"rms_current", why});
  } else if (!std::isfinite(s.disturbance.ripple_rms_continuous)) {
    null_with(m, &Metrics::ripple_rms, "ripple_rms",
              std::make_shared<const std::string>(
                  "the ripple window is empty: every control period after the ramp lies within "
                  "50 ms of a reference breakpoint or load step"));
  }
  const auto& steps = scenario.load.steps();
  if (!steps.empty() && !std::isfinite(s.disturbance.load_dip_continuous)) {
    const auto why = std::make_shared<const std::string>(
        fmt::format("the run ends at {:.4g} s, before the load step at {:.4g} s", m.simulated_time,
                    steps[0].t));
    null_with(m, &Metrics::load_dip, "load_dip", why);
    null_with(m, &Metrics::load_recovery_time, "load_recovery_time", why);
    null_with(m, &Metrics::settling_time_load, "settling_time_load", why);
    m.null_reasons.push_back({"load_dip_continuous", why});
  }
}

// docs/metrics.md "Tracking": the inverter switched (or needed not to), the error after the
// ramp stayed within the band, and the mover did not roll back further than allowed.
void judge_tracking(const Scenario& scenario, const SimulationResult& result, Metrics& m) {
  const RunStatistics& s = result.statistics;
  const MachineEntry* machine = find_machine(scenario.machine.type);
  const char* speed_unit = machine ? machine->speed_unit : "m/s";
  const char* position_unit = machine ? machine->position_unit : "m";
  m.tracking_band = tracking_band(scenario);
  m.reverse_travel_max = scenario.analysis.reverse_travel_max;
  m.inverter_idle = result.leg_transitions == 0 && s.max_any_error > scenario.settle_band;
  double lowest_reference = 0;
  for (const Breakpoint& b : scenario.reference.points())
    lowest_reference = std::min(lowest_reference, b.value);
  std::string why;
  if (m.inverter_idle) {
    why = fmt::format(
        "the inverter never switched although the speed error reached {:.4g} {}: check Ts, Vdc "
        "and the limits",
        s.max_any_error, speed_unit);
  } else if (s.error_samples > 0 && !(m.max_speed_error <= m.tracking_band)) {
    why = fmt::format(
        "the speed error after the ramp reached {:.4g} {}, outside the tracking band "
        "+-{:.4g} {}",
        m.max_speed_error, speed_unit, m.tracking_band, speed_unit);
  } else if (lowest_reference >= 0 && m.max_reverse_excursion > m.reverse_travel_max) {
    why = fmt::format(
        "the mover went {:.4g} {} backwards (at up to {:.4g} {}), more than reverse_travel_max "
        "{:.4g} {}",
        m.max_reverse_excursion, position_unit, -m.min_speed, speed_unit, m.reverse_travel_max,
        position_unit);
  }
  m.tracking = why.empty() && s.error_samples > 0;
  m.tracking_reason = why;
  if (why.empty() && s.error_samples == 0) {
    // Nothing to judge: null, with the evaluation window's reason.
    std::shared_ptr<const std::string> why_empty;
    for (const NullReason& r : m.null_reasons)
      if (r.key == "rms_speed_error") why_empty = r.why;
    m.null_reasons.push_back({"tracking", why_empty});
  }
}

}  // namespace

Metrics compute_metrics(const Scenario& scenario, const SimulationResult& result) {
  const RunStatistics& s = result.statistics;
  Metrics m;
  const double Ts = control_period(scenario);
  m.simulated_time = static_cast<double>(s.steps) * Ts;
  if (m.simulated_time > 0) {
    m.transitions_per_s = static_cast<double>(result.leg_transitions) / m.simulated_time;
    m.state_changes_per_s = static_cast<double>(result.state_changes) / m.simulated_time;
  }
  // Each leg transition turns one device of the leg on and the other off; a device's cycle
  // is one turn-on and one turn-off, so its frequency is transitions per leg per s / 2.
  m.device_switching_hz = m.transitions_per_s / 3.0 / 2.0;

  m.evaluation_start = scenario.reference.settled_from();
  m.max_speed_error = s.max_speed_error;
  m.rms_speed_error =
      s.error_samples > 0 ? std::sqrt(s.sum_sq_error / static_cast<double>(s.error_samples)) : 0;
  m.settle_band = scenario.settle_band;
  m.settling_time_start = s.settling_time_start;
  m.settling_time_load = s.settling_time_load;
  m.ripple_rms = s.disturbance.ripple_rms;
  m.load_dip = s.disturbance.load_dip;
  m.load_recovery_time = s.disturbance.load_recovery_time;
  if (s.error_samples > 0) {
    const double window = static_cast<double>(s.error_samples) * Ts;  // [s]
    m.rms_speed_error_continuous = std::sqrt(s.sum_sq_error_continuous / window);
    m.rms_current = std::sqrt(s.sum_sq_current / window);
  }
  m.ripple_rms_continuous = s.disturbance.ripple_rms_continuous;
  m.load_dip_continuous = s.disturbance.load_dip_continuous;
  m.max_flux_estimate_error = s.max_flux_estimate_error;
  m.max_flux = result.peak_flux;
  m.max_current = result.peak_current;
  if (has_neutral_point(scenario)) m.max_neutral_point_voltage = result.peak_neutral_point;
  m.constraint_violations = result.constraint_violations;
  m.infeasible_steps = result.infeasible_steps;
  m.fault_steps = result.fault_steps;
  m.budget_exhausted_steps = result.budget_exhausted_steps;
  m.solver_failures = result.solver_failures;
  m.nodes_per_step =
      s.steps == 0 ? 0 : static_cast<double>(result.nodes) / static_cast<double>(s.steps);
  m.controller_ns = s.controller_ns;
  const DriveQuality& q = result.drive_quality;
  m.steady_from = q.steady_from;
  m.steady_until = q.steady_until;
  m.electrical_periods = q.electrical_periods;
  m.fundamental_frequency = q.fundamental_frequency;
  m.modulation_index = q.modulation_index;
  m.steady_switching_hz = q.steady_switching_hz;
  m.pulse_number = q.pulse_number;
  m.fundamental_current = q.fundamental_current;
  m.phase_current_rms = q.phase_current_rms;
  m.harmonic_current = q.harmonic_current;
  m.current_thd = q.current_thd;
  m.current_tdd = q.current_tdd;
  m.rated_current = q.rated_current;
  m.harmonic_current_opp = q.harmonic_current_opp;
  m.harmonic_current_vs_opp = q.harmonic_current_vs_opp;
  m.stator_copper_loss = q.stator_copper_loss;
  m.stator_copper_fundamental = q.stator_copper_fundamental;
  m.stator_copper_harmonic = q.stator_copper_harmonic;
  m.secondary_copper_loss = q.secondary_copper_loss;
  m.secondary_copper_fundamental = q.secondary_copper_fundamental;
  m.secondary_copper_harmonic = q.secondary_copper_harmonic;
  m.harmonic_copper_loss = q.harmonic_copper_loss;
  m.inverter_loss = q.inverter_loss;
  m.total_loss = q.total_loss;
  m.mechanical_output_power = q.mechanical_output_power;
  m.efficiency = q.efficiency;
  m.min_speed = q.min_speed;
  m.max_reverse_excursion = q.max_reverse_excursion;
  m.null_reasons = q.null_reasons;
  if (result.energy.dc_input != 0) {
    m.energy_balance_residual = result.energy.residual() / result.energy.dc_input;
  } else {
    static const auto none = std::make_shared<const std::string>(
        "the run's models report no energy flows (the energy ledger is empty)");
    m.null_reasons.push_back({"energy_balance_residual", none});
  }
  m.largest_speed_error = s.max_any_error;
  m.machine = scenario.machine.type;
  null_empty_windows(scenario, s, m);
  judge_tracking(scenario, result, m);
  return m;
}

}  // namespace enmpc::sim
