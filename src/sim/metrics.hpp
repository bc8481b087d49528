#pragma once
// Figures of merit of one run (definitions in docs/metrics.md).

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "drive_quality.hpp"
#include "scenario.hpp"
#include "simulation.hpp"

namespace enmpc::sim {

struct Metrics {
  double simulated_time = 0;       // [s]
  double transitions_per_s = 0;    // leg position changes summed over the 3 legs, per second
  double state_changes_per_s = 0;  // switch-state changes per second (any number of legs)
  double device_switching_hz = 0;  // on-off cycles per second of one device, on average
  double rms_speed_error = 0;      // after the reference stops changing [m/s]
  double max_speed_error = 0;      // after the reference stops changing [m/s]
  double evaluation_start = 0;     // where the two errors above start [s]
  double settle_band = 0;          // half-width of the settling band [m/s]
  double settling_time_start = 0;  // [s] from t = 0; NaN (kNever) if never settled
  double settling_time_load = 0;   // [s] after the first load step; NaN if never; 0 if no step
  double max_flux = 0;             // [Wb]
  double max_current = 0;          // [A]
  // Largest |v_np| of a converter with a neutral point [V]; NaN (null) without one.
  double max_neutral_point_voltage = std::numeric_limits<double>::quiet_NaN();
  double max_flux_estimate_error = 0;  // largest |lambda_r estimate - true lambda_r| [Wb]
  long constraint_violations = 0;
  long infeasible_steps = 0;
  long fault_steps = 0;
  long budget_exhausted_steps = 0;  // ENMPC steps cut short by the node budget
  long solver_failures = 0;         // LMPC steps whose QP solver failed (fallback applied)
  double nodes_per_step = 0;
  double ripple_rms = 0;          // [m/s] (docs/metrics.md)
  double load_dip = 0;            // [m/s]
  double load_recovery_time = 0;  // [s]; NaN (kNever) if not recovered within 0.25 s
  // The same over the whole trajectory, between the control instants too (docs/metrics.md);
  // NaN (null in summary.json) when their window holds no control period.
  double rms_speed_error_continuous = std::numeric_limits<double>::quiet_NaN();  // [m/s]
  double ripple_rms_continuous = std::numeric_limits<double>::quiet_NaN();       // [m/s]
  double load_dip_continuous = std::numeric_limits<double>::quiet_NaN();         // [m/s]
  // rms of the primary current's magnitude |i_s| over rms_speed_error's window, between the
  // instants too [A]; NaN when the window is empty.
  double rms_current = std::numeric_limits<double>::quiet_NaN();
  // Drive quality over the steady window and the run's travel (drive_quality.hpp,
  // docs/metrics.md "Drive quality"); NaN (null) with the reason in null_reasons.
  double steady_from = std::numeric_limits<double>::quiet_NaN();
  double steady_until = std::numeric_limits<double>::quiet_NaN();
  double electrical_periods = std::numeric_limits<double>::quiet_NaN();
  double fundamental_frequency = std::numeric_limits<double>::quiet_NaN();
  double modulation_index = std::numeric_limits<double>::quiet_NaN();
  double steady_switching_hz = std::numeric_limits<double>::quiet_NaN();
  double pulse_number = std::numeric_limits<double>::quiet_NaN();
  double fundamental_current = std::numeric_limits<double>::quiet_NaN();
  double phase_current_rms = std::numeric_limits<double>::quiet_NaN();
  double harmonic_current = std::numeric_limits<double>::quiet_NaN();
  double current_thd = std::numeric_limits<double>::quiet_NaN();
  double current_tdd = std::numeric_limits<double>::quiet_NaN();
  double rated_current = std::numeric_limits<double>::quiet_NaN();
  double stator_copper_loss = std::numeric_limits<double>::quiet_NaN();
  double stator_copper_fundamental = std::numeric_limits<double>::quiet_NaN();
  double stator_copper_harmonic = std::numeric_limits<double>::quiet_NaN();
  double secondary_copper_loss = std::numeric_limits<double>::quiet_NaN();
  double secondary_copper_fundamental = std::numeric_limits<double>::quiet_NaN();
  double secondary_copper_harmonic = std::numeric_limits<double>::quiet_NaN();
  double harmonic_copper_loss = std::numeric_limits<double>::quiet_NaN();
  double inverter_loss = std::numeric_limits<double>::quiet_NaN();
  double total_loss = std::numeric_limits<double>::quiet_NaN();
  double mechanical_output_power = std::numeric_limits<double>::quiet_NaN();
  double efficiency = std::numeric_limits<double>::quiet_NaN();
  double min_speed = std::numeric_limits<double>::quiet_NaN();
  double max_reverse_excursion = std::numeric_limits<double>::quiet_NaN();
  // The optimal pulse pattern's harmonic current at the run's m, f1 and N [A], and
  // harmonic_current over it (docs/opp.md).
  double harmonic_current_opp = std::numeric_limits<double>::quiet_NaN();
  // The whole run's energy balance: (DC input - losses - stored-energy changes - mechanical
  // work) / DC input (docs/model.md); NaN when the models report no energy flows.
  double energy_balance_residual = std::numeric_limits<double>::quiet_NaN();
  double harmonic_current_vs_opp = std::numeric_limits<double>::quiet_NaN();
  // (metric key, why it is null) for the keys above that are; a null key without an entry
  // takes its metric row's null_reason (metric_table.hpp).
  std::vector<NullReason> null_reasons;
  double largest_speed_error = 0;  // max |v - w| over the whole run, ramp included [m/s]
  // The run's machine type (machine.type): the units and words of the reports follow it.
  std::string machine = "lim";
  // The band and reverse-travel limit `tracking` was judged against [speed unit], [position unit].
  double tracking_band = 0;
  double reverse_travel_max = 0;
  // True when the inverter never switched although the speed error left the settling band:
  // the controller did nothing (Ts too short, Vdc or the limits out of reach).
  bool inverter_idle = false;
  // The run followed its reference (docs/metrics.md "Tracking"): the inverter switched, |v - w|
  // stayed within +-tracking_band over the evaluation window and the mover got no further than
  // reverse_travel_max behind its start. False and null in summary.json (an entry in
  // null_reasons) when the evaluation window is empty; tracking_reason says why it is false.
  bool tracking = true;
  std::string tracking_reason;
  TimingStats controller_ns;  // mean and max exact, p50 and p99 to 0.1 % (duration_histogram.hpp)
};

// From the statistics simulate() accumulated: no pass over the trace, any duration.
Metrics compute_metrics(const Scenario& scenario, const SimulationResult& result);

}  // namespace enmpc::sim
