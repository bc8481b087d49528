#pragma once
// Controller inputs recorded from a closed-loop run (Fig. 2: plant, inverter, flux estimator,
// ENMPC), so that benchmarks and tests can replay real states of the paper's experiments. The
// run is the one closed loop of closed_loop.hpp, with a probe on the ENMPC adapter.

#include <vector>

#include "enmpc/control/enmpc.hpp"
#include "scenario.hpp"

namespace enmpc::sim {

// What the controller saw at one instant k, and its own state just before deciding.
struct RecordedStep {
  EnmpcInput<double> input;
  double integral_error;  // E(k) of eq (14)
  SwitchIndex previous;   // u(k-1)
};

// The controller settings a scenario runs with; its models are the run's LIM (Table 2 in
// experiment()) and the two-level inverter at its vdc (400 V in experiment()).
EnmpcParams<double> controller_params(const Scenario& scenario);

// Runs `scenario` (ENMPC in double on the LIM and the two-level inverter) in closed loop as
// simulate() does and keeps every controller input, up to where the run stops. Replaying the
// inputs in order through a fresh controller with the same settings reproduces the run's
// decisions exactly (the controller is deterministic).
std::vector<RecordedStep> record_steps(const Scenario& scenario);

// The paper's two experiments (Section V): 0 -> 2 m/s and 0 -> 0.1 m/s, 1 s each, with the
// paper's objective (13) unless told otherwise, and switching weight P_j = pj.
Scenario experiment(double speed, int control_horizon,
                    CostFormulation formulation = CostFormulation::kPaper, double pj = 1);

// The state of the three-level NPC inverter with each leg at +1 where the recorded two-level
// state has 1 and at -1 where it has 0 (the same voltage, eq 9): how the recorded LIM states
// are replayed on the NPC inverter (`enmpc bench --converter npc3`, bench/).
SwitchIndex npc3_twin(SwitchIndex two_level);

}  // namespace enmpc::sim
