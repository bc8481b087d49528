#pragma once
// The long-horizon current FCS-MPC of a run (controllers/fcs_mpc.cpp) outside the plug-in
// table: its resolved settings, and its inputs recorded over a closed-loop run so that
// benchmarks and tests replay real states of an experiment.

#include <vector>

#include "enmpc/control/fcs_mpc.hpp"
#include "scenario.hpp"

namespace enmpc::sim {

// The settings a scenario's FCS-MPC runs with (its controller table, type "fcs-mpc").
FcsMpcParams<double> fcs_mpc_params(const Scenario& scenario);

// Runs `scenario` (FCS-MPC on the LIM and the two-level inverter) in closed loop as simulate()
// does and keeps every controller input, up to where the run stops. Replaying them in order
// through a fresh FcsMpc with fcs_mpc_params(scenario) reproduces the run's decisions.
std::vector<LimMeasurement<double>> record_fcs_mpc_inputs(const Scenario& scenario);

}  // namespace enmpc::sim
