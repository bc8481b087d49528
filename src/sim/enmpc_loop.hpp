#pragma once
// ENMPC with its flux estimator as the simulator drives it: the fast search (objective 13,
// Algorithm 1) on any machine whose state is the LIM's, in the controller's arithmetic Scalar
// (double, or float as on a microcontroller) on the double plant; and the generic exact search
// on any machine x converter (enmpc_generic_loop.hpp).

#include <type_traits>

#include "enmpc/control/enmpc.hpp"
#include "closed_loop.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "flux_estimator.hpp"
#include "loop_controller.hpp"
#include "precision.hpp"
#include "profiles.hpp"
#include "scenario.hpp"

namespace enmpc::sim {

// What an ENMPC run resolves (controllers/enmpc.cpp): its parameters with the machine's model
// (LIM family), the run's vdc and limits; the weights of the terms only some pairs have; where
// its flux comes from; its arithmetic.
struct EnmpcSettings {
  EnmpcParams<double> params;
  double neutral_point_weight = 100;  // Q_np [1/V^2] of a converter with a neutral point
  FluxSource flux_source = FluxSource::kEstimated;
  EstimatorSettings estimator;
  ControllerPrecision precision = ControllerPrecision::kDouble;
};

// The resolved settings of a run's ENMPC (a validated run whose controller is ENMPC).
EnmpcSettings enmpc_settings(const Scenario& scenario);

// Sees what the controller is given at each step, just before it decides (recorded_steps.hpp
// keeps it for replays): its input, its E(k) of eq (14) and u(k-1).
template <typename Scalar>
class EnmpcInputProbe {
 public:
  virtual ~EnmpcInputProbe() = default;
  virtual void before_step(const EnmpcInput<Scalar>& input, Scalar integral_error,
                           SwitchIndex previous) = 0;
};

template <typename Scalar, Machine M = LimMachine<double>>
requires std::is_same_v<typename M::State, LimState<double>>
class BasicEnmpcLoop final : public BasicLoopController<M, TwoLevelConverter<double>> {
 public:
  // `reference` outlives the loop.
  BasicEnmpcLoop(const EnmpcSettings& settings, const PiecewiseLinearProfile& reference);
  double period() const override { return period_; }
  SwitchingPattern<double> step(double t, const LimState<double>& plant, double load) override;
  void observe(const SwitchingPattern<double>& applied, const LimState<double>& plant) override;
  AlphaBeta<double> secondary_flux_estimate() const override;
  LoopCounters counters() const override;
  // `probe` (not owned; nullptr for none) sees every step's input.
  void set_probe(EnmpcInputProbe<Scalar>* probe) { probe_ = probe; }

 private:
  Enmpc<Scalar> controller_;
  double period_;  // Ts [s] as the run gives it (the plant's clock stays double)
  const PiecewiseLinearProfile* reference_;
  FluxSource flux_source_;
  BasicFluxEstimator<Scalar> estimator_;
  std::uint64_t nodes_ = 0;
  EnmpcInputProbe<Scalar>* probe_ = nullptr;
};


template <typename Scalar, Machine M>
requires std::is_same_v<typename M::State, LimState<double>>
BasicEnmpcLoop<Scalar, M>::BasicEnmpcLoop(const EnmpcSettings& settings,
                                          const PiecewiseLinearProfile& reference)
    : period_(settings.params.Ts),
      reference_(&reference),
      flux_source_(settings.flux_source),
      estimator_(settings.estimator, settings.params.model, settings.params.Ts,
                 settings.params.vdc) {
  controller_.configure(with_scalar<Scalar>(settings.params));
}

template <typename Scalar, Machine M>
requires std::is_same_v<typename M::State, LimState<double>>
SwitchingPattern<double> BasicEnmpcLoop<Scalar, M>::step(double t, const LimState<double>& plant,
                                                         double load) {
  // Measurements and references reach the controller rounded to its arithmetic.
  EnmpcInput<Scalar> input;
  input.measured = {Scalar(plant.i_alpha), Scalar(plant.i_beta), Scalar(plant.lambda_alpha),
                    Scalar(plant.lambda_beta), Scalar(plant.v)};
  if (flux_source_ == FluxSource::kEstimated) {
    const AlphaBeta<Scalar> flux = estimator_.secondary_flux();
    input.measured.lambda_alpha = flux.alpha;
    input.measured.lambda_beta = flux.beta;
  }
  input.load_force = Scalar(load);
  for (int i = 0; i < controller_.reference_count(); ++i)
    input.w[i] = Scalar((*reference_)(t + controller_.reference_time(i) * period_));
  if (probe_) probe_->before_step(input, controller_.integral_error(), controller_.applied());
  nodes_ += controller_.step(input).nodes;
  return SwitchingPattern<double>::hold(controller_.applied(), period_);
}

template <typename Scalar, Machine M>
requires std::is_same_v<typename M::State, LimState<double>>
void BasicEnmpcLoop<Scalar, M>::observe(const SwitchingPattern<double>& applied,
                                        const LimState<double>& plant) {
  estimator_.update(applied, plant);
}

template <typename Scalar, Machine M>
requires std::is_same_v<typename M::State, LimState<double>>
AlphaBeta<double> BasicEnmpcLoop<Scalar, M>::secondary_flux_estimate() const {
  const AlphaBeta<Scalar> flux = estimator_.secondary_flux();
  return {double(flux.alpha), double(flux.beta)};
}

template <typename Scalar, Machine M>
requires std::is_same_v<typename M::State, LimState<double>>
LoopCounters BasicEnmpcLoop<Scalar, M>::counters() const {
  return {controller_.infeasible_steps(), controller_.fault_steps(), nodes_,
          controller_.budget_exhausted_steps()};
}

using EnmpcLoop = BasicEnmpcLoop<double>;

// The paper's loop for a validated run of ENMPC on the LIM and the two-level inverter, with
// `probe` (not owned; nullptr for none) on the controller: what `enmpc rt` times and
// recorded_steps.hpp records.
LimClosedLoop make_lim_enmpc_loop(const Scenario& scenario,
                                  EnmpcInputProbe<double>* probe = nullptr);

}  // namespace enmpc::sim
