// The QP of the linearised MPC solved by Ipopt (COIN-OR, Debian's coinor-libipopt-dev): a
// strictly convex QP with linear inequalities, so Hessian and Jacobian are constant.

#include <cmath>
#include <exception>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include "lmpc_solver.hpp"

namespace enmpc::sim {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class QpNlp final : public Ipopt::TNLP {
 public:
  const LmpcQp<double>* qp = nullptr;
  const double* warm = nullptr;
  const double* warm_mu = nullptr;
  LmpcQpSolution* out = nullptr;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = qp->n;
    m = qp->m;
    nnz_jac_g = qp->n * qp->m;
    nnz_h_lag = qp->n * (qp->n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -1e19;  // Ipopt's "no bound" (nlp_lower_bound_inf)
      x_u[i] = 1e19;
    }
    for (Index r = 0; r < m; ++r) {
      g_l[r] = -1e19;
      g_u[r] = qp->h[r];
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override {
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = warm ? warm[i] : 0.0;
    if (init_z)
      for (Index i = 0; i < n; ++i) z_L[i] = z_U[i] = 0.0;
    if (init_lambda)
      for (Index r = 0; r < m; ++r) lambda[r] = warm_mu ? warm_mu[r] : 0.0;
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& value) override {
    value = qp->objective(x);
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    for (Index i = 0; i < n; ++i) {
      grad[i] = qp->g[i];
      for (Index j = 0; j < n; ++j) grad[i] += qp->hess(i, j) * x[j];
    }
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    for (Index r = 0; r < m; ++r) {
      g[r] = 0;
      for (Index j = 0; j < n; ++j) g[r] += qp->row(r)[j] * x[j];
    }
    return true;
  }
  bool eval_jac_g(Index n, const Number*, bool, Index m, Index, Index* rows, Index* cols,
                  Number* values) override {
    Index k = 0;
    for (Index r = 0; r < m; ++r)
      for (Index j = 0; j < n; ++j, ++k) {
        if (values) {
          values[k] = qp->row(r)[j];
        } else {
          rows[k] = r;
          cols[k] = j;
        }
      }
    return true;
  }
  bool eval_h(Index n, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* rows, Index* cols, Number* values) override {
    Index k = 0;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j, ++k) {
        if (values) {
          values[k] = obj_factor * qp->hess(i, j);  // the constraints are linear
        } else {
          rows[k] = i;
          cols[k] = j;
        }
      }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index m, const Number*, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    bool finite = std::isfinite(obj_value);
    for (Index i = 0; i < n; ++i) {
      out->z[i] = x[i];
      finite = finite && std::isfinite(x[i]);
    }
    for (Index r = 0; r < m; ++r) out->mu[r] = lambda[r];
    out->objective = obj_value;
    out->converged = status == Ipopt::SUCCESS && finite;
  }
};

class IpoptQpSolver final : public LmpcQpSolver {
 public:
  IpoptQpSolver(int max_iterations, double tolerance)
      : app_(IpoptApplicationFactory()), nlp_(new QpNlp) {
    Ipopt::OptionsList& o = *app_->Options();
    o.SetIntegerValue("print_level", 0);
    o.SetStringValue("sb", "yes");  // no banner
    o.SetIntegerValue("max_iter", max_iterations);
    o.SetNumericValue("tol", tolerance);
    o.SetNumericValue("acceptable_tol", tolerance);
    o.SetNumericValue("bound_relax_factor", 0.0);  // feasibility as stated, not relaxed
    o.SetStringValue("hessian_constant", "yes");
    o.SetStringValue("jac_c_constant", "yes");
    o.SetStringValue("jac_d_constant", "yes");
    o.SetStringValue("mu_strategy", "adaptive");
    // The QP is scaled already (voltages in Vdc, limit rows in fractions of the limit); Ipopt's
    // gradient scaling would loosen `tol` by the 1e10 slack weight (measured: 3e-7 against
    // 3e-8 disagreement with the active-set solver).
    o.SetStringValue("nlp_scaling_method", "none");
    // No options file: a stray ipopt.opt in the working folder must not change results.
    ok_ = app_->Initialize("") == Ipopt::Solve_Succeeded;
  }

  void solve(const LmpcQp<double>& qp, const double* warm, const double* warm_mu,
             LmpcQpSolution& out) override {
    out = {};
    if (!ok_) return;
    QpNlp& nlp = static_cast<QpNlp&>(*Ipopt::GetRawPtr(nlp_));
    nlp.qp = &qp;
    nlp.warm = warm;
    nlp.warm_mu = warm_mu;
    nlp.out = &out;
    app_->Options()->SetStringValue("warm_start_init_point", warm_mu ? "yes" : "no");
    try {
      const Ipopt::ApplicationReturnStatus status = app_->OptimizeTNLP(nlp_);
      if (status != Ipopt::Solve_Succeeded) out.converged = false;
      if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app_->Statistics(); Ipopt::IsValid(stats))
        out.iterations = stats->IterationCount();
    } catch (const std::exception&) {
      out.converged = false;
    } catch (...) {  // Ipopt's own exception types do not derive from std::exception
      out.converged = false;
    }
  }

 private:
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  Ipopt::SmartPtr<Ipopt::TNLP> nlp_;
  bool ok_ = false;
};

}  // namespace

std::unique_ptr<LmpcQpSolver> make_ipopt_qp_solver(int max_iterations, double tolerance) {
  return std::make_unique<IpoptQpSolver>(max_iterations, tolerance);
}

}  // namespace enmpc::sim
