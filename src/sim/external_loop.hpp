#pragma once
// The closed loop of a run's machine and converter (closed_loop.hpp) driven by switch states
// given from outside, one control period at a time: what Python's enmpc.Plant steps with a
// controller written in Python. The plant, its sub-steps, the reference, the load profile and
// the limits are the run's; the period is the run's controller's.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "scenario.hpp"

namespace enmpc::sim {

class ExternalLoop {
 public:
  virtual ~ExternalLoop() = default;
  virtual double period() const = 0;   // [s]
  virtual double time() const = 0;     // t of the next period's start [s]
  virtual int switch_states() const = 0;  // the converter's: 8 or 27
  // The machine's state, then the converter's own, by name in the machine's units.
  virtual std::vector<std::pair<std::string, double>> state() const = 0;
  // Holds switch state `u` (0..switch_states()-1) over one period under the run's load; "" or
  // why the plant failed (non-finite, diverged), after which the loop does not advance.
  virtual std::string advance(int u) = 0;
};

// The loop of a validated run (its machine, converter and limits; its controller's period).
std::unique_ptr<ExternalLoop> make_external_loop(const Scenario& scenario);

}  // namespace enmpc::sim
