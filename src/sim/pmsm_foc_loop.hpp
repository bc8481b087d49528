#pragma once
// FOC of the PMSM (control/pmsm_foc.hpp) as the simulator drives it: rotor angle from a position
// sensor, no flux estimator; the trace's flux-estimate columns are the stator flux
// PmsmMachine::flux() of the true state.

#include "enmpc/control/pmsm_foc.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "enmpc/model/pmsm_machine.hpp"
#include "loop_controller.hpp"
#include "profiles.hpp"

namespace enmpc::sim {

class PmsmFocLoop final
    : public BasicLoopController<PmsmMachine<double>, TwoLevelConverter<double>> {
 public:
  // `plant` computes what the drive's sensors see of the plant's state; `reference` outlives
  // the loop.
  PmsmFocLoop(const PmsmFocParams<double>& params, const PmsmMachine<double>& plant,
              const PiecewiseLinearProfile& reference)
      : plant_(plant), controller_(params), reference_(&reference) {}
  double period() const override { return controller_.carrier_period(); }
  SwitchingPattern<double> step(double t, const PmsmState<double>& x, double) override {
    flux_ = plant_.flux(x);
    return controller_.step({plant_.primary_current(x), x.omega_m, x.theta_e, (*reference_)(t)})
        .pattern;
  }
  void observe(const SwitchingPattern<double>&, const PmsmState<double>& x) override {
    flux_ = plant_.flux(x);
  }
  AlphaBeta<double> secondary_flux_estimate() const override { return flux_; }
  LoopCounters counters() const override {
    return {0, static_cast<long>(controller_.fault_steps()), 0, 0};
  }

 private:
  PmsmMachine<double> plant_;
  PmsmFoc<double> controller_;
  const PiecewiseLinearProfile* reference_;
  AlphaBeta<double> flux_{};
};

}  // namespace enmpc::sim
