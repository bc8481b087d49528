#pragma once
// The deterministic multi-start of the OPP table (docs/opp.md): for d switching angles, at every
// m of a grid, Ipopt from each of a fixed set of seeds (carrier-based SVPWM and sinusoidal PWM at
// carrier ratio 2d + 1 with both carrier polarities, evenly spaced angles with both first
// levels, the best pattern of d - 1 angles with a zero-width pulse added at π/2), then
// continuation in m: each m warm-started from the best of its neighbours, upwards then
// downwards. The best local optimum is kept.

#include <vector>

#include "opp_solver.hpp"

namespace enmpc::sim::opp {

// The fixed seeds at (d, m), in a fixed order.
std::vector<PulsePattern> opp_seeds(int switching_angles, double m);

// The best pattern found at every m of `m_grid` (ascending; m = 4/π gives six-step with every
// angle at π/2). `fewer` holds the best of d - 1 angles on the same grid, or is empty.
std::vector<OppSolution> optimal_pulse_patterns(int switching_angles,
                                                const std::vector<double>& m_grid,
                                                const std::vector<OppSolution>& fewer,
                                                OppSolver& solver);

}  // namespace enmpc::sim::opp
