#pragma once
// The QP solvers the linearised MPC can use, behind one interface (docs/lmpc.md): Ipopt
// (lmpc_ipopt.cpp) and the tailored dense active-set solver (enmpc/control/lmpc_active_set.hpp).

#include <array>
#include <memory>

#include "enmpc/control/lmpc_qp.hpp"

namespace enmpc::sim {

struct LmpcQpSolution {
  std::array<double, kLmpcMaxVariables> z{};     // primal solution
  std::array<double, kLmpcMaxConstraints> mu{};  // multipliers of G z <= h (>= 0)
  double objective = 0;                          // 1/2 z'Hz + g'z + constant
  int iterations = 0;
  bool converged = false;  // false: iteration limit, numerical trouble or a non-finite answer
};

class LmpcQpSolver {
 public:
  virtual ~LmpcQpSolver() = default;
  // Solves `qp`; `warm` (may be null) is a starting point with qp.n entries and `warm_mu`
  // (may be null) its multipliers. Never throws.
  virtual void solve(const LmpcQp<double>& qp, const double* warm, const double* warm_mu,
                     LmpcQpSolution& out) = 0;
};

// Ipopt with the settings' iteration limit and tolerance.
std::unique_ptr<LmpcQpSolver> make_ipopt_qp_solver(int max_iterations, double tolerance);
// The tailored Goldfarb-Idnani dual active-set solver.
std::unique_ptr<LmpcQpSolver> make_active_set_qp_solver(int max_iterations);

}  // namespace enmpc::sim
