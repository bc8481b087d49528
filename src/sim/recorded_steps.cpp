#include "recorded_steps.hpp"

#include <memory>

#include "closed_loop.hpp"
#include "enmpc/inverter/npc3_converter.hpp"
#include "enmpc_loop.hpp"

namespace enmpc::sim {
namespace {

class Recorder final : public EnmpcInputProbe<double> {
 public:
  explicit Recorder(std::vector<RecordedStep>& steps) : steps_(steps) {}
  void before_step(const EnmpcInput<double>& input, double integral_error,
                   SwitchIndex previous) override {
    steps_.push_back({input, integral_error, previous});
  }

 private:
  std::vector<RecordedStep>& steps_;
};

}  // namespace

EnmpcParams<double> controller_params(const Scenario& scenario) {
  EnmpcParams<double> params = scenario.controller;
  params.current_weight = scenario.current_weight;
  return params;
}

std::vector<RecordedStep> record_steps(const Scenario& scenario) {
  std::vector<RecordedStep> recorded;
  const long steps = step_count(scenario);
  recorded.reserve(static_cast<std::size_t>(steps));
  Recorder recorder(recorded);
  auto controller = std::make_unique<EnmpcLoop>(scenario);
  controller->set_probe(&recorder);
  LimClosedLoop loop = make_lim_closed_loop(scenario, std::move(controller));
  for (long k = 0; k < steps; ++k)
    if (loop.step().failed) break;
  return recorded;
}

Scenario experiment(double speed, int control_horizon, CostFormulation formulation, double pj) {
  Scenario s;
  s.reference = ramp_then_hold(speed, 0.2);
  s.controller.control_horizon = control_horizon;
  if (formulation == CostFormulation::kTradeoff)
    s.controller.objective = TradeoffObjective<double>{};
  s.controller.P.fill(pj);
  set_default_schedule(s.controller);
  return s;
}

SwitchIndex npc3_twin(SwitchIndex two_level) {
  const SwitchVector s = kSwitchStates[two_level < kSwitchStateCount ? two_level : kZeroLow];
  return npc3_index({static_cast<std::int8_t>(2 * s.u1 - 1), static_cast<std::int8_t>(2 * s.u2 - 1),
                     static_cast<std::int8_t>(2 * s.u3 - 1)});
}

}  // namespace enmpc::sim
