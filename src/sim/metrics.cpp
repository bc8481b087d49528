#include "metrics.hpp"

#include "plugin_registry.hpp"

#include <cmath>

namespace enmpc::sim {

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
  m.tracking = !(result.leg_transitions == 0 && s.max_any_error > scenario.settle_band);
  return m;
}

}  // namespace enmpc::sim
