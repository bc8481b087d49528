#pragma once
// A core controller (control/controller.hpp) in the loop of Fig. 2, on machine M and converter
// C: what the drive measures of the plant, in the controller's arithmetic, with its flux
// replaced by the run's estimate where the controller predicts from one; the reference at the
// instants the controller reads; its decision's pattern applied on the plant's clock. Beside it
// runs the run's flux observer (flux_observer.hpp), for the trace and, where asked, for the
// controller. The one adapter of every core controller's plug-in (LMPC, whose QP solver lives
// in the simulator, has its own).

#include <array>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "enmpc/control/controller.hpp"
#include "flux_observer.hpp"
#include "loop_controller.hpp"
#include "profiles.hpp"

namespace enmpc::sim {

// Sees what the controller is given at each step, just before it decides (recorded_steps.hpp
// keeps it for replays).
template <class Ctrl>
class StepProbe {
 public:
  virtual ~StepProbe() = default;
  virtual void before_step(const typename Ctrl::Input& input, const Ctrl& controller) = 0;
};

template <Machine M, Converter C, Controller Ctrl>
class ControllerLoop final : public BasicLoopController<M, C> {
  using Scalar = typename Ctrl::Scalar;
  using Input = typename Ctrl::Input;
  using MeasuredState = decltype(Input::measured);
  using MeasuredConverter = decltype(Input::converter);
  using Observer = FluxObserver<M, C, Scalar>;

 public:
  // `controller` configured; `observer` the run's flux observer; `reference` outlives the loop.
  ControllerLoop(Ctrl controller, Observer observer,
                 const PiecewiseLinearProfile& reference)
      : controller_(std::move(controller)),
        observer_(std::move(observer)),
        reference_(&reference),
        period_(double(controller_.period())) {}
  // The period on the plant's clock where the controller's arithmetic would round it (float).
  ControllerLoop(Ctrl controller, Observer observer,
                 const PiecewiseLinearProfile& reference, double period)
      : ControllerLoop(std::move(controller), std::move(observer), reference) {
    period_ = period;
  }

  double period() const override { return period_; }
  void sense_converter(const typename C::State& state) override { converter_ = state; }
  SwitchingPattern<double> step(double t, const typename M::State& plant, double load) override {
    // Measurements and references reach the controller rounded to its arithmetic.
    Input input;
    input.measured = in_scalar<MeasuredState>(plant);
    observer_.substitute(input.measured);
    input.converter = converter_in_scalar(converter_);
    input.load = Scalar(load);
    for (int i = 0; i < controller_.reference_count(); ++i)
      input.w[i] = Scalar((*reference_)(t + controller_.reference_time(i) * period_));
    if (probe_) probe_->before_step(input, controller_);
    return on_plant_clock(controller_.step(input).pattern);
  }
  void observe(const SwitchingPattern<double>& applied, const typename M::State& plant) override {
    observer_.observe(applied, converter_, plant);
  }
  AlphaBeta<double> secondary_flux_estimate() const override { return observer_.flux(); }
  LoopCounters counters() const override {
    const StepCounters c = controller_.counters();
    return {c.infeasible_steps, c.fault_steps, c.nodes, c.budget_exhausted_steps};
  }

  const Ctrl& controller() const { return controller_; }
  // `probe` (not owned; nullptr for none) sees every step's input.
  void set_probe(StepProbe<Ctrl>* probe) { probe_ = probe; }

 private:
  template <class To, class From>
  static To in_scalar(const From& x) {
    if constexpr (std::is_same_v<To, From>) {
      return x;
    } else {
      const auto values = x.to_array();
      std::array<typename std::remove_cvref_t<decltype(To{}.to_array())>::value_type,
                 values.size()>
          cast{};
      for (std::size_t i = 0; i < values.size(); ++i)
        cast[i] = static_cast<typename decltype(cast)::value_type>(values[i]);
      return To::from_array(cast);
    }
  }
  static MeasuredConverter converter_in_scalar(const typename C::State& s) {
    if constexpr (std::is_same_v<MeasuredConverter, typename C::State>) {
      return s;
    } else {
      return {};  // a converter state of another arithmetic: the stiff two-level link's empty one
    }
  }
  // A pattern in the controller's arithmetic on the plant's clock: a held state lasts the
  // period exactly (a float period would not be the plant's), a PWM pattern keeps its segments.
  SwitchingPattern<double> on_plant_clock(const SwitchingPattern<Scalar>& p) const {
    if constexpr (std::is_same_v<Scalar, double>) {
      return p;
    } else {
      if (p.count == 1) return SwitchingPattern<double>::hold(p.segments[0].state, period_);
      SwitchingPattern<double> q;
      q.count = p.count;
      for (int i = 0; i < p.count; ++i)
        q.segments[i] = {p.segments[i].state, double(p.segments[i].duration)};
      return q;
    }
  }

  Ctrl controller_;
  Observer observer_;
  const PiecewiseLinearProfile* reference_;
  double period_;
  typename C::State converter_{};
  StepProbe<Ctrl>* probe_ = nullptr;
};

}  // namespace enmpc::sim
