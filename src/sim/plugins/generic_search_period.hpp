#pragma once
// One control period of ENMPC (control/enmpc.hpp) on a plug-in's machine and converter inside
// its loop controller: the speed reference at the instants the search predicts, the decision
// held for the period, and the counters the loop reports. Shared by the PMSM and NPC plug-ins.

#include "enmpc/control/enmpc.hpp"
#include "sim/loop_controller.hpp"
#include "sim/profiles.hpp"

namespace enmpc::sim {

template <class Machine, class Converter>
class GenericSearchPeriod {
 public:
  using Search = Enmpc<Machine, Converter>;
  using Input = typename Search::Input;

  Search& search() { return search_; }

  // `input` holds the measured state, the converter's state and the load; w is filled here.
  SwitchingPattern<double> decide(Input& input, const PiecewiseLinearProfile& reference, double t,
                                  double Ts) {
    for (int i = 0; i < search_.reference_count(); ++i)
      input.w[i] = reference(t + search_.reference_time(i) * Ts);
    search_.step(input);
    return SwitchingPattern<double>::hold(search_.applied(), Ts);
  }

  LoopCounters counters() const {
    const StepCounters c = search_.counters();
    return {c.infeasible_steps, c.fault_steps, c.nodes, c.budget_exhausted_steps};
  }

 private:
  Search search_;
};

}  // namespace enmpc::sim
