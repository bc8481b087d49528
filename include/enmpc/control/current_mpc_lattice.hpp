#pragma once
/// @file
/// The long-horizon current-control cost of Geyer & Quevedo (IEEE TPEL 29(12), 2014) for a
/// machine of the LIM's structure (eqs 1-4) on the two-level inverter (eqs 8-9), and its lattice
/// form for sphere_decoder.hpp:
///   J(U) = sum_{l=1..N} || i*(k+l) - i(k+l) ||^2 + lambda_u sum_{l=0..N-1} || u(k+l) - u(k+l-1)
///   ||^2
/// over the leg positions u(k+l) in {0,1}^3, U = (u(k), ..., u(k+N-1)), with the speed frozen
/// over the horizon (the mover's mass makes it the slow state), so the prediction is linear:
///   x(l+1) = A x(l) + B u(l),  x = (i_alpha, i_beta, lambda_alpha, lambda_beta).
/// Stacked (rows of step l scaled by sqrt(w_l)), i = Gamma x(k) + Upsilon U and
/// J = U' H U - 2 g' U + c0 with
///   H = Upsilon' Upsilon + lambda_u S' S,   g = Upsilon' (I* - Gamma x(k)) + lambda_u E u(k-1),
/// S the block difference (I on the diagonal, -I below it) and E u(k-1) = (u(k-1), 0, ..., 0).
/// With H = V' V (Cholesky, V upper triangular) and t = V'^-1 g,
///   J(U) = || t - V U ||^2 + c0 - t' t.
/// lambda_u > 0 makes H positive definite (the zero-sequence direction (1,1,1) moves no current).
/// No heap, no exceptions: fixed arrays sized by kMaxHorizon.

#include <array>
#include <cmath>

#include "enmpc/control/sphere_decoder.hpp"
#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/model/lim_dynamics.hpp"

namespace enmpc {

/// The frozen-speed prediction over one control period: x(k+1) = A x(k) + B u(k).
template <typename Scalar>
struct CurrentPrediction {
  std::array<std::array<Scalar, 4>, 4> A{};
  std::array<std::array<Scalar, 3>, 4> B{};  ///< columns: legs 1, 2, 3 at 1 (eq 9)
};

namespace detail {
template <typename Scalar, int R, int K, int C>
constexpr std::array<std::array<Scalar, C>, R> multiply(
    const std::array<std::array<Scalar, K>, R>& a, const std::array<std::array<Scalar, C>, K>& b) {
  std::array<std::array<Scalar, C>, R> out{};
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < C; ++j) {
      Scalar s = 0;
      for (int k = 0; k < K; ++k) s += a[i][k] * b[k][j];
      out[i][j] = s;
    }
  return out;
}
}  // namespace detail

/// A and B for period Ts [s] in `substeps` classical RK4 steps with the voltage held, the
/// plant's integration (integrators.hpp): for a linear system one RK4 step of h is exactly
/// Phi = I + hF + (hF)^2/2 + (hF)^3/6 + (hF)^4/24 and Gam = h (I + hF/2 + (hF)^2/6 + (hF)^3/24) G.
/// F and G are read off the model's own derivative (eqs 1-4) at the frozen speed, and G is
/// composed with eq (9)'s voltage of each leg.
template <typename Scalar>
constexpr CurrentPrediction<Scalar> current_prediction(const LimCoefficients<Scalar>& c,
                                                       Scalar speed, Scalar vdc, Scalar Ts,
                                                       int substeps) {
  using M4 = std::array<std::array<Scalar, 4>, 4>;
  M4 F{};
  for (int j = 0; j < 4; ++j) {
    std::array<Scalar, 5> e{};
    e[j] = 1;
    e[4] = speed;
    const LimState<Scalar> d = derivative(c, LimState<Scalar>::from_array(e), {0, 0}, Scalar(0));
    const Scalar col[4] = {d.i_alpha, d.i_beta, d.lambda_alpha, d.lambda_beta};
    for (int i = 0; i < 4; ++i) F[i][j] = col[i];
  }
  std::array<std::array<Scalar, 3>, 4> G{};  // d x / d u_leg
  for (int leg = 0; leg < 3; ++leg) {
    const SwitchVector s{std::uint8_t(leg == 0), std::uint8_t(leg == 1), std::uint8_t(leg == 2)};
    const AlphaBeta<Scalar> v = primary_voltage(s, vdc);  // eq 9, linear in u
    std::array<Scalar, 5> rest{};
    rest[4] = speed;
    const LimState<Scalar> d = derivative(c, LimState<Scalar>::from_array(rest), v, Scalar(0));
    G[0][leg] = d.i_alpha;
    G[1][leg] = d.i_beta;
    G[2][leg] = d.lambda_alpha;
    G[3][leg] = d.lambda_beta;
  }
  const Scalar h = Ts / Scalar(substeps);
  M4 hF{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) hF[i][j] = h * F[i][j];
  M4 phi{}, series{};  // series = I + hF/2 + (hF)^2/6 + (hF)^3/24
  M4 power{};          // (hF)^p
  for (int i = 0; i < 4; ++i) phi[i][i] = series[i][i] = power[i][i] = 1;
  constexpr Scalar phi_coef[] = {1, Scalar(1) / 2, Scalar(1) / 6, Scalar(1) / 24};
  constexpr Scalar series_coef[] = {Scalar(1) / 2, Scalar(1) / 6, Scalar(1) / 24};
  for (int p = 1; p <= 4; ++p) {
    power = detail::multiply<Scalar, 4, 4, 4>(power, hF);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        phi[i][j] += phi_coef[p - 1] * power[i][j];
        if (p <= 3) series[i][j] += series_coef[p - 1] * power[i][j];
      }
  }
  std::array<std::array<Scalar, 3>, 4> gam = detail::multiply<Scalar, 4, 4, 3>(series, G);
  for (auto& row : gam)
    for (Scalar& x : row) x *= h;
  // substeps of the same step: A = Phi^m, B = sum_{q<m} Phi^q Gam.
  CurrentPrediction<Scalar> out;
  for (int i = 0; i < 4; ++i) out.A[i][i] = 1;
  for (int q = 0; q < substeps; ++q) {
    const auto phi_b = detail::multiply<Scalar, 4, 4, 3>(phi, out.B);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 3; ++j) out.B[i][j] = phi_b[i][j] + gam[i][j];
    out.A = detail::multiply<Scalar, 4, 4, 4>(phi, out.A);
  }
  return out;
}

/// One step's problem: the prediction of every horizon step, the state, the previous leg
/// positions, the current reference at the end of every step [A] in alpha-beta, the weight of
/// each step's error (its length in periods: the sum then approximates the integral of the
/// squared error over the horizon) and the switching weight lambda_u [A^2].
template <typename Scalar, int kMaxHorizon>
struct CurrentMpcInput {
  std::array<CurrentPrediction<Scalar>, kMaxHorizon> prediction{};  ///< step l: x(l+1) from x(l)
  std::array<Scalar, 4> x{};  ///< (i_alpha, i_beta, lambda_alpha, lambda_beta) at k
  SwitchVector previous{};    ///< u(k-1)
  int horizon = 1;            ///< N, 1..kMaxHorizon
  std::array<AlphaBeta<Scalar>, kMaxHorizon> reference{};  ///< i* at the end of step l
  std::array<Scalar, kMaxHorizon> error_weight{};          ///< w_l > 0 of ||i* - i||^2
  Scalar switching_weight = 1;                             ///< lambda_u > 0
};

template <typename Scalar, int kMaxHorizon>
struct CurrentMpcLattice {
  Lattice<Scalar, 3 * kMaxHorizon> lattice;
  Scalar offset = 0;   ///< J(U) = lattice_cost(U) + offset
  bool valid = false;  ///< false: H not positive definite or a number not finite
};

/// The lattice form of J (file comment). U's entry 3l + (leg - 1) is leg `leg` at step k+l.
template <typename Scalar, int kMaxHorizon>
constexpr CurrentMpcLattice<Scalar, kMaxHorizon> current_mpc_lattice(
    const CurrentMpcInput<Scalar, kMaxHorizon>& in) {
  constexpr int kMaxDim = 3 * kMaxHorizon;
  CurrentMpcLattice<Scalar, kMaxHorizon> out;
  const int N = in.horizon;
  if (N < 1 || N > kMaxHorizon || !(in.switching_weight > 0)) return out;
  const int n = 3 * N;
  // Gamma x(k) and Upsilon, two rows (the current) per step: row 2(l-1) + {0, 1} is i(k+l).
  std::array<std::array<Scalar, kMaxDim>, 2 * kMaxHorizon> up{};
  std::array<Scalar, 2 * kMaxHorizon> residual{};  // I* - Gamma x(k)
  std::array<Scalar, 4> free = in.x;               // A^l x(k)
  // response[m]: A^(l-1-m) B for the current l, updated as l grows (A times every block).
  std::array<std::array<std::array<Scalar, 3>, 4>, kMaxHorizon> response{};
  for (int l = 1; l <= N; ++l) {
    const auto& A = in.prediction[l - 1].A;
    const auto& B = in.prediction[l - 1].B;
    const Scalar w = in.error_weight[l - 1];
    if (!(w > 0)) return out;
    const Scalar root_w = std::sqrt(w);  // the rows of step l scaled: w ||r - Upsilon U||^2
    std::array<Scalar, 4> next{};
    for (int i = 0; i < 4; ++i) {
      Scalar s = 0;
      for (int j = 0; j < 4; ++j) s += A[i][j] * free[j];
      next[i] = s;
    }
    free = next;
    for (int m = 0; m < l - 1; ++m) response[m] = detail::multiply<Scalar, 4, 4, 3>(A, response[m]);
    response[l - 1] = B;
    for (int r = 0; r < 2; ++r) {
      const int row = 2 * (l - 1) + r;
      residual[row] =
          root_w * ((r == 0 ? in.reference[l - 1].alpha : in.reference[l - 1].beta) - free[r]);
      for (int m = 0; m < l; ++m)
        for (int leg = 0; leg < 3; ++leg) up[row][3 * m + leg] = root_w * response[m][r][leg];
    }
  }
  const Scalar lambda = in.switching_weight;
  // H = Upsilon' Upsilon + lambda S'S; S'S has 2I on the diagonal (I in the last block) and -I
  // beside it.
  std::array<std::array<Scalar, kMaxDim>, kMaxDim> H{};
  std::array<Scalar, kMaxDim> g{};
  for (int a = 0; a < n; ++a) {
    for (int b = a; b < n; ++b) {
      Scalar s = 0;
      for (int row = 0; row < 2 * N; ++row) s += up[row][a] * up[row][b];
      H[a][b] = s;
    }
    H[a][a] += lambda * (a / 3 == N - 1 ? Scalar(1) : Scalar(2));
    if (a + 3 < n) H[a][a + 3] -= lambda;
    Scalar s = 0;
    for (int row = 0; row < 2 * N; ++row) s += up[row][a] * residual[row];
    g[a] = s;
  }
  const std::uint8_t prev[3] = {in.previous.u1, in.previous.u2, in.previous.u3};
  for (int leg = 0; leg < 3; ++leg) g[leg] += lambda * Scalar(prev[leg]);
  Scalar c0 = 0;
  for (int row = 0; row < 2 * N; ++row) c0 += residual[row] * residual[row];
  c0 += lambda * Scalar(prev[0] + prev[1] + prev[2]);  // ||u(k-1)||^2 with u in {0,1}
  // Cholesky H = V'V, V upper triangular (row by row), then t = V'^-1 g (forward substitution).
  auto& L = out.lattice;
  L.n = n;
  for (int i = 0; i < n; ++i) {
    Scalar d = H[i][i];
    for (int k = 0; k < i; ++k) d -= L.V[k][i] * L.V[k][i];
    if (!(d > 0) || !std::isfinite(d)) return out;
    const Scalar vii = std::sqrt(d);
    L.V[i][i] = vii;
    for (int j = i + 1; j < n; ++j) {
      Scalar s = H[i][j];
      for (int k = 0; k < i; ++k) s -= L.V[k][i] * L.V[k][j];
      L.V[i][j] = s / vii;
    }
    Scalar t = g[i];
    for (int k = 0; k < i; ++k) t -= L.V[k][i] * L.target[k];
    L.target[i] = t / vii;
  }
  Scalar tt = 0;
  for (int i = 0; i < n; ++i) tt += L.target[i] * L.target[i];
  out.offset = c0 - tt;
  out.valid = std::isfinite(out.offset);
  for (int i = 0; i < n && out.valid; ++i) out.valid = std::isfinite(L.target[i]);
  return out;
}

/// U's first step, u(k), as an index into U of eq (10).
template <int kMaxDim>
constexpr SwitchIndex first_switch_state(const LatticePoint<kMaxDim>& u) {
  for (int s = 0; s < kSwitchStateCount; ++s)
    if (kSwitchStates[s] == SwitchVector{u[0], u[1], u[2]}) return static_cast<SwitchIndex>(s);
  return kZeroLow;
}

}  // namespace enmpc
