#pragma once
// The LIM's controllers (ENMPC, DTC, FOC, LMPC: make_loop_controller) on a plant of another
// machine whose state is the LIM's (i_s, lambda_r, v): the LIM with end effects, the rotary
// induction machine read in LIM units. The controller sees what it would see on the LIM; only
// the plant differs.

#include <memory>
#include <type_traits>
#include <utility>

#include "enmpc/inverter/two_level_converter.hpp"
#include "loop_controller.hpp"

namespace enmpc::sim {

template <Machine M>
requires std::is_same_v<typename M::State, LimState<double>>
class LimStructuredController final : public BasicLoopController<M, TwoLevelConverter<double>> {
 public:
  explicit LimStructuredController(std::unique_ptr<LoopController> lim) : lim_(std::move(lim)) {}
  double period() const override { return lim_->period(); }
  SwitchingPattern<double> step(double t, const LimState<double>& plant, double load) override {
    return lim_->step(t, plant, load);
  }
  void observe(const SwitchingPattern<double>& applied, const LimState<double>& plant) override {
    lim_->observe(applied, plant);
  }
  AlphaBeta<double> secondary_flux_estimate() const override {
    return lim_->secondary_flux_estimate();
  }
  LoopCounters counters() const override { return lim_->counters(); }

 private:
  std::unique_ptr<LoopController> lim_;
};

}  // namespace enmpc::sim
