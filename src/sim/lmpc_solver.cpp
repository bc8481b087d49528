// The tailored active-set solver behind the solver interface (Ipopt's is lmpc_ipopt.cpp).

#include "lmpc_solver.hpp"
#include "enmpc/control/lmpc_active_set.hpp"

namespace enmpc::sim {
namespace {

class ActiveSetQpSolver final : public LmpcQpSolver {
 public:
  explicit ActiveSetQpSolver(int max_iterations) : max_iterations_(max_iterations) {}
  // A dual method starts from the unconstrained minimum: it takes no starting point.
  void solve(const LmpcQp<double>& qp, const double*, const double*, LmpcQpSolution& out) override {
    const ActiveSetResult<double> r =
        solver_.solve(qp, max_iterations_, out.z.data(), out.mu.data());
    out.iterations = r.iterations;
    out.converged = r.converged;
    out.objective = qp.objective(out.z.data());
  }

 private:
  LmpcActiveSet<double> solver_;
  int max_iterations_;
};

}  // namespace

std::unique_ptr<LmpcQpSolver> make_active_set_qp_solver(int max_iterations) {
  return std::make_unique<ActiveSetQpSolver>(max_iterations);
}

}  // namespace enmpc::sim
