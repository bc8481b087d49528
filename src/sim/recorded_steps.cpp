#include "recorded_steps.hpp"

#include <memory>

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
  return enmpc_settings(scenario).params;
}

std::vector<RecordedStep> record_steps(const Scenario& scenario) {
  std::vector<RecordedStep> recorded;
  const long steps = step_count(scenario);
  recorded.reserve(static_cast<std::size_t>(steps));
  Recorder recorder(recorded);
  LimClosedLoop loop = make_lim_enmpc_loop(scenario, &recorder);
  for (long k = 0; k < steps; ++k)
    if (loop.step().failed) break;
  return recorded;
}

Scenario experiment(double speed, int control_horizon, CostFormulation formulation, double pj) {
  Scenario s;
  s.reference = ramp_then_hold(speed, 0.2);
  s.controller.set("formulation", formulation == CostFormulation::kTradeoff ? "tradeoff" : "paper");
  s.controller.set("nu", static_cast<double>(control_horizon));
  s.controller.set("pj", pj);
  return s;
}

}  // namespace enmpc::sim
