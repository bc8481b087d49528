#pragma once
// The closed loop of Fig. 2: plant, inverter, flux estimator and ENMPC, sampled every Ts.

#include <cstdint>
#include <string>
#include <vector>

#include <array>

#include "enmpc/inverter/switch_state.hpp"
#include "scenario.hpp"

namespace enmpc::sim {

// One control step k: plant state at t = k Tc, switching applied over [t, t+Tc), load at t.
struct TraceRow {
  double t;                      // [s]
  double w;                      // speed reference [m/s]
  LimState<double> x;            // true plant state
  AlphaBeta<double> lambda_est;  // secondary-flux estimate at t [Wb]
  // Fraction of the period each leg spends up (u_i = 1): the switch state itself (0 or 1) for
  // ENMPC and DTC, the duty cycle for PWM.
  std::array<double, 3> u;
  int transitions;  // leg transitions during [t, t+Tc), including the one entering the period
  double F_e;       // electromagnetic force [N] (eq 6)
  double F_L;       // load force [N]
};

struct SimulationResult {
  std::vector<TraceRow> rows;
  std::vector<std::int64_t> controller_ns;  // wall time of each controller step [ns]
  long leg_transitions = 0;         // sum over the 3 legs of position changes (Table 1 count)
  long state_changes = 0;           // periods whose switch state differs from the previous one
  double peak_flux = 0.0;           // largest |lambda_r| at any plant sub-step [Wb]
  double peak_current = 0.0;        // largest |i_s| at any plant sub-step [A]
  long constraint_violations = 0;   // periods in which the plant exceeded a limit
  long infeasible_steps = 0;        // controller steps with no sequence inside the limits
  long fault_steps = 0;             // controller steps given unusable input
  std::uint64_t nodes = 0;          // prediction steps spent by the controller in all
  long budget_exhausted_steps = 0;  // ENMPC steps cut short by the node budget
  long solver_failures = 0;         // LMPC steps whose QP solver failed (fallback applied)
  bool failed = false;              // the plant state became non-finite or diverged
  std::string failure;              // why, with the time
};

// Runs a validated scenario (see validate()).
SimulationResult simulate(const Scenario& scenario);

}  // namespace enmpc::sim
