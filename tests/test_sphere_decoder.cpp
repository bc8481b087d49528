// The sphere decoder and the lattice form of the long-horizon current cost against independent
// references: exhaustive enumeration in index order (the first minimum kept), exact-arithmetic
// lattices full of ties, and the cost simulated step by step with RK4 on the model's equations.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "enmpc/control/current_mpc_lattice.hpp"
#include "enmpc/control/sphere_decoder.hpp"
#include "enmpc/model/lim_parameters.hpp"

namespace {

using enmpc::Lattice;
using enmpc::LatticePoint;

constexpr int kDim = 24;  // N = 8 steps of 3 legs
using L24 = Lattice<double, kDim>;
using P24 = LatticePoint<kDim>;

P24 point_of(std::uint64_t index, int n) {
  P24 u{};
  for (int j = 0; j < n; ++j) u[j] = static_cast<std::uint8_t>((index >> j) & 1U);
  return u;
}

struct Exhaustive {
  P24 u{};
  double cost = INFINITY;
};

// Every point in increasing index, a strictly lower cost replacing the best: ties to the first.
Exhaustive exhaustive(const L24& L) {
  Exhaustive best;
  for (std::uint64_t index = 0; index < (std::uint64_t{1} << L.n); ++index) {
    const P24 u = point_of(index, L.n);
    const double c = enmpc::lattice_cost(L, u);
    if (c < best.cost) best = {u, c};
  }
  return best;
}

L24 random_lattice(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> normal(0, 1);
  std::uniform_real_distribution<double> diag(0.05, 3);
  L24 L;
  L.n = n;
  for (int i = 0; i < n; ++i) {
    L.V[i][i] = diag(rng);
    for (int j = i + 1; j < n; ++j) L.V[i][j] = normal(rng);
    L.target[i] = 2 * normal(rng);
  }
  return L;
}

void expect_same(const L24& L, const P24* incumbent, const char* what) {
  const Exhaustive ref = exhaustive(L);
  const auto got = enmpc::sphere_decode(L, incumbent);
  ASSERT_TRUE(got.complete) << what;
  EXPECT_EQ(got.cost, ref.cost) << what << " n = " << L.n;  // bitwise
  for (int j = 0; j < L.n; ++j) ASSERT_EQ(got.u[j], ref.u[j]) << what << " entry " << j;
  EXPECT_LE(got.nodes, (2L << L.n) - 2) << what;
}

TEST(SphereDecoder, EqualsExhaustiveOnRandomLattices) {
  std::mt19937_64 rng(7);
  for (int n = 1; n <= 15; ++n)
    for (int trial = 0; trial < 20; ++trial) {
      const L24 L = random_lattice(rng, n);
      expect_same(L, nullptr, "no incumbent");
      const P24 guess = point_of(rng(), n);
      expect_same(L, &guess, "random incumbent");
    }
}

// Integer V and half-integer targets: every cost is exact in double, so many points tie and the
// lowest index must win.
TEST(SphereDecoder, TiesGoToTheLowestIndex) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> small(-2, 2), diag(1, 2), half(-4, 6);
  for (int n = 1; n <= 12; ++n)
    for (int trial = 0; trial < 30; ++trial) {
      L24 L;
      L.n = n;
      for (int i = 0; i < n; ++i) {
        L.V[i][i] = diag(rng);
        for (int j = i + 1; j < n; ++j) L.V[i][j] = small(rng);
        L.target[i] = half(rng) / 2.0;
      }
      expect_same(L, nullptr, "ties");
      const P24 guess = point_of(rng(), n);
      expect_same(L, &guess, "ties, incumbent");
    }
  // The extreme: V = I, t = 1/2 everywhere, all 2^n points cost n/4; index 0 wins.
  L24 L;
  L.n = 10;
  for (int i = 0; i < L.n; ++i) L.V[i][i] = 1, L.target[i] = 0.5;
  const P24 all_ones = point_of((1U << L.n) - 1, L.n);
  const auto got = enmpc::sphere_decode(L, &all_ones);
  EXPECT_EQ(got.cost, 2.5);
  for (int j = 0; j < L.n; ++j) EXPECT_EQ(got.u[j], 0);
}

TEST(SphereDecoder, BudgetStopsWithTheBestFound) {
  std::mt19937_64 rng(3);
  const L24 L = random_lattice(rng, 18);
  const auto full = enmpc::sphere_decode(L);
  ASSERT_TRUE(full.complete);
  const auto cut = enmpc::sphere_decode(L, static_cast<const P24*>(nullptr), 20);
  EXPECT_FALSE(cut.complete);
  EXPECT_GE(cut.cost, full.cost);
  EXPECT_EQ(enmpc::lattice_cost(L, cut.u), cut.cost);
}

// ---- The current-control problem on Table 2's LIM ----

constexpr int kHorizon = 8;
using Input = enmpc::CurrentMpcInput<double, kHorizon>;
constexpr double kTs = 1e-4, kVdc = 400;

// The model's eqs (1)-(4) at a frozen speed, integrated by classical RK4 written out here.
std::array<double, 4> rk4_frozen(const enmpc::LimCoefficients<double>& c, std::array<double, 4> x,
                                 double speed, enmpc::AlphaBeta<double> v, double dt) {
  const auto f = [&](const std::array<double, 4>& y) {
    const auto d =
        enmpc::derivative(c, enmpc::LimState<double>{y[0], y[1], y[2], y[3], speed}, v, 0.0);
    return std::array<double, 4>{d.i_alpha, d.i_beta, d.lambda_alpha, d.lambda_beta};
  };
  const auto shift = [](std::array<double, 4> y, const std::array<double, 4>& k, double h) {
    for (int i = 0; i < 4; ++i) y[i] += h * k[i];
    return y;
  };
  const auto k1 = f(x), k2 = f(shift(x, k1, dt / 2)), k3 = f(shift(x, k2, dt / 2)),
             k4 = f(shift(x, k3, dt));
  for (int i = 0; i < 4; ++i) x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return x;
}

struct Case {
  Input in;
  double speed = 0;
  int substeps = 1;
  std::array<int, kHorizon> periods{};  // step l's length in Ts
};

Case random_case(std::mt19937_64& rng, int horizon) {
  std::uniform_real_distribution<double> unit(0, 1);
  const enmpc::LimCoefficients<double> c =
      enmpc::LimCoefficients<double>::from(enmpc::LimParameters<double>{});
  Case k;
  k.speed = -0.5 + 3 * unit(rng);
  k.substeps = 1 + static_cast<int>(rng() % 4);
  const bool multi_rate = rng() % 2 == 1;  // the later half of the steps 4 Ts long
  const double angle = 2 * std::numbers::pi * unit(rng);
  const double flux = 0.2 + 0.3 * unit(rng), current = 20 * unit(rng);
  k.in.x = {current * std::cos(angle + 1), current * std::sin(angle + 1), flux * std::cos(angle),
            flux * std::sin(angle)};
  k.in.previous = enmpc::kSwitchStates[rng() % 8];
  k.in.horizon = horizon;
  const double amplitude = 25 * unit(rng), step = 0.05 + 0.2 * unit(rng);
  double elapsed = 0;  // [Ts]
  for (int l = 0; l < horizon; ++l) {
    k.periods[l] = multi_rate && 2 * l >= horizon ? 4 : 1;
    k.in.prediction[l] =
        enmpc::current_prediction(c, k.speed, kVdc, kTs * k.periods[l], k.substeps * k.periods[l]);
    k.in.error_weight[l] = k.periods[l];
    elapsed += k.periods[l];
    k.in.reference[l] = {amplitude * std::cos(angle + 1.2 + step * elapsed),
                         amplitude * std::sin(angle + 1.2 + step * elapsed)};
  }
  k.in.switching_weight = std::pow(10.0, -3 + 4 * unit(rng));  // 1e-3 .. 10 A^2
  return k;
}

// J(U) simulated step by step: the RK4 plant and the counted leg changes.
double simulated_cost(const Case& k, const P24& U) {
  const enmpc::LimCoefficients<double> c =
      enmpc::LimCoefficients<double>::from(enmpc::LimParameters<double>{});
  std::array<double, 4> x = k.in.x;
  enmpc::SwitchVector last = k.in.previous;
  double cost = 0;
  for (int l = 0; l < k.in.horizon; ++l) {
    const enmpc::SwitchVector u{U[3 * l], U[3 * l + 1], U[3 * l + 2]};
    const enmpc::AlphaBeta<double> v = enmpc::primary_voltage(u, kVdc);
    for (int s = 0; s < k.substeps * k.periods[l]; ++s)
      x = rk4_frozen(c, x, k.speed, v, kTs / k.substeps);
    const double ea = k.in.reference[l].alpha - x[0], eb = k.in.reference[l].beta - x[1];
    cost +=
        k.periods[l] * (ea * ea + eb * eb) + k.in.switching_weight * enmpc::transitions(last, u);
    last = u;
  }
  return cost;
}

L24 widened(const enmpc::CurrentMpcLattice<double, kHorizon>& m) {
  L24 L;
  L.n = m.lattice.n;
  for (int i = 0; i < L.n; ++i) {
    L.target[i] = m.lattice.target[i];
    for (int j = 0; j < L.n; ++j) L.V[i][j] = m.lattice.V[i][j];
  }
  return L;
}

TEST(CurrentMpcLattice, PredictionEqualsRk4OfTheModel) {
  std::mt19937_64 rng(5);
  const enmpc::LimCoefficients<double> c =
      enmpc::LimCoefficients<double>::from(enmpc::LimParameters<double>{});
  for (int trial = 0; trial < 50; ++trial) {
    const Case k = random_case(rng, 1);
    const enmpc::SwitchVector u = enmpc::kSwitchStates[trial % 8];
    std::array<double, 4> want = k.in.x;
    for (int s = 0; s < k.substeps * k.periods[0]; ++s)
      want = rk4_frozen(c, want, k.speed, enmpc::primary_voltage(u, kVdc), kTs / k.substeps);
    const auto& P = k.in.prediction[0];
    const double legs[3] = {double(u.u1), double(u.u2), double(u.u3)};
    for (int i = 0; i < 4; ++i) {
      double got = 0;
      for (int j = 0; j < 4; ++j) got += P.A[i][j] * k.in.x[j];
      for (int j = 0; j < 3; ++j) got += P.B[i][j] * legs[j];
      EXPECT_NEAR(got, want[i], 1e-12 * (1 + std::fabs(want[i]))) << "row " << i;
    }
  }
}

TEST(CurrentMpcLattice, LatticeCostEqualsTheSimulatedCost) {
  std::mt19937_64 rng(9);
  for (int N = 1; N <= kHorizon; ++N)
    for (int trial = 0; trial < 10; ++trial) {
      const Case k = random_case(rng, N);
      const auto m = enmpc::current_mpc_lattice(k.in);
      ASSERT_TRUE(m.valid);
      const L24 L = widened(m);
      for (int sample = 0; sample < 20; ++sample) {
        const P24 U = point_of(rng(), 3 * N);
        const double want = simulated_cost(k, U);
        EXPECT_NEAR(enmpc::lattice_cost(L, U) + m.offset, want, 1e-7 * (1 + want)) << "N = " << N;
      }
    }
}

// The decision and cost bit for bit against exhaustive enumeration of all 8^N sequences, with
// and without the shifted previous solution as incumbent; nodes visited reported against 8^N.
void decide_against_exhaustive(int N, int trials, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  double nodes = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Case k = random_case(rng, N);
    const auto m = enmpc::current_mpc_lattice(k.in);
    ASSERT_TRUE(m.valid);
    const L24 L = widened(m);
    const Exhaustive ref = exhaustive(L);
    const auto got = enmpc::sphere_decode(L);
    ASSERT_TRUE(got.complete);
    EXPECT_EQ(got.cost, ref.cost) << "N = " << N;
    for (int j = 0; j < 3 * N; ++j) ASSERT_EQ(got.u[j], ref.u[j]) << "N = " << N << " entry " << j;
    P24 shifted = point_of(rng(), 3 * N);
    const auto warm = enmpc::sphere_decode(L, &shifted);
    EXPECT_EQ(warm.cost, ref.cost);
    for (int j = 0; j < 3 * N; ++j) ASSERT_EQ(warm.u[j], ref.u[j]);
    // The simulated cost of the decision is the least over a sample of other sequences.
    const double best = simulated_cost(k, got.u);
    for (int sample = 0; sample < 50; ++sample)
      EXPECT_LE(best, simulated_cost(k, point_of(rng(), 3 * N)) + 1e-7 * (1 + best));
    nodes += static_cast<double>(got.nodes);
  }
  std::printf("N = %d: %.0f nodes per decision (mean of %d) against 8^N = %.0f\n", N,
              nodes / trials, trials, std::pow(8.0, N));
}

TEST(CurrentMpcSphereDecoder, EqualsExhaustiveForHorizonsOneToFive) {
  for (int N = 1; N <= 5; ++N) decide_against_exhaustive(N, 40, 100 + N);
}

TEST(CurrentMpcSphereDecoder, EqualsExhaustiveAtHorizonEightOnASample) {
  decide_against_exhaustive(8, 2, 808);
}

}  // namespace
