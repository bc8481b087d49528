#pragma once
// A controller as the closed loop drives it: every period() it sees the plant and decides the
// switching over the coming period. Adapters wrap the core controllers (ENMPC, DTC, FOC, LMPC)
// together with whatever they estimate, so the loop of closed_loop.hpp is one for all. The
// interface is templated on the Machine x Converter pair the loop simulates; LoopController is
// the paper's pair, the LIM on the two-level inverter.

#include <cstdint>
#include <memory>

#include "enmpc/inverter/switching_pattern.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "enmpc/model/lim_machine.hpp"

namespace enmpc::sim {

struct LoopCounters {
  long infeasible_steps = 0;        // ENMPC: no sequence inside the limits
  long fault_steps = 0;             // steps given unusable input
  std::uint64_t nodes = 0;          // ENMPC: prediction steps spent in all
  long budget_exhausted_steps = 0;  // ENMPC anytime mode: the node budget ran out
  long solver_failures = 0;         // LMPC: QP solver failed, fallback applied
};

template <Machine M, Converter C>
class BasicLoopController {
 public:
  using MachineState = typename M::State;
  using ConverterState = typename C::State;
  virtual ~BasicLoopController() = default;
  // Sampling period [s].
  virtual double period() const = 0;
  // The converter's own state at t (a neutral-point voltage), given just before step(); a
  // controller that does not use it (every two-level one) need not override this.
  virtual void sense_converter(const ConverterState&) {}
  // Decides the switching over [t, t + period()) from the plant state `plant` at t (of which a
  // real drive measures currents and speed) and the load at t.
  virtual SwitchingPattern<double> step(double t, const MachineState& plant, double load) = 0;
  // The plant was driven by `applied` and is now in state `plant`: update estimators.
  virtual void observe(const SwitchingPattern<double>& applied, const MachineState& plant) = 0;
  // Estimate of the machine's flux (Machine::flux) at the present instant [Wb], for the trace.
  virtual AlphaBeta<double> secondary_flux_estimate() const = 0;
  virtual LoopCounters counters() const = 0;
};

using LoopController = BasicLoopController<LimMachine<double>, TwoLevelConverter<double>>;

}  // namespace enmpc::sim
