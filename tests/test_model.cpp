// The LIM model against independent references: constants by hand, the sinusoidal steady
// state solved with phasors from eqs 1-4, and the integrators' orders of accuracy.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "enmpc/model/lim_dynamics.hpp"

namespace enmpc {
namespace {

using Complex = std::complex<double>;

TEST(Model, DerivedConstantsFromTable2) {
  const LimParameters<double> p;
  // sigma = 1 - Lm^2/(Ls Lr), Tr = Lr/Rr, kf = 3 np Lm pi/(2 Lr h), by hand.
  EXPECT_NEAR(p.sigma(), 1 - 0.02419 * 0.02419 / (0.02846 * 0.02846), 1e-15);
  EXPECT_NEAR(p.sigma(), 0.27756, 1e-5);
  EXPECT_NEAR(p.Tr(), 0.02846 / 3.5315, 1e-15);
  EXPECT_NEAR(p.kf(), 593.39, 0.01);
  // Table 2 prints 592: a rounding of the same formula, not a different constant.
  EXPECT_NEAR(p.kf(), 592, 2.0);
  EXPECT_EQ(p.np, 4);
}

TEST(Model, FloatInstantiationAgreesWithDouble) {
  const auto c = LimCoefficients<float>::from(LimParameters<double>{}.as<float>());
  EXPECT_NEAR(c.kf, 593.39f, 0.05f);
  const LimState<float> x{1, 2, 0.1f, -0.05f, 1};
  const auto dx = derivative(c, x, AlphaBeta<float>{100, 0}, 0.0f);
  const auto cd = LimCoefficients<double>::from(LimParameters<double>{});
  const auto dxd = derivative(cd, LimState<double>{1, 2, 0.1, -0.05, 1}, {100, 0}, 0.0);
  EXPECT_NEAR(dx.i_alpha, dxd.i_alpha, 1e-3 * std::abs(dxd.i_alpha));
}

TEST(Model, ValidationNamesImpossibleParameters) {
  LimParameters<double> p;
  EXPECT_EQ(p.validate(), Error::kNone);
  p.Lm = std::sqrt(p.Ls * p.Lr);
  EXPECT_EQ(p.validate(), Error::kLimMagnetizingNotBelowCoupling);
  p = {};
  p.M = -1;
  EXPECT_EQ(p.validate(), Error::kLimNonPositiveMass);
  p = {};
  p.Ls = 0;
  EXPECT_EQ(p.validate(), Error::kLimNonPositiveInductance);
  p = {};
  p.Rs = NAN;
  EXPECT_EQ(p.validate(), Error::kLimNotFinite);
}

TEST(Model, ForceIsEq6) {
  const auto c = LimCoefficients<double>::from(LimParameters<double>{});
  const LimState<double> x{3, 4, 0.2, 0.1, 0};
  EXPECT_NEAR(electromagnetic_force(c, x), 593.39 * (0.2 * 4 - 0.1 * 3), 0.01);
}

// Steady state of eqs 1-4 at constant speed under V = V0 exp(j w t), solved with phasors.
// Written out from the printed equations, independently of lim_dynamics.hpp:
//   dI/dt = -a I + (b - j c v) Lambda + d V,   dLambda/dt = (Lm/Tr) I - Lambda/Tr + j wr Lambda
struct Phasors {
  Complex current, flux;
};

Phasors steady_state(const LimParameters<double>& p, double v, double omega, Complex V0) {
  const double sigma = 1 - p.Lm * p.Lm / (p.Ls * p.Lr);
  const double Tr = p.Lr / p.Rr;
  const double a = p.Rs / (sigma * p.Ls) + (1 - sigma) / (sigma * Tr);
  const double b = p.Lm / (sigma * p.Ls * p.Lr * Tr);
  const double c = p.np * p.Lm * M_PI / (sigma * p.Ls * p.Lr * p.h);
  const double d = 1 / (sigma * p.Ls);
  const double wr = p.np * M_PI / p.h * v;
  const Complex j(0, 1);
  const Complex flux_per_current = (p.Lm / Tr) / (j * omega + 1 / Tr - j * wr);
  const Complex current = d * V0 / (j * omega + a - (b - j * c * v) * flux_per_current);
  return {current, flux_per_current * current};
}

TEST(Model, Rk4ConvergesToThePhasorSteadyState) {
  LimParameters<double> p;
  p.M = 1e12;  // speed held constant: the electrical steady state is then sinusoidal
  p.D = 0;
  const auto c = LimCoefficients<double>::from(p);
  const double v = 1.5;                     // [m/s]
  const double wr = p.np * M_PI / p.h * v;  // [rad/s]
  const double omega = wr + 25.0;           // 25 rad/s slip
  const Complex V0(120, 0);                 // [V]
  const double dt = 2e-6, t_end = 0.3;      // 37 secondary time constants
  LimState<double> x{0, 0, 0, 0, v};
  const Complex j(0, 1);
  double t = 0;
  auto voltage_at = [&](double time) {
    const Complex V = V0 * std::exp(j * omega * time);
    return AlphaBeta<double>{V.real(), V.imag()};
  };
  // RK4 with the voltage evaluated at each stage's time.
  while (t < t_end - dt / 2) {
    const auto k1 = derivative(c, x, voltage_at(t), 0.0);
    const auto k2 = derivative(c, advance(x, k1, dt / 2), voltage_at(t + dt / 2), 0.0);
    const auto k3 = derivative(c, advance(x, k2, dt / 2), voltage_at(t + dt / 2), 0.0);
    const auto k4 = derivative(c, advance(x, k3, dt), voltage_at(t + dt), 0.0);
    x.i_alpha += dt / 6 * (k1.i_alpha + 2 * k2.i_alpha + 2 * k3.i_alpha + k4.i_alpha);
    x.i_beta += dt / 6 * (k1.i_beta + 2 * k2.i_beta + 2 * k3.i_beta + k4.i_beta);
    x.lambda_alpha +=
        dt / 6 * (k1.lambda_alpha + 2 * k2.lambda_alpha + 2 * k3.lambda_alpha + k4.lambda_alpha);
    x.lambda_beta +=
        dt / 6 * (k1.lambda_beta + 2 * k2.lambda_beta + 2 * k3.lambda_beta + k4.lambda_beta);
    t += dt;
  }
  const Phasors ss = steady_state(p, v, omega, V0);
  const Complex rotation = std::exp(j * omega * t);
  const Complex current = ss.current * rotation, flux = ss.flux * rotation;
  EXPECT_NEAR(x.i_alpha, current.real(), 1e-4 * std::abs(current));
  EXPECT_NEAR(x.i_beta, current.imag(), 1e-4 * std::abs(current));
  EXPECT_NEAR(x.lambda_alpha, flux.real(), 1e-4 * std::abs(flux));
  EXPECT_NEAR(x.lambda_beta, flux.imag(), 1e-4 * std::abs(flux));
  // And the textbook slip relation F = kf |lambda|^2 Tr (w - wr)/Lm holds for the force.
  const double force = c.kf * std::norm(ss.flux) * p.Tr() * (omega - wr) / p.Lm;
  EXPECT_NEAR(electromagnetic_force(c, x), force, 1e-3 * std::abs(force));
  EXPECT_GT(force, 0);
}

TEST(Model, ForwardEulerIsOneExplicitStep) {
  // Eqs (1)-(6) written out here from the paper with Table 2's numbers (np = 4) in long
  // double, independently of lim_dynamics.hpp's coefficients, and one step x + dt f(x, V, F_L).
  using R = long double;
  const R Rs = 5.3685L, Rr = 3.5315L, Ls = 0.02846L, Lr = 0.02846L, Lm = 0.02419L;
  const R h = 0.027L, M = 2.78L, D = 36.0455L, np = 4, pi = 3.14159265358979323846264L;
  const R sigma = 1 - Lm * Lm / (Ls * Lr), Tr = Lr / Rr;
  const R ia = 5, ib = -3, la = 0.1L, lb = 0.2L, v = 1.2L, Va = 200, Vb = -100, FL = 350;
  const R dt = 4e-4L;
  const R a = Rs / (sigma * Ls) + (1 - sigma) / (sigma * Tr);
  const R b = Lm / (sigma * Ls * Lr * Tr), c1 = np * Lm * pi / (sigma * Ls * Lr * h);
  const R dia = -a * ia + b * la + c1 * v * lb + Va / (sigma * Ls);    // (1)
  const R dib = -a * ib - c1 * v * la + b * lb + Vb / (sigma * Ls);    // (2)
  const R dla = Lm / Tr * ia - la / Tr - np * pi / h * v * lb;         // (3)
  const R dlb = Lm / Tr * ib + np * pi / h * v * la - lb / Tr;         // (4)
  const R Fe = 3 * np * Lm * pi / (2 * Lr * h) * (la * ib - lb * ia);  // (6), (7)
  const R dv = Fe / M - D / M * v - FL / M;                            // (5)
  const R expected[5] = {ia + dt * dia, ib + dt * dib, la + dt * dla, lb + dt * dlb, v + dt * dv};

  const auto coefficients = LimCoefficients<double>::from(LimParameters<double>{});
  const LimState<double> x{5, -3, 0.1, 0.2, 1.2};
  const auto next = euler_step(coefficients, x, AlphaBeta<double>{200, -100}, 350.0, 4e-4);
  const double got[5] = {next.i_alpha, next.i_beta, next.lambda_alpha, next.lambda_beta, next.v};
  for (int i = 0; i < 5; ++i) {
    // Each component moves by a visible amount, so the comparison sees the derivative.
    const R moved = expected[i] - R(x.to_array()[i]);
    EXPECT_GT(std::abs(static_cast<double>(moved)), 1e-4) << i;
    EXPECT_NEAR(got[i], static_cast<double>(expected[i]), 1e-12 * std::abs(double(moved)) + 1e-15)
        << "component " << i;
  }
}

// Error of one integrator over 1 ms against a 1 ns-step RK4 reference.
template <typename Step>
double error_with_steps(int steps, Step step) {
  const auto c = LimCoefficients<double>::from(LimParameters<double>{});
  const LimState<double> x0{10, -5, 0.2, 0.1, 1.0};
  const AlphaBeta<double> V{300, 150};
  auto integrate = [&](int n, auto one_step) {
    LimState<double> x = x0;
    for (int i = 0; i < n; ++i) x = one_step(c, x, V, 400.0, 1e-3 / n);
    return x;
  };
  const auto reference = integrate(20000, rk4_step<double>);
  const auto x = integrate(steps, step);
  return std::abs(x.i_alpha - reference.i_alpha) + std::abs(x.i_beta - reference.i_beta);
}

TEST(Model, Rk4IsFourthOrderAndEulerFirstOrder) {
  const double rk4_ratio =
      error_with_steps(10, rk4_step<double>) / error_with_steps(20, rk4_step<double>);
  EXPECT_NEAR(rk4_ratio, 16, 3);
  const double euler_ratio =
      error_with_steps(200, euler_step<double>) / error_with_steps(400, euler_step<double>);
  EXPECT_NEAR(euler_ratio, 2, 0.2);
}

}  // namespace
}  // namespace enmpc
