#pragma once
/// @file
/// Exact minimisation of an integer least-squares problem over the two-level switch positions,
///   J(U) = || t - V U ||^2,  U in {0,1}^n,  V upper triangular (n <= kMaxDim),
/// the lattice form of a long-horizon finite-control-set MPC cost (current_mpc_lattice.hpp), by
/// the sphere decoder of Geyer & Quevedo (IEEE TPEL 29(12), 2014): a depth-first search that
/// fixes U_{n-1} first (row i of V U involves U_i..U_{n-1} only), tries the nearer of the two
/// values first (Schnorr-Euchner order, so the first leaf reached is the Babai estimate) and
/// drops every branch whose partial cost already exceeds the best leaf's (the sphere's radius
/// shrinks with each better leaf). An incumbent (the previous solution shifted) starts the
/// radius small.
///
/// Exact in floating point too: a leaf's cost is accumulated in exactly the order of
/// lattice_cost(), and adding non-negative terms never lowers a rounded sum, so a dropped
/// branch cannot hold a leaf of lower or equal cost. Ties (bitwise-equal costs) go to the lowest
/// index sum_j U_j 2^j, the order of an exhaustive enumeration that keeps the first minimum.
/// No heap, no exceptions: the state lives in fixed arrays.

#include <array>
#include <cstdint>
#include <limits>

namespace enmpc {

/// The problem: the first n rows and columns of V (upper triangular) and of t are used.
template <typename Scalar, int kMaxDim>
struct Lattice {
  int n = 0;
  std::array<std::array<Scalar, kMaxDim>, kMaxDim> V{};  ///< V[i][j] = 0 for j < i
  std::array<Scalar, kMaxDim> target{};                  ///< t
};

/// A point U of {0,1}^n (entries beyond n unused).
template <int kMaxDim>
struct LatticePoint {
  std::array<std::uint8_t, kMaxDim> entries{};
  constexpr std::uint8_t& operator[](int j) { return entries[j]; }
  constexpr std::uint8_t operator[](int j) const { return entries[j]; }
  friend constexpr bool operator==(const LatticePoint&, const LatticePoint&) = default;
};

/// Row i's residual t_i - sum_{j >= i} V_ij U_j, summed from column n-1 down to column i.
template <typename Scalar, int kMaxDim>
constexpr Scalar lattice_row_residual(const Lattice<Scalar, kMaxDim>& L,
                                      const LatticePoint<kMaxDim>& u, int i) {
  Scalar r = L.target[i];
  for (int j = L.n - 1; j >= i; --j) r -= L.V[i][j] * Scalar(u[j]);
  return r;
}

/// J(U), the squared residuals summed from row n-1 down to row 0 (the search's order).
template <typename Scalar, int kMaxDim>
constexpr Scalar lattice_cost(const Lattice<Scalar, kMaxDim>& L, const LatticePoint<kMaxDim>& u) {
  Scalar cost = 0;
  for (int i = L.n - 1; i >= 0; --i) {
    const Scalar r = lattice_row_residual(L, u, i);
    cost += r * r;
  }
  return cost;
}

/// Whether index(a) < index(b), index = sum_j U_j 2^j over the first n entries.
template <int kMaxDim>
constexpr bool lower_index(const LatticePoint<kMaxDim>& a, const LatticePoint<kMaxDim>& b, int n) {
  for (int j = n - 1; j >= 0; --j)
    if (a[j] != b[j]) return a[j] < b[j];
  return false;
}

template <typename Scalar, int kMaxDim>
struct SphereDecoderResult {
  LatticePoint<kMaxDim> u{};
  Scalar cost = std::numeric_limits<Scalar>::infinity();
  long nodes = 0;         ///< partial assignments evaluated (an exhaustive tree has 2^(n+1) - 2)
  bool complete = false;  ///< false if the node budget stopped the search: u is the best found
};

/// The minimiser of J over {0,1}^n. `incumbent` (nullptr: none) sets the initial radius.
/// `node_budget` > 0 bounds the nodes evaluated after the first leaf (the Babai estimate is
/// always reached, in n nodes); 0 means no bound.
template <typename Scalar, int kMaxDim>
constexpr SphereDecoderResult<Scalar, kMaxDim> sphere_decode(
    const Lattice<Scalar, kMaxDim>& L, const LatticePoint<kMaxDim>* incumbent = nullptr,
    long node_budget = 0) {
  SphereDecoderResult<Scalar, kMaxDim> best;
  const int n = L.n;
  if (n <= 0 || n > kMaxDim) return best;
  bool have_best = false;
  if (incumbent) {
    best.u = *incumbent;
    best.cost = lattice_cost(L, best.u);
    have_best = true;
  }
  LatticePoint<kMaxDim> u{};
  std::array<Scalar, kMaxDim + 1> partial{};  // partial[i]: cost of rows i..n-1; partial[n] = 0
  std::array<Scalar, kMaxDim> centre{};       // row i's residual before its own term
  std::array<std::uint8_t, kMaxDim> first{};  // the nearer value at row i, tried first
  std::array<std::uint8_t, kMaxDim> tried{};  // children of row i evaluated so far (0, 1, 2)

  const auto enter = [&](int i) {
    Scalar r = L.target[i];
    for (int j = n - 1; j > i; --j) r -= L.V[i][j] * Scalar(u[j]);
    centre[i] = r;
    const Scalar r1 = r - L.V[i][i] * Scalar(1);
    first[i] = (r1 * r1 < r * r) ? 1 : 0;  // equal distance: 0 first (the lower index)
    tried[i] = 0;
  };

  int i = n - 1;
  enter(i);
  while (true) {
    if (tried[i] == 2) {  // both values of row i done: back up
      if (++i == n) break;
      continue;
    }
    if (have_best && node_budget > 0 && best.nodes >= node_budget) return best;
    const std::uint8_t b = tried[i] == 0 ? first[i] : std::uint8_t(1 - first[i]);
    ++tried[i];
    ++best.nodes;
    // The same operations as lattice_row_residual (its last term is V_ii U_i).
    const Scalar r = centre[i] - L.V[i][i] * Scalar(b);
    const Scalar cost = partial[i + 1] + r * r;
    if (have_best && cost > best.cost) continue;  // outside the sphere
    u[i] = b;
    partial[i] = cost;
    if (i > 0) {
      enter(--i);
      continue;
    }
    if (!have_best || cost < best.cost || (cost == best.cost && lower_index(u, best.u, n))) {
      const long nodes = best.nodes;
      best.u = u;
      best.cost = cost;
      best.nodes = nodes;
      have_best = true;
    }
  }
  best.complete = true;
  return best;
}

}  // namespace enmpc
