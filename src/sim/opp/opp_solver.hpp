#pragma once
// One local optimal pulse pattern: from a seed, Ipopt minimises the harmonic flux J of
// harmonic_flux.hpp over the d angles subject to u_1 = m, 0 ≤ α1 ≤ … ≤ αd ≤ π/2, with the exact
// gradient and Hessian of the closed form. The first level stays the seed's.

#include <memory>
#include <optional>

#include "pulse_pattern.hpp"

namespace enmpc::sim::opp {

struct OppSolution {
  PulsePattern pattern;
  double flux_distortion = 0;  // σ (harmonic_flux.hpp)
};

class OppSolver {
 public:
  OppSolver();
  ~OppSolver();
  OppSolver(const OppSolver&) = delete;
  OppSolver& operator=(const OppSolver&) = delete;

  // The local optimum reached from `seed` at modulation index m, or nothing when Ipopt does not
  // converge or the result misses u_1 = m by more than 1e-10.
  std::optional<OppSolution> solve(double m, const PulsePattern& seed);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace enmpc::sim::opp
