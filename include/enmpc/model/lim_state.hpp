#pragma once
/// @file
/// State of the LIM in the stationary alpha-beta frame (eqs 1-5).

#include <array>
#include <cmath>

namespace enmpc {

/// x = (i_alpha_s, i_beta_s, lambda_alpha_r, lambda_beta_r, v).
template <typename Scalar>
struct LimState {
  Scalar i_alpha{};       ///< primary current, alpha component [A]
  Scalar i_beta{};        ///< primary current, beta component [A]
  Scalar lambda_alpha{};  ///< secondary flux, alpha component [Wb]
  Scalar lambda_beta{};   ///< secondary flux, beta component [Wb]
  Scalar v{};             ///< mover linear velocity [m/s]

  static constexpr int kSize = 5;
  /// (i_alpha, i_beta, lambda_alpha, lambda_beta, v), for the generic integrators.
  constexpr std::array<Scalar, kSize> to_array() const {
    return {i_alpha, i_beta, lambda_alpha, lambda_beta, v};
  }
  static constexpr LimState from_array(const std::array<Scalar, kSize>& a) {
    return {a[0], a[1], a[2], a[3], a[4]};
  }

  constexpr Scalar current_magnitude() const {
    return std::sqrt(i_alpha * i_alpha + i_beta * i_beta);
  }
  constexpr Scalar flux_magnitude() const {
    return std::sqrt(lambda_alpha * lambda_alpha + lambda_beta * lambda_beta);
  }
  bool is_finite() const {
    return std::isfinite(i_alpha) && std::isfinite(i_beta) && std::isfinite(lambda_alpha) &&
           std::isfinite(lambda_beta) && std::isfinite(v);
  }
};

/// A voltage (or any) vector in the alpha-beta frame.
template <typename Scalar>
struct AlphaBeta {
  Scalar alpha{};  ///< alpha component
  Scalar beta{};   ///< beta component
};

}  // namespace enmpc
