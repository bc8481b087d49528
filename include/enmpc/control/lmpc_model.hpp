#pragma once
/// @file
/// The LIM of eqs 1-5 linearised around a state and a voltage, and made discrete over one
/// period: x(k+1) = Ad x(k) + Bd V(k) + cd. Used by the linearised MPC (lmpc_qp.hpp).
///
/// State order x = (i_alpha, i_beta, lambda_alpha, lambda_beta, v), input V = (V_alpha, V_beta).
/// The right-hand side f(x, V) is derivative() of lim_dynamics.hpp, its Jacobians are below:
///   df1/dx = [-a, 0, b, s v, s lambda_beta]              a = current_decay, b = flux_to_current
///   df2/dx = [0, -a, -s v, b, -s lambda_alpha]           s = speed_to_current
///   df3/dx = [m, 0, -d, -r v, -r lambda_beta]            m = current_to_flux, d = flux_decay
///   df4/dx = [0, m, r v, -d, r lambda_alpha]             r = flux_rotation
///   df5/dx = kf/M [-lambda_beta, lambda_alpha, i_beta, -i_alpha, 0] - [0, 0, 0, 0, D/M]
///   df/dV  = 1/(sigma Ls) [e1 e2]
/// The affine model about (x0, V0): dx/dt = A x + B V + c with c = f(x0, V0) - A x0 - B V0.

#include <array>
#include <cmath>

#include "enmpc/control/lmpc_params.hpp"
#include "enmpc/model/lim_dynamics.hpp"

namespace enmpc {

inline constexpr int kLimStates = 5;

/// A dense row-major matrix of fixed size.
template <typename Scalar, int Rows, int Cols>
struct Matrix {
  std::array<Scalar, Rows * Cols> a{};
  constexpr Scalar& operator()(int r, int c) { return a[r * Cols + c]; }
  constexpr Scalar operator()(int r, int c) const { return a[r * Cols + c]; }
};

namespace detail {
/// The state as the vector x of the file comment.
template <typename Scalar>
constexpr std::array<Scalar, kLimStates> to_vector(const LimState<Scalar>& x) {
  return {x.i_alpha, x.i_beta, x.lambda_alpha, x.lambda_beta, x.v};
}
}  // namespace detail

template <typename Scalar>
struct LinearisedLim {
  Matrix<Scalar, kLimStates, kLimStates> A{};  ///< df/dx [1/s, ...]
  Matrix<Scalar, kLimStates, 2> B{};           ///< df/dV [A/(V s)]
  std::array<Scalar, kLimStates> c{};          ///< f(x0, V0) - A x0 - B V0
};

/// Analytic Jacobians of eqs 1-5 at (x0, V0) with load F_L (which enters c only).
template <typename Scalar>
constexpr LinearisedLim<Scalar> linearise(const LimCoefficients<Scalar>& m,
                                          const LimState<Scalar>& x0, AlphaBeta<Scalar> v0,
                                          Scalar load) {
  LinearisedLim<Scalar> lin;
  auto& A = lin.A;
  const Scalar a = m.current_decay, b = m.flux_to_current, s = m.speed_to_current;
  const Scalar cf = m.current_to_flux, d = m.flux_decay, r = m.flux_rotation;
  const Scalar kfm = m.kf * m.inverse_mass;
  // eq 1
  A(0, 0) = -a;
  A(0, 2) = b;
  A(0, 3) = s * x0.v;
  A(0, 4) = s * x0.lambda_beta;
  // eq 2
  A(1, 1) = -a;
  A(1, 2) = -s * x0.v;
  A(1, 3) = b;
  A(1, 4) = -s * x0.lambda_alpha;
  // eq 3
  A(2, 0) = cf;
  A(2, 2) = -d;
  A(2, 3) = -r * x0.v;
  A(2, 4) = -r * x0.lambda_beta;
  // eq 4
  A(3, 1) = cf;
  A(3, 2) = r * x0.v;
  A(3, 3) = -d;
  A(3, 4) = r * x0.lambda_alpha;
  // eqs 5-6
  A(4, 0) = -kfm * x0.lambda_beta;
  A(4, 1) = kfm * x0.lambda_alpha;
  A(4, 2) = kfm * x0.i_beta;
  A(4, 3) = -kfm * x0.i_alpha;
  A(4, 4) = -m.friction_per_mass;
  lin.B(0, 0) = m.voltage_gain;  // eq 1
  lin.B(1, 1) = m.voltage_gain;  // eq 2
  const auto f = detail::to_vector(derivative(m, x0, v0, load));
  const auto x = detail::to_vector(x0);
  for (int i = 0; i < kLimStates; ++i) {
    Scalar ax = 0;
    for (int j = 0; j < kLimStates; ++j) ax += A(i, j) * x[j];
    lin.c[i] = f[i] - ax - lin.B(i, 0) * v0.alpha - lin.B(i, 1) * v0.beta;
  }
  return lin;
}

template <typename Scalar>
struct DiscreteLim {
  Matrix<Scalar, kLimStates, kLimStates> Ad{};
  Matrix<Scalar, kLimStates, 2> Bd{};   ///< [A/V, ...] per volt held over the period
  std::array<Scalar, kLimStates> cd{};  ///< affine term over the period
};

namespace detail {
/// exp(M) of a small square matrix: scaling and squaring with an 18-term Taylor series
/// (after scaling ||M||_inf <= 1/2, so the truncation error is below 1/2^19/19! ~ 1e-23).
template <typename Scalar, int Size>
constexpr Matrix<Scalar, Size, Size> matrix_exponential(Matrix<Scalar, Size, Size> M) {
  Scalar norm = 0;
  for (int i = 0; i < Size; ++i) {
    Scalar row = 0;
    for (int j = 0; j < Size; ++j) row += std::fabs(M(i, j));
    norm = std::fmax(norm, row);
  }
  int squarings = 0;
  while (norm > Scalar(0.5) && squarings < 60) {
    norm /= 2;
    ++squarings;
  }
  const Scalar scale = std::ldexp(Scalar(1), -squarings);
  for (Scalar& x : M.a) x *= scale;
  Matrix<Scalar, Size, Size> result{}, term{};
  for (int i = 0; i < Size; ++i) result(i, i) = term(i, i) = 1;
  for (int order = 1; order <= 18; ++order) {
    Matrix<Scalar, Size, Size> next{};
    for (int i = 0; i < Size; ++i)
      for (int k = 0; k < Size; ++k) {
        const Scalar t = term(i, k);
        if (t == 0) continue;
        for (int j = 0; j < Size; ++j) next(i, j) += t * M(k, j);
      }
    for (int i = 0; i < Size * Size; ++i) {
      term.a[i] = next.a[i] / Scalar(order);
      result.a[i] += term.a[i];
    }
  }
  for (int s = 0; s < squarings; ++s) {
    Matrix<Scalar, Size, Size> square{};
    for (int i = 0; i < Size; ++i)
      for (int k = 0; k < Size; ++k)
        for (int j = 0; j < Size; ++j) square(i, j) += result(i, k) * result(k, j);
    result = square;
  }
  return result;
}
}  // namespace detail

/// The affine model over one period `dt` [s] with V held.
/// Zero-order hold: exp([A B c; 0 0 0] dt) = [Ad Bd cd; 0 I 0] (Van Loan's block form).
/// Euler: Ad = I + A dt, Bd = B dt, cd = c dt.
template <typename Scalar>
constexpr DiscreteLim<Scalar> discretise(const LinearisedLim<Scalar>& lin, Scalar dt,
                                         LmpcDiscretisation method) {
  DiscreteLim<Scalar> out;
  if (method == LmpcDiscretisation::kEuler) {
    for (int i = 0; i < kLimStates; ++i) {
      for (int j = 0; j < kLimStates; ++j) out.Ad(i, j) = (i == j ? 1 : 0) + lin.A(i, j) * dt;
      out.Bd(i, 0) = lin.B(i, 0) * dt;
      out.Bd(i, 1) = lin.B(i, 1) * dt;
      out.cd[i] = lin.c[i] * dt;
    }
    return out;
  }
  constexpr int kSize = kLimStates + 3;
  Matrix<Scalar, kSize, kSize> M{};
  for (int i = 0; i < kLimStates; ++i) {
    for (int j = 0; j < kLimStates; ++j) M(i, j) = lin.A(i, j) * dt;
    M(i, kLimStates) = lin.B(i, 0) * dt;
    M(i, kLimStates + 1) = lin.B(i, 1) * dt;
    M(i, kLimStates + 2) = lin.c[i] * dt;
  }
  const Matrix<Scalar, kSize, kSize> E = detail::matrix_exponential(M);
  for (int i = 0; i < kLimStates; ++i) {
    for (int j = 0; j < kLimStates; ++j) out.Ad(i, j) = E(i, j);
    out.Bd(i, 0) = E(i, kLimStates);
    out.Bd(i, 1) = E(i, kLimStates + 1);
    out.cd[i] = E(i, kLimStates + 2);
  }
  return out;
}

}  // namespace enmpc
