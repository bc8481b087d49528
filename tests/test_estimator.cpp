// The voltage-model flux estimator (eq 15) against the true secondary flux of the plant.

#include <gtest/gtest.h>

#include <cmath>

#include "enmpc/estimation/voltage_model_flux_estimator.hpp"
#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/model/integrators.hpp"
#include "enmpc/model/lim_machine.hpp"

namespace enmpc {
namespace {

// The plant's RK4 (integrators.hpp, the product's plant model) over one period Ts [s] in 10
// sub-steps with V [V] held and no load. The experiments here are open loop (a fixed six-step
// sequence, the mover started at speed), which the product's closed loop, started at rest
// under a controller, does not run.
LimState<double> advance(const LimMachine<double>& plant, LimState<double> x, AlphaBeta<double> V,
                         double Ts) {
  for (int s = 0; s < 10; ++s) x = rk4_step(plant, x, V, 0.0, Ts / 10);
  return x;
}

// Six-step operation at 20 Hz with the mover at a fixed speed; returns the largest estimation
// error [Wb] over the last half of `duration`.
double six_step_estimation_error(double plant_rs_scale, double speed, double duration) {
  const LimParameters<double> nominal;
  LimParameters<double> plant_parameters = nominal;
  plant_parameters.Rs *= plant_rs_scale;
  plant_parameters.M = 1e12;  // hold the speed
  const LimMachine<double> plant(plant_parameters);
  LimState<double> x{0, 0, 0, 0, speed};
  const double Ts = 100e-6, vdc = 60;
  const auto voltages = voltage_table(vdc);
  VoltageModelFluxEstimator<double> estimator(nominal, Ts);
  estimator.reset({0, 0});
  // Active states in rotation order 0, 60, ..., 300 deg: indices of (1,0,0), (1,0,1), ...
  const SwitchIndex order[6] = {0, 5, 2, 4, 1, 3};
  const long steps = std::lround(duration / Ts), per_sector = 83;  // ~20 Hz
  double worst = 0;
  for (long k = 0; k < steps; ++k) {
    const auto V = voltages[order[(k / per_sector) % 6]];
    x = advance(plant, x, V, Ts);
    estimator.update(V, {x.i_alpha, x.i_beta});
    if (k > steps / 2) {
      const auto est = estimator.secondary_flux();
      worst = std::max(worst, std::hypot(est.alpha - x.lambda_alpha, est.beta - x.lambda_beta));
    }
  }
  return worst;
}

TEST(FluxEstimator, TracksTheTrueFluxWithNominalParameters) {
  EXPECT_LT(six_step_estimation_error(1.0, 0.1, 0.5), 2e-4);
  EXPECT_LT(six_step_estimation_error(1.0, 2.0, 0.5), 2e-4);
}

TEST(FluxEstimator, DriftsWhenThePlantRsDiffers) {
  // The pure integrator has no correction: a 50 % Rs error accumulates into the estimate.
  EXPECT_GT(six_step_estimation_error(1.5, 0.1, 0.5),
            10 * six_step_estimation_error(1.0, 0.1, 0.5));
}

TEST(FluxEstimator, Eq15ByHandForOnePeriod) {
  const LimParameters<double> p;
  VoltageModelFluxEstimator<double> estimator(p, 1e-4);
  estimator.reset({2, 0});
  estimator.update({100, 50}, {4, 1});
  // lambda_s = Ts V - Rs Ts (i0 + i1)/2; lambda_r = Lr/Lm (lambda_s - sigma Ls i1).
  const double ls_alpha = 1e-4 * 100 - p.Rs * 1e-4 * 3;
  const double ls_beta = 1e-4 * 50 - p.Rs * 1e-4 * 0.5;
  const double sigma = 1 - p.Lm * p.Lm / (p.Ls * p.Lr);
  EXPECT_NEAR(estimator.secondary_flux().alpha, p.Lr / p.Lm * (ls_alpha - sigma * p.Ls * 4), 1e-15);
  EXPECT_NEAR(estimator.secondary_flux().beta, p.Lr / p.Lm * (ls_beta - sigma * p.Ls * 1), 1e-15);
}

}  // namespace
}  // namespace enmpc
