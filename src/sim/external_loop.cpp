#include "external_loop.hpp"

#include "controller_table.hpp"
#include "controllers/controller_plugin.hpp"

namespace enmpc::sim {
namespace {

// The controller of an external loop: the switch state given for the coming period, held.
template <Machine M, Converter C>
class HeldController final : public BasicLoopController<M, C> {
 public:
  explicit HeldController(double period) : period_(period) {}
  void hold(SwitchIndex u) { u_ = u; }
  double period() const override { return period_; }
  SwitchingPattern<double> step(double, const typename M::State&, double) override {
    return SwitchingPattern<double>::hold(u_, period_);
  }
  void observe(const SwitchingPattern<double>&, const typename M::State&) override {}
  AlphaBeta<double> secondary_flux_estimate() const override { return {}; }
  LoopCounters counters() const override { return {}; }

 private:
  double period_;
  SwitchIndex u_ = C::kInitialState;
};

template <class MP, class CP>
class PairLoop final : public ExternalLoop {
  using M = typename MP::Model;
  using C = typename CP::Model;

 public:
  explicit PairLoop(const Scenario& s)
      : scenario_(s),
        loop_(MP::model(plant_parameters<MP>(scenario_)), CP::model(CP::parameters(scenario_)),
              std::make_unique<HeldController<M, C>>(control_period(scenario_)), scenario_),
        controller_(static_cast<HeldController<M, C>&>(loop_.controller())) {}
  double period() const override { return loop_.period(); }
  double time() const override { return static_cast<double>(loop_.steps_done()) * period(); }
  int switch_states() const override { return C::kStateCount; }
  std::vector<std::pair<std::string, double>> state() const override {
    std::vector<std::pair<std::string, double>> named;
    const auto values = loop_.plant().to_array();
    for (std::size_t i = 0; i < values.size(); ++i)
      named.emplace_back(MP::kStateNames[i], double(values[i]));
    for (auto& entry : CP::state_values(loop_.converter_state())) named.push_back(entry);
    return named;
  }
  std::string advance(int u) override {
    if (!failure_.empty()) return failure_;
    controller_.hold(static_cast<SwitchIndex>(u));
    const StepOutcome& outcome = loop_.step();
    if (outcome.failed) failure_ = outcome.failure;
    return failure_;
  }

 private:
  Scenario scenario_;  // the loop reads its profiles: it lives as long as the loop
  ClosedLoop<M, C> loop_;
  HeldController<M, C>& controller_;
  std::string failure_;
};

}  // namespace

std::unique_ptr<ExternalLoop> make_external_loop(const Scenario& scenario) {
  return with_pair(
      scenario,
      [&]<class MP, class CP>() -> std::unique_ptr<ExternalLoop> {
        return std::make_unique<PairLoop<MP, CP>>(scenario);
      },
      [] { return std::unique_ptr<ExternalLoop>(); });
}

}  // namespace enmpc::sim
