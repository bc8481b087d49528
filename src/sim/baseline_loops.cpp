#include "baseline_loops.hpp"

namespace enmpc::sim {
namespace {

// The controller knows the DC link: the scenario's Vdc overrides the one in its settings.
Dtc<double> configured(const DtcParams<double>& settings, double vdc) {
  DtcParams<double> p = settings;
  p.vdc = vdc;
  return Dtc<double>(p);
}

Foc<double> configured(const FocParams<double>& settings, double vdc) {
  FocParams<double> p = settings;
  p.vdc = vdc;
  return Foc<double>(p);
}

const DtcParams<double>& settings_of(const Scenario& s, const Dtc<double>*) {
  return s.dtc;
}
const FocParams<double>& settings_of(const Scenario& s, const Foc<double>*) {
  return s.foc;
}

double period_of(const DtcParams<double>& p) {
  return p.Ts;
}
double period_of(const FocParams<double>& p) {
  return p.carrier_period();
}

// DTC decides one switch state held over its period; FOC a PWM pattern.
SwitchingPattern<double> pattern_of(const DtcDecision<double>& d, double period) {
  return SwitchingPattern<double>::hold(d.switch_state, period);
}
SwitchingPattern<double> pattern_of(const FocDecision<double>& d, double) {
  return d.pattern;
}

}  // namespace

template <typename Controller>
BaselineLoop<Controller>::BaselineLoop(const Scenario& scenario)
    : controller_(configured(settings_of(scenario, &controller_), scenario.vdc)),
      period_(period_of(settings_of(scenario, &controller_))),
      reference_(scenario.reference),
      estimator_(scenario.flux_estimator, settings_of(scenario, &controller_).model, period_,
                 scenario.vdc, scenario.flux_crossover) {}

template <typename Controller>
SwitchingPattern<double> BaselineLoop<Controller>::step(double t, const LimState<double>& plant,
                                                        double) {
  // Both measure currents and speed only; DTC integrates its own primary flux (eq 15).
  return pattern_of(controller_.step({{plant.i_alpha, plant.i_beta}, plant.v, reference_(t)}),
                    period_);
}

template class BaselineLoop<Dtc<double>>;
template class BaselineLoop<Foc<double>>;

}  // namespace enmpc::sim
