#pragma once
// The closed loop of Fig. 2: plant, inverter, flux estimator and ENMPC, sampled every Ts.

#include <cstdint>
#include <string>

#include "drive_quality.hpp"
#include "energy_ledger.hpp"
#include "run_statistics.hpp"
#include "scenario.hpp"
#include "trace_sink.hpp"

namespace enmpc::sim {

struct SimulationResult {
  // The figures of docs/metrics.md, accumulated row by row (the rows themselves went to the
  // sink, if any: memory does not grow with the duration).
  RunStatistics statistics;
  DriveQuality drive_quality;       // over the steady window, from every plant sub-step point
  EnergyLedger energy;              // the whole run's energy (energy_ledger.hpp)
  long leg_transitions = 0;         // sum over the 3 legs of position changes (Table 1 count)
  long state_changes = 0;           // periods whose switch state differs from the previous one
  double peak_flux = 0.0;           // largest |lambda_r| at any plant sub-step [Wb]
  double peak_current = 0.0;        // largest |i_s| at any plant sub-step [A]
  double peak_neutral_point = 0.0;  // largest |v_np| at any sub-step [V] (NPC; 0 without)
  long constraint_violations = 0;   // periods in which the plant exceeded a limit
  long infeasible_steps = 0;        // controller steps with no sequence inside the limits
  long fault_steps = 0;             // controller steps given unusable input
  std::uint64_t nodes = 0;          // prediction steps spent by the controller in all
  long budget_exhausted_steps = 0;  // ENMPC steps cut short by the node budget
  long solver_failures = 0;         // LMPC steps whose QP solver failed (fallback applied)
  bool failed = false;              // the plant state became non-finite or diverged
  std::string failure;              // why, with the time
};

// Runs a validated scenario (see validate()), handing each control step's row to `sink` (if
// any) as it is produced.
SimulationResult simulate(const Scenario& scenario, TraceSink* sink = nullptr);

}  // namespace enmpc::sim
