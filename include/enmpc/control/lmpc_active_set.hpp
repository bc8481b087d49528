#pragma once
/// @file
/// A dense dual active-set solver for the strictly convex QP of the linearised MPC,
///   minimise 1/2 z'Hz + g'z  subject to  G z <= h,
/// after Goldfarb and Idnani, "A numerically stable dual method for solving strictly convex
/// quadratic programs", Math. Programming 27 (1983) 1-33. It starts from the unconstrained
/// minimum -H^-1 g and adds the most violated constraint at a time, keeping J'N = [R; 0] with
/// J = L^-T Q (H = L L') by Givens rotations. Fixed-size storage, no heap, no exceptions.
/// Validated against Ipopt on recorded closed-loop QPs (tests/test_lmpc_solvers.cpp).

#include <array>
#include <cmath>

#include "enmpc/control/lmpc_qp.hpp"

namespace enmpc {

template <typename Scalar>
struct ActiveSetResult {
  bool converged = false;  ///< optimum found within the iteration limit
  bool infeasible = false;
  int iterations = 0;
  int active = 0;  ///< constraints in the final active set
};

template <typename Scalar>
class LmpcActiveSet {
  static constexpr int kN = kLmpcMaxVariables;

 public:
  /// Solves `qp`; z gets qp.n entries, mu qp.m multipliers (>= 0, zero off the active set).
  ActiveSetResult<Scalar> solve(const LmpcQp<Scalar>& qp, int max_iterations, Scalar* z,
                                Scalar* mu) {
    ActiveSetResult<Scalar> result;
    const int n = qp.n;
    n_ = n;
    for (int r = 0; r < qp.m; ++r) mu[r] = 0;
    if (!factor(qp)) return result;
    // x = -H^-1 g = -J J' g.
    std::array<Scalar, kN> jg{};
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) jg[j] += J_[i][j] * qp.g[i];
    for (int i = 0; i < n; ++i) {
      z[i] = 0;
      for (int j = 0; j < n; ++j) z[i] -= J_[i][j] * jg[j];
    }
    q_ = 0;
    std::array<Scalar, kN + 1> u_plus{};
    std::array<Scalar, kN> d{}, step{}, r_dir{};
    while (true) {
      // Step 1: the most violated constraint (largest G_p z - h_p, scaled rows).
      int p = -1;
      Scalar worst = kFeasibilityTolerance;
      for (int r = 0; r < qp.m; ++r) {
        if (is_active(r)) continue;
        const Scalar s = dot(qp.row(r), z) - qp.h[r];
        if (s > worst) {
          worst = s;
          p = r;
        }
      }
      if (p < 0) {
        result.converged = true;
        break;
      }
      for (int i = 0; i < q_; ++i) u_plus[i] = u_[i];
      u_plus[q_] = 0;
      // Step 2: move towards satisfying p, dropping constraints whose multiplier hits zero.
      while (true) {
        if (++result.iterations > max_iterations) return finish(result, qp, mu);
        // n_p = -G_p in Goldfarb-Idnani's n'x >= b form.
        for (int j = 0; j < n; ++j) {
          d[j] = 0;
          for (int i = 0; i < n; ++i) d[j] -= J_[i][j] * qp.row(p)[i];
        }
        for (int i = 0; i < n; ++i) {
          step[i] = 0;
          for (int j = q_; j < n; ++j) step[i] += J_[i][j] * d[j];
        }
        for (int i = q_ - 1; i >= 0; --i) {  // R r = d1
          Scalar sum = d[i];
          for (int j = i + 1; j < q_; ++j) sum -= R_[i][j] * r_dir[j];
          r_dir[i] = sum / R_[i][i];
        }
        // Partial (dual) step: the first active multiplier to reach zero.
        Scalar t1 = kInfinity;
        int drop = -1;
        for (int i = 0; i < q_; ++i)
          if (r_dir[i] > 0 && u_plus[i] / r_dir[i] < t1) {
            t1 = u_plus[i] / r_dir[i];
            drop = i;
          }
        // Full (primal) step: constraint p satisfied with equality.
        Scalar t2 = kInfinity;
        Scalar step_norm = 0, zn = 0;
        for (int i = 0; i < n; ++i) {
          step_norm += step[i] * step[i];
          zn -= step[i] * qp.row(p)[i];
        }
        const Scalar violation = dot(qp.row(p), z) - qp.h[p];  // = -(n_p'z - b_p) > 0
        if (step_norm > kStepTolerance && zn > 0) t2 = violation / zn;
        const Scalar t = t1 < t2 ? t1 : t2;
        if (t >= kInfinity) {
          result.infeasible = true;
          return finish(result, qp, mu);
        }
        if (t2 >= kInfinity) {  // dual step only
          for (int i = 0; i < q_; ++i) u_plus[i] -= t * r_dir[i];
          u_plus[q_] += t;
          drop_constraint(drop, u_plus);
          continue;
        }
        for (int i = 0; i < n; ++i) z[i] += t * step[i];
        for (int i = 0; i < q_; ++i) u_plus[i] -= t * r_dir[i];
        u_plus[q_] += t;
        if (t == t2) {
          if (!add_constraint(p, d)) {
            result.infeasible = true;
            return finish(result, qp, mu);
          }
          for (int i = 0; i < q_; ++i) u_[i] = u_plus[i];
          break;
        }
        drop_constraint(drop, u_plus);
      }
    }
    return finish(result, qp, mu);
  }

 private:
  static constexpr Scalar kInfinity = Scalar(1e300);
  static constexpr Scalar kFeasibilityTolerance = Scalar(1e-12);
  static constexpr Scalar kStepTolerance = Scalar(1e-28);

  Scalar dot(const Scalar* row, const Scalar* z) const {
    Scalar s = 0;
    for (int i = 0; i < n_; ++i) s += row[i] * z[i];
    return s;
  }
  bool is_active(int r) const {
    for (int i = 0; i < q_; ++i)
      if (active_[i] == r) return true;
    return false;
  }
  ActiveSetResult<Scalar>& finish(ActiveSetResult<Scalar>& result, const LmpcQp<Scalar>&,
                                  Scalar* mu) const {
    for (int i = 0; i < q_; ++i) mu[active_[i]] = u_[i];
    result.active = q_;
    return result;
  }

  /// H = L L' (Cholesky), J = L^-T; false if H is not positive definite.
  bool factor(const LmpcQp<Scalar>& qp) {
    const int n = n_;
    std::array<std::array<Scalar, kN>, kN> L{};
    for (int j = 0; j < n; ++j) {
      Scalar diag = qp.hess(j, j);
      for (int k = 0; k < j; ++k) diag -= L[j][k] * L[j][k];
      if (!(diag > 0)) return false;
      L[j][j] = std::sqrt(diag);
      for (int i = j + 1; i < n; ++i) {
        Scalar s = qp.hess(i, j);
        for (int k = 0; k < j; ++k) s -= L[i][k] * L[j][k];
        L[i][j] = s / L[j][j];
      }
    }
    // J = (L^-1)': solve L X = I column by column, J[i][j] = X[j][i].
    for (int c = 0; c < n; ++c) {
      std::array<Scalar, kN> x{};
      for (int i = 0; i < n; ++i) {
        Scalar s = i == c ? Scalar(1) : Scalar(0);
        for (int k = 0; k < i; ++k) s -= L[i][k] * x[k];
        x[i] = s / L[i][i];
      }
      for (int i = 0; i < n; ++i) J_[c][i] = x[i];
    }
    return true;
  }

  /// Appends constraint p (d = J' n_p): rotations zero d below position q, R gains column q.
  bool add_constraint(int p, std::array<Scalar, kN>& d) {
    const int n = n_;
    for (int j = n - 1; j > q_; --j) {
      const Scalar a = d[j - 1], b = d[j];
      const Scalar hyp = std::hypot(a, b);
      if (hyp == 0) continue;
      const Scalar cc = a / hyp, ss = b / hyp;
      d[j - 1] = hyp;
      d[j] = 0;
      for (int k = 0; k < n; ++k) {
        const Scalar t1 = J_[k][j - 1], t2 = J_[k][j];
        J_[k][j - 1] = cc * t1 + ss * t2;
        J_[k][j] = -ss * t1 + cc * t2;
      }
    }
    Scalar scale = 0;
    for (int i = 0; i <= q_; ++i) scale = std::fmax(scale, std::fabs(d[i]));
    if (!(std::fabs(d[q_]) > Scalar(1e-14) * (scale + 1))) return false;  // dependent
    for (int i = 0; i <= q_; ++i) R_[i][q_] = d[i];
    active_[q_] = p;
    ++q_;
    return true;
  }

  /// Removes the k-th active constraint; rotations restore R to upper triangular form.
  void drop_constraint(int k, std::array<Scalar, kN + 1>& u_plus) {
    const int n = n_;
    for (int c = k; c < q_ - 1; ++c) {
      for (int i = 0; i < q_; ++i) R_[i][c] = R_[i][c + 1];
      active_[c] = active_[c + 1];
      u_plus[c] = u_plus[c + 1];
      u_[c] = u_[c + 1];
    }
    u_plus[q_ - 1] = u_plus[q_];  // the multiplier of the constraint being added
    for (int i = 0; i < q_; ++i) R_[i][q_ - 1] = 0;
    for (int j = k; j < q_ - 1; ++j) {
      const Scalar a = R_[j][j], b = R_[j + 1][j];
      const Scalar hyp = std::hypot(a, b);
      if (hyp == 0) continue;
      const Scalar cc = a / hyp, ss = b / hyp;
      R_[j][j] = hyp;
      R_[j + 1][j] = 0;
      for (int c = j + 1; c < q_ - 1; ++c) {
        const Scalar t1 = R_[j][c], t2 = R_[j + 1][c];
        R_[j][c] = cc * t1 + ss * t2;
        R_[j + 1][c] = -ss * t1 + cc * t2;
      }
      for (int r = 0; r < n; ++r) {
        const Scalar t1 = J_[r][j], t2 = J_[r][j + 1];
        J_[r][j] = cc * t1 + ss * t2;
        J_[r][j + 1] = -ss * t1 + cc * t2;
      }
    }
    --q_;
  }

  int n_ = 0;
  int q_ = 0;  ///< active constraints
  std::array<std::array<Scalar, kN>, kN> J_{};
  std::array<std::array<Scalar, kN>, kN> R_{};
  std::array<Scalar, kN> u_{};    ///< multipliers of the active set
  std::array<int, kN> active_{};  ///< row indices of the active set
};

}  // namespace enmpc
