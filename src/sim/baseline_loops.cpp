#include "baseline_loops.hpp"

namespace enmpc::sim {
namespace {

DtcParams<double> dtc_params(const Scenario& s) {
  DtcParams<double> p = s.dtc;
  p.vdc = s.vdc;  // the controller knows the DC link
  return p;
}

FocParams<double> foc_params(const Scenario& s) {
  FocParams<double> p = s.foc;
  p.vdc = s.vdc;
  return p;
}

}  // namespace

DtcLoop::DtcLoop(const Scenario& scenario)
    : controller_(dtc_params(scenario)),
      reference_(scenario.reference),
      estimator_(scenario.flux_estimator, scenario.dtc.model, scenario.dtc.Ts, scenario.vdc,
                 scenario.flux_crossover) {}

SwitchingPattern<double> DtcLoop::step(double t, const LimState<double>& plant, double) {
  // DTC measures currents and speed; it integrates its own primary flux (eq 15).
  const DtcDecision<double> d =
      controller_.step({{plant.i_alpha, plant.i_beta}, plant.v, reference_(t)});
  return SwitchingPattern<double>::hold(d.switch_state, controller_.params().Ts);
}

FocLoop::FocLoop(const Scenario& scenario)
    : controller_(foc_params(scenario)),
      reference_(scenario.reference),
      estimator_(scenario.flux_estimator, scenario.foc.model, scenario.foc.carrier_period(),
                 scenario.vdc, scenario.flux_crossover) {}

SwitchingPattern<double> FocLoop::step(double t, const LimState<double>& plant, double) {
  return controller_.step({{plant.i_alpha, plant.i_beta}, plant.v, reference_(t)}).pattern;
}

}  // namespace enmpc::sim
