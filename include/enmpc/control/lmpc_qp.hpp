#pragma once
/// @file
/// The condensed QP of the linearised MPC (docs/lmpc.md):
///   minimise 1/2 z' H z + g' z   subject to   G z <= h,
/// z = (V_0/Vdc, ..., V_{Nu-1}/Vdc, s_flux, s_current): each move V_j = (V_alpha, V_beta) scaled
/// by the DC link, and two slacks that soften the flux and current polygons (fractions of the
/// limit). Rows of G: six hexagon edges per move, polygon_sides per predicted instant for the
/// flux and for the current, then s >= 0 for both slacks.

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "enmpc/control/lmpc_model.hpp"

namespace enmpc {

inline constexpr int kLmpcMaxVariables = 2 * kLmpcMaxControlHorizon + 2;
inline constexpr int kLmpcMaxConstraints =
    6 * kLmpcMaxControlHorizon + 2 * kLmpcMaxPredictionSteps * kLmpcMaxPolygonSides + 2;

template <typename Scalar>
struct LmpcQp {
  int n = 0;                                                      ///< variables
  int m = 0;                                                      ///< inequality rows
  std::array<Scalar, kLmpcMaxVariables * kLmpcMaxVariables> H{};  ///< row-major, n x n
  std::array<Scalar, kLmpcMaxVariables> g{};
  std::array<Scalar, kLmpcMaxConstraints * kLmpcMaxVariables> G{};  ///< row-major, m x n
  std::array<Scalar, kLmpcMaxConstraints> h{};
  Scalar constant = 0;  ///< objective value at z = 0 (so objectives match the sum of terms)

  constexpr Scalar& hess(int i, int j) { return H[i * n + j]; }
  constexpr Scalar hess(int i, int j) const { return H[i * n + j]; }
  constexpr Scalar* row(int r) { return &G[r * n]; }
  constexpr const Scalar* row(int r) const { return &G[r * n]; }

  constexpr Scalar objective(const Scalar* z) const {
    Scalar f = constant;
    for (int i = 0; i < n; ++i) {
      Scalar hz = 0;
      for (int j = 0; j < n; ++j) hz += hess(i, j) * z[j];
      f += z[i] * (Scalar(0.5) * hz + g[i]);
    }
    return f;
  }
  /// Largest G z - h over the rows (<= 0 when z is feasible).
  constexpr Scalar max_violation(const Scalar* z) const {
    Scalar worst = -std::numeric_limits<Scalar>::infinity();
    for (int r = 0; r < m; ++r) {
      Scalar gz = -h[r];
      for (int j = 0; j < n; ++j) gz += row(r)[j] * z[j];
      worst = std::fmax(worst, gz);
    }
    return worst;
  }
};

namespace detail {
/// Outward normal of hexagon edge k (k = 0..5): the edges of the two-level inverter's hexagon
/// (eq 9: vertices at |V| = Vdc, angles 0, 60, ... deg) lie at 30 + 60k deg, sqrt(3)/2 Vdc out.
template <typename Scalar>
constexpr AlphaBeta<Scalar> hexagon_normal(int k) {
  const Scalar angle = std::numbers::pi_v<Scalar> * (Scalar(1) + Scalar(2) * Scalar(k)) / 6;
  return {std::cos(angle), std::sin(angle)};
}
}  // namespace detail

/// `voltage` scaled radially onto the hexagon if outside it (angle kept), or unchanged.
template <typename Scalar>
constexpr AlphaBeta<Scalar> project_into_hexagon(AlphaBeta<Scalar> voltage, Scalar vdc) {
  if (!std::isfinite(voltage.alpha) || !std::isfinite(voltage.beta)) return {};
  Scalar worst = 0;
  for (int k = 0; k < 6; ++k) {
    const AlphaBeta<Scalar> n = detail::hexagon_normal<Scalar>(k);
    worst = std::fmax(worst, (n.alpha * voltage.alpha + n.beta * voltage.beta) /
                                 (std::numbers::sqrt3_v<Scalar> / 2 * vdc));
  }
  if (worst <= Scalar(1)) return voltage;
  return {voltage.alpha / worst, voltage.beta / worst};
}

/// What the QP is built from at instant k.
template <typename Scalar>
struct LmpcInstant {
  LimState<Scalar> x0{};         ///< measured currents and speed, estimated secondary flux
  AlphaBeta<Scalar> previous{};  ///< the voltage applied over the last period [V]
  Scalar integral_error{};       ///< E(k) of eq (14)
  Scalar load{};                 ///< F_L predicted [N]
  const Scalar* w = nullptr;     ///< w(k), w(k+1), ..., w(k+N) [m/s]
};

/// The prediction of one QP, kept for checks: x_j = free_j + S_j z (j = 0..N).
template <typename Scalar>
struct LmpcPrediction {
  std::array<std::array<Scalar, kLimStates>, kLmpcMaxPredictionSteps + 1> free{};
  std::array<Matrix<Scalar, kLimStates, kLmpcMaxVariables>, kLmpcMaxPredictionSteps + 1> S{};
};

/// Builds the QP of instant `in` for settings `p` (valid) and the controller's coefficients.
template <typename Scalar>
void build_lmpc_qp(const LmpcParams<Scalar>& p, const LimCoefficients<Scalar>& model,
                   const LmpcInstant<Scalar>& in, LmpcQp<Scalar>& qp,
                   LmpcPrediction<Scalar>& pred) {
  const int nu = p.control_horizon, N = p.prediction_steps;
  const int n = p.variable_count();
  const int flux_slack = 2 * nu, current_slack = 2 * nu + 1;
  const Scalar vdc = p.vdc;
  qp.n = n;
  qp.m = 6 * nu + 2 * N * p.polygon_sides + 2;
  for (int i = 0; i < n * n; ++i) qp.H[i] = 0;
  for (int i = 0; i < n; ++i) qp.g[i] = 0;
  qp.constant = 0;

  // Linearised at the measured state and the last applied voltage, discrete over Tc.
  const LinearisedLim<Scalar> lin = linearise(model, in.x0, in.previous, in.load);
  const DiscreteLim<Scalar> d = discretise(lin, p.period(), p.discretisation);

  // Condensed prediction: free_{j+1} = Ad free_j + cd, S_{j+1} = Ad S_j + Bd Vdc E_j with E_j
  // selecting move min(j, Nu-1) (inputs held after the control horizon).
  pred.free[0] = detail::to_vector(in.x0);
  pred.S[0] = {};
  for (int j = 0; j < N; ++j) {
    const int move = j < nu ? j : nu - 1;
    auto& next = pred.free[j + 1];
    auto& S = pred.S[j + 1];
    S = {};
    for (int r = 0; r < kLimStates; ++r) {
      Scalar x = d.cd[r];
      for (int k = 0; k < kLimStates; ++k) x += d.Ad(r, k) * pred.free[j][k];
      next[r] = x;
      for (int col = 0; col < 2 * nu; ++col) {
        Scalar s = 0;
        for (int k = 0; k < kLimStates; ++k) s += d.Ad(r, k) * pred.S[j](k, col);
        S(r, col) = s;
      }
      S(r, 2 * move) += d.Bd(r, 0) * vdc;
      S(r, 2 * move + 1) += d.Bd(r, 1) * vdc;
    }
  }

  // weight (a + b'z)^2 added to 1/2 z'Hz + g'z + constant.
  std::array<Scalar, kLmpcMaxVariables> b{};
  const auto add_square = [&](Scalar weight, Scalar a) {
    if (weight == 0) return;
    for (int i = 0; i < n; ++i) {
      if (b[i] == 0) continue;
      qp.g[i] += 2 * weight * a * b[i];
      for (int j = 0; j < n; ++j) qp.hess(i, j) += 2 * weight * b[i] * b[j];
    }
    qp.constant += weight * a * a;
  };
  const auto w_at = [&](int j) { return p.reference_preview ? in.w[j] : in.w[0]; };

  // Speed error and integrated error (objective 13 and eq 14 over the prediction):
  // E_{j+1} = E_j + K (w_j - v_j), cost Q (v_{j+1} - w_{j+1})^2 + Pi E_{j+1}^2.
  Scalar e_free = in.integral_error;
  std::array<Scalar, kLmpcMaxVariables> e_gain{};
  const Scalar rho = std::cos(std::numbers::pi_v<Scalar> / Scalar(p.polygon_sides));
  for (int j = 0; j < N; ++j) {
    e_free += p.K * (w_at(j) - pred.free[j][4]);
    for (int i = 0; i < n; ++i) e_gain[i] -= p.K * pred.S[j](4, i);
    for (int i = 0; i < n; ++i) b[i] = pred.S[j + 1](4, i);
    add_square(p.Q, pred.free[j + 1][4] - w_at(j + 1));
    b = e_gain;
    add_square(p.Pi, e_free);

    // Flux magnitude, linearised along the trajectory that holds the last voltage.
    Scalar hold[2] = {pred.free[j + 1][2], pred.free[j + 1][3]};
    for (int col = 0; col < 2 * nu; ++col) {
      const Scalar z_hold = (col % 2 == 0 ? in.previous.alpha : in.previous.beta) / vdc;
      hold[0] += pred.S[j + 1](2, col) * z_hold;
      hold[1] += pred.S[j + 1](3, col) * z_hold;
    }
    const Scalar hold_magnitude = std::hypot(hold[0], hold[1]);
    Scalar dir[2] = {1, 0};  // no flux to align with yet: build it on the alpha axis
    if (hold_magnitude > Scalar(0.01) * p.flux_reference) {
      dir[0] = hold[0] / hold_magnitude;
      dir[1] = hold[1] / hold_magnitude;
    }
    for (int i = 0; i < n; ++i) b[i] = dir[0] * pred.S[j + 1](2, i) + dir[1] * pred.S[j + 1](3, i);
    add_square(p.flux_weight,
               dir[0] * pred.free[j + 1][2] + dir[1] * pred.free[j + 1][3] - p.flux_reference);
  }
  // Voltage increments R |V_j - V_{j-1}|^2, V_{-1} = the last applied voltage.
  for (int j = 0; j < nu; ++j)
    for (int axis = 0; axis < 2; ++axis) {
      b = {};
      b[2 * j + axis] = vdc;
      Scalar a = 0;
      if (j == 0) {
        a = -(axis == 0 ? in.previous.alpha : in.previous.beta);
      } else {
        b[2 * (j - 1) + axis] = -vdc;
      }
      add_square(p.R, a);
    }
  // Slacks: linear (exact penalty) and quadratic (strict convexity) weights.
  qp.hess(flux_slack, flux_slack) += 2 * p.slack_quadratic;
  qp.hess(current_slack, current_slack) += 2 * p.slack_quadratic;
  qp.g[flux_slack] += p.slack_linear;
  qp.g[current_slack] += p.slack_linear;

  // Constraints.
  for (int i = 0; i < qp.m * n; ++i) qp.G[i] = 0;
  int r = 0;
  for (int j = 0; j < nu; ++j)
    for (int k = 0; k < 6; ++k, ++r) {  // hexagon, no over-modulation
      const AlphaBeta<Scalar> nk = detail::hexagon_normal<Scalar>(k);
      qp.row(r)[2 * j] = nk.alpha;
      qp.row(r)[2 * j + 1] = nk.beta;
      qp.h[r] = std::numbers::sqrt3_v<Scalar> / 2;
    }
  // Polygons inscribed in the circles |lambda_r| = flux_max, |i_s| = current_max: edge k at
  // angle 2 pi k / sides, distance limit cos(pi/sides). Each row scaled by that distance:
  // n . x_j / (rho limit) - s <= 1.
  const struct {
    int first_state, slack;
    Scalar limit;
  } circles[2] = {{2, flux_slack, p.flux_max}, {0, current_slack, p.current_max}};
  for (const auto& c : circles)
    for (int j = 1; j <= N; ++j)
      for (int k = 0; k < p.polygon_sides; ++k, ++r) {
        const Scalar angle = 2 * std::numbers::pi_v<Scalar> * Scalar(k) / Scalar(p.polygon_sides);
        const Scalar na = std::cos(angle) / (rho * c.limit), nb = std::sin(angle) / (rho * c.limit);
        Scalar* row = qp.row(r);
        for (int i = 0; i < 2 * nu; ++i)
          row[i] = na * pred.S[j](c.first_state, i) + nb * pred.S[j](c.first_state + 1, i);
        row[c.slack] = -1;
        qp.h[r] = 1 - na * pred.free[j][c.first_state] - nb * pred.free[j][c.first_state + 1];
      }
  qp.row(r)[flux_slack] = -1;  // s >= 0
  qp.h[r++] = 0;
  qp.row(r)[current_slack] = -1;
  qp.h[r++] = 0;
}

/// KKT residuals of (z, mu) for the QP: stationarity |H z + g + G' mu|_inf, primal
/// feasibility max(G z - h, 0), dual feasibility max(-mu, 0), complementarity max |mu_i (h - G
/// z)_i|.
template <typename Scalar>
struct KktResiduals {
  Scalar stationarity = 0, primal = 0, dual = 0, complementarity = 0;
};

template <typename Scalar>
constexpr KktResiduals<Scalar> kkt_residuals(const LmpcQp<Scalar>& qp, const Scalar* z,
                                             const Scalar* mu) {
  KktResiduals<Scalar> k;
  std::array<Scalar, kLmpcMaxVariables> grad{};
  for (int i = 0; i < qp.n; ++i) {
    grad[i] = qp.g[i];
    for (int j = 0; j < qp.n; ++j) grad[i] += qp.hess(i, j) * z[j];
  }
  for (int r = 0; r < qp.m; ++r) {
    Scalar gz = 0;
    for (int j = 0; j < qp.n; ++j) {
      gz += qp.row(r)[j] * z[j];
      grad[j] += qp.row(r)[j] * mu[r];
    }
    k.primal = std::fmax(k.primal, gz - qp.h[r]);
    k.dual = std::fmax(k.dual, -mu[r]);
    k.complementarity = std::fmax(k.complementarity, std::fabs(mu[r] * (qp.h[r] - gz)));
  }
  for (int i = 0; i < qp.n; ++i) k.stationarity = std::fmax(k.stationarity, std::fabs(grad[i]));
  return k;
}

}  // namespace enmpc
