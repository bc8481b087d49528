#pragma once
// A controller as the simulator drives it: every period() it sees the plant and decides the
// switching over the coming period. Adapters wrap the core controllers (ENMPC, DTC, FOC)
// together with whatever they estimate, so the loop in simulation.cpp is one for all.

#include <cstdint>
#include <memory>

#include "enmpc/inverter/switching_pattern.hpp"
#include "enmpc/model/lim_state.hpp"
#include "scenario.hpp"

namespace enmpc::sim {

struct LoopCounters {
  long infeasible_steps = 0;        // ENMPC: no sequence inside the limits
  long fault_steps = 0;             // steps given unusable input
  std::uint64_t nodes = 0;          // ENMPC: prediction steps spent in all
  long budget_exhausted_steps = 0;  // ENMPC anytime mode: the node budget ran out
  long solver_failures = 0;         // LMPC: QP solver failed, fallback voltage applied
};

class LoopController {
 public:
  virtual ~LoopController() = default;
  // Sampling period [s].
  virtual double period() const = 0;
  // Decides the switching over [t, t + period()) from the plant state `plant` at t (of which a
  // real drive measures currents and speed) and the load force at t.
  virtual SwitchingPattern<double> step(double t, const LimState<double>& plant, double load) = 0;
  // The plant was driven by `applied` and is now in state `plant`: update estimators.
  virtual void observe(const SwitchingPattern<double>& applied, const LimState<double>& plant) = 0;
  // Secondary-flux estimate at the present instant [Wb] (written to the trace).
  virtual AlphaBeta<double> secondary_flux_estimate() const = 0;
  virtual LoopCounters counters() const = 0;
};

// The controller a scenario names, set up for it (a validated scenario).
std::unique_ptr<LoopController> make_loop_controller(const Scenario& scenario);

}  // namespace enmpc::sim
