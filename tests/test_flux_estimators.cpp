// The primary-flux estimator and its force (the DTC's), the primary-flux force constant against
// eq (6), and the drift-compensated secondary-flux estimator against the pure integrator of
// eq (15) with the plant's Rs off by 50 % at 0.1 m/s.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "enmpc/estimation/drift_compensated_flux_estimator.hpp"
#include "enmpc/estimation/stator_flux_estimator.hpp"
#include "enmpc/estimation/voltage_model_flux_estimator.hpp"
#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/model/integrators.hpp"
#include "enmpc/model/lim_dynamics.hpp"
#include "enmpc/model/lim_machine.hpp"

namespace enmpc {
namespace {

TEST(PrimaryFluxForce, ConstantIsThreeNpPiOverTwoH) {
  const LimParameters<double> p;
  EXPECT_NEAR(primary_flux_force_constant(p), 3 * 4 * std::numbers::pi / (2 * 0.027), 1e-9);
  EXPECT_NEAR(primary_flux_force_constant(p), p.kf() * p.Lr / p.Lm, 1e-9);
}

TEST(PrimaryFluxForce, EqualsEq6WithLambdaSFromEq15) {
  // lambda_s = sigma Ls i + (Lm/Lr) lambda_r (eq 15 solved for lambda_s); F from primary flux
  // must equal kf (lambda_r x i) of eq (6) on any state.
  const LimParameters<double> p;
  const auto c = LimCoefficients<double>::from(p);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> current(-40, 40), flux(-0.4, 0.4);
  for (int n = 0; n < 1000; ++n) {
    const LimState<double> x{current(rng), current(rng), flux(rng), flux(rng), 0};
    const AlphaBeta<double> ls{p.sigma() * p.Ls * x.i_alpha + p.Lm / p.Lr * x.lambda_alpha,
                               p.sigma() * p.Ls * x.i_beta + p.Lm / p.Lr * x.lambda_beta};
    const double eq6 = electromagnetic_force(c, x);
    EXPECT_NEAR(primary_flux_force(primary_flux_force_constant(p), ls, {x.i_alpha, x.i_beta}), eq6,
                1e-9 * (1 + std::abs(eq6)));
  }
  // Anti-test: with kf in place of kf_s the identity fails.
  const LimState<double> x{10, 3, 0.1, -0.2, 0};
  const AlphaBeta<double> ls{p.sigma() * p.Ls * 10 + p.Lm / p.Lr * 0.1,
                             p.sigma() * p.Ls * 3 - p.Lm / p.Lr * 0.2};
  EXPECT_GT(std::abs(primary_flux_force(p.kf(), ls, {10.0, 3.0}) - electromagnetic_force(c, x)),
            10.0);
}

TEST(StatorFluxEstimator, IntegralOfEq15ByHand) {
  const LimParameters<double> p;
  StatorFluxEstimator<double> estimator(p, 1e-4);
  estimator.reset({2, 0});
  EXPECT_TRUE(estimator.update({100, 50}, {4, 1}));
  EXPECT_NEAR(estimator.primary_flux().alpha, 1e-4 * 100 - p.Rs * 1e-4 * 3, 1e-15);
  EXPECT_NEAR(estimator.primary_flux().beta, 1e-4 * 50 - p.Rs * 1e-4 * 0.5, 1e-15);
  EXPECT_FALSE(estimator.update({NAN, 0}, {4, 1}));
  EXPECT_NEAR(estimator.primary_flux().alpha, 1e-4 * 100 - p.Rs * 1e-4 * 3, 1e-15);
}

struct EstimationErrors {
  double pure = 0;          // VoltageModelFluxEstimator (eq 15)
  double low_pass = 0;      // DriftCompensated, kLowPass
  double blended = 0;       // DriftCompensated, kCurrentModel
  double stator_flux = 0;   // StatorFluxEstimator vs the plant's lambda_s
  double stator_force = 0;  // its force vs eq (6) [N]
};

// Six-step operation at 20 Hz, Vdc = 60 V, the mover held at `speed` (the harness of
// tests/test_estimator.cpp: open loop on the plant's RK4 of integrators.hpp, 10 sub-steps a
// period); largest secondary-flux error [Wb] over the last half.
EstimationErrors six_step(double plant_rs_scale, double speed, double duration,
                          DriftCompensationParams<double> params = {}) {
  const LimParameters<double> nominal;
  LimParameters<double> plant_parameters = nominal;
  plant_parameters.Rs *= plant_rs_scale;
  plant_parameters.M = 1e12;  // hold the speed
  const LimMachine<double> plant(plant_parameters);
  LimState<double> x{0, 0, 0, 0, speed};
  const auto c = LimCoefficients<double>::from(plant_parameters);
  const double Ts = 100e-6, vdc = 60;
  const auto voltages = voltage_table(vdc);
  VoltageModelFluxEstimator<double> pure(nominal, Ts);
  params.correction = FluxCorrection::kLowPass;
  DriftCompensatedFluxEstimator<double> low_pass(nominal, Ts, params);
  params.correction = FluxCorrection::kCurrentModel;
  DriftCompensatedFluxEstimator<double> blended(nominal, Ts, params);
  StatorFluxEstimator<double> stator(nominal, Ts);
  pure.reset({0, 0});
  low_pass.reset({0, 0});
  blended.reset({0, 0}, {}, speed);
  stator.reset({0, 0});
  const SwitchIndex order[6] = {0, 5, 2, 4, 1, 3};
  const long steps = std::lround(duration / Ts), per_sector = 83;  // ~20 Hz
  EstimationErrors e;
  const auto error = [](AlphaBeta<double> est, const LimState<double>& y) {
    return std::hypot(est.alpha - y.lambda_alpha, est.beta - y.lambda_beta);
  };
  for (long k = 0; k < steps; ++k) {
    const auto V = voltages[order[(k / per_sector) % 6]];
    for (int s = 0; s < 10; ++s) x = rk4_step(plant, x, V, 0.0, Ts / 10);
    const AlphaBeta<double> i{x.i_alpha, x.i_beta};
    pure.update(V, i);
    low_pass.update(V, i);
    blended.update(V, i, x.v);
    stator.update(V, i);
    if (k > steps / 2) {
      e.pure = std::max(e.pure, error(pure.secondary_flux(), x));
      e.low_pass = std::max(e.low_pass, error(low_pass.secondary_flux(), x));
      e.blended = std::max(e.blended, error(blended.secondary_flux(), x));
      const double ls_a =
          nominal.sigma() * nominal.Ls * x.i_alpha + nominal.Lm / nominal.Lr * x.lambda_alpha;
      const double ls_b =
          nominal.sigma() * nominal.Ls * x.i_beta + nominal.Lm / nominal.Lr * x.lambda_beta;
      e.stator_flux = std::max(e.stator_flux, std::hypot(stator.primary_flux().alpha - ls_a,
                                                         stator.primary_flux().beta - ls_b));
      e.stator_force =
          std::max(e.stator_force, std::abs(stator.force() - electromagnetic_force(c, x)));
    }
  }
  return e;
}

TEST(StatorFluxEstimator, TracksThePlantWithNominalRs) {
  const EstimationErrors e = six_step(1.0, 0.1, 0.5);
  std::printf("nominal Rs, 0.1 m/s: stator flux err %.2e Wb, force err %.3f N\n", e.stator_flux,
              e.stator_force);
  EXPECT_LT(e.stator_flux, 2e-4);
  EXPECT_LT(e.stator_force, 1.0);
}

TEST(DriftCompensatedFluxEstimator, StaysCloseWhenThePlantRsIsOffAtLowSpeed) {
  for (double scale : {1.0, 1.5, 0.5}) {
    const EstimationErrors e = six_step(scale, 0.1, 1.0);
    std::printf(
        "Rs x %.1f, 0.1 m/s, 1 s six-step: max |lambda_r error| pure %.4f, low-pass %.4f, "
        "current-model blend %.4f Wb\n",
        scale, e.pure, e.low_pass, e.blended);
  }
  const EstimationErrors nominal = six_step(1.0, 0.1, 1.0);
  const EstimationErrors high = six_step(1.5, 0.1, 1.0);
  const EstimationErrors low = six_step(0.5, 0.1, 1.0);
  // Measured (default omega_c = 300 rad/s): Rs x1.5: pure 0.351, low-pass 0.108, blend
  // 0.063 Wb; Rs x0.5: pure 0.881, low-pass 0.448, blend 0.127 Wb; nominal: pure and blend
  // < 1e-4 Wb. This six-step harness drives large currents (Vdc = 60 V at 20 Hz with the mover
  // held at 0.1 m/s, i.e. a large slip), so the Rs error term Delta_Rs i is large.
  EXPECT_LT(nominal.blended, 2e-3);
  EXPECT_LT(high.blended, 0.08);
  EXPECT_LT(low.blended, 0.16);
  EXPECT_GT(high.pure, 4 * high.blended);  // the pure integrator drifts
  EXPECT_GT(low.pure, 4 * low.blended);
}

TEST(DriftCompensatedFluxEstimator, FollowsTheVoltageModelAtHighSpeed) {
  const EstimationErrors e = six_step(1.0, 2.0, 0.5);
  std::printf("nominal Rs, 2 m/s: pure %.2e, low-pass %.2e, blend %.2e Wb\n", e.pure, e.low_pass,
              e.blended);
  EXPECT_LT(e.blended, 2e-3);
}

TEST(DriftCompensatedFluxEstimator, ZeroCrossoverIsThePureIntegrator) {
  const LimParameters<double> p;
  DriftCompensationParams<double> params;
  params.crossover = 0;
  DriftCompensatedFluxEstimator<double> drift_safe(p, 1e-4, params);
  VoltageModelFluxEstimator<double> pure(p, 1e-4);
  drift_safe.reset({2, 0});
  pure.reset({2, 0});
  for (int k = 0; k < 100; ++k) {
    const AlphaBeta<double> v{100.0 * std::cos(k * 0.05), 100.0 * std::sin(k * 0.05)};
    const AlphaBeta<double> i{2.0 + k * 0.1, -0.05 * k};
    drift_safe.update(v, i, 1.0);
    pure.update(v, i);
  }
  EXPECT_NEAR(drift_safe.secondary_flux().alpha, pure.secondary_flux().alpha, 1e-12);
  EXPECT_NEAR(drift_safe.secondary_flux().beta, pure.secondary_flux().beta, 1e-12);
  EXPECT_FALSE(drift_safe.update({NAN, 0}, {0, 0}));
}

TEST(DriftCompensatedFluxEstimator, CurrentModelMatchesEqs3And4) {
  // Current model alone (speed held, i held) against Euler integration of eqs 3-4 at a fine step.
  const LimParameters<double> p;
  const auto c = LimCoefficients<double>::from(p);
  DriftCompensatedFluxEstimator<double> est(p, 1e-4);
  // lambda_s = sigma Ls i makes the starting secondary flux zero (eq 15).
  est.reset({5, -2}, {p.sigma() * p.Ls * 5, p.sigma() * p.Ls * -2}, 1.5);
  LimState<double> x{5, -2, 0, 0, 1.5};
  for (int k = 0; k < 100; ++k) {
    est.update({0, 0}, {5, -2});
    for (int s = 0; s < 1000; ++s) {
      const LimState<double> dx = derivative(c, x, {0, 0}, 0.0);
      x.lambda_alpha += 1e-7 * dx.lambda_alpha;
      x.lambda_beta += 1e-7 * dx.lambda_beta;
    }
  }
  EXPECT_NEAR(est.current_model_secondary_flux().alpha, x.lambda_alpha, 1e-5);
  EXPECT_NEAR(est.current_model_secondary_flux().beta, x.lambda_beta, 1e-5);
}

TEST(DriftCompensatedFluxEstimator, FloatCompiles) {
  DriftCompensatedFluxEstimator<float> est(LimParameters<float>{}, 1e-4f);
  est.reset({0.0f, 0.0f});
  EXPECT_TRUE(est.update({10.0f, 0.0f}, {1.0f, 0.0f}, 0.1f));
  StatorFluxEstimator<float> s(LimParameters<float>{}, 1e-4f);
  s.reset({0.0f, 0.0f});
  EXPECT_TRUE(s.update({10.0f, 0.0f}, {1.0f, 0.0f}));
}

}  // namespace
}  // namespace enmpc
