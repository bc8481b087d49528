#pragma once
// One control period of the generic exact search (control/generic_enmpc.hpp) inside a plug-in's
// loop controller: the speed reference at the instants the search predicts, the decision held
// for the period, and the counters the loop reports. Shared by the PMSM and NPC plug-ins.

#include <cstdint>

#include "enmpc/control/generic_enmpc.hpp"
#include "sim/loop_controller.hpp"
#include "sim/profiles.hpp"

namespace enmpc::sim {

template <class Machine, class Converter>
class GenericSearchPeriod {
 public:
  using Search = GenericEnmpc<Machine, Converter>;
  using Input = GenericEnmpcInput<Machine, Converter>;

  Search& search() { return search_; }

  // `input` holds the measured state, the converter's state and the load; w is filled here.
  SwitchingPattern<double> decide(Input& input, const PiecewiseLinearProfile& reference, double t,
                                  double Ts) {
    for (int i = 0; i < search_.reference_count(); ++i)
      input.w[i] = reference(t + search_.reference_time(i) * Ts);
    const EnmpcDecision<double> d = search_.step(input);
    nodes_ += d.nodes;
    budget_exhausted_ += d.budget_exhausted;
    return SwitchingPattern<double>::hold(search_.applied(), Ts);
  }

  LoopCounters counters() const {
    return {static_cast<long>(search_.infeasible_steps()), static_cast<long>(search_.fault_steps()),
            nodes_, budget_exhausted_};
  }

 private:
  Search search_;
  std::uint64_t nodes_ = 0;
  long budget_exhausted_ = 0;
};

}  // namespace enmpc::sim
