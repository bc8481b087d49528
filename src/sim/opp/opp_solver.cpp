#include "opp_solver.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>
#include <vector>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

#include "harmonic_flux.hpp"

namespace enmpc::sim::opp {
namespace {

using Ipopt::Index;
using Ipopt::Number;
constexpr double kPi = std::numbers::pi;

// Variables α1..αd; constraint 0: u_1 / first_level = 4/π (1 + 2 Σ (-1)^i cos α_i); rows
// 1..d-1: α_{i+1} - α_i ≥ 0. The objective is J / J(seed), so Ipopt sees numbers near 1.
class OppNlp final : public Ipopt::TNLP {
 public:
  std::vector<double> seed, result;
  double target = 0, scale = 1;
  bool finished = false;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(seed.size());
    m = n;  // the fundamental and n - 1 orderings
    nnz_jac_g = n + 2 * (n - 1);
    nnz_h_lag = n * (n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = 0.0;
      x_u[i] = kPi / 2;
    }
    g_l[0] = g_u[0] = target;
    for (Index r = 1; r < n; ++r) {
      g_l[r] = 0.0;
      g_u[r] = 2e19;  // above nlp_upper_bound_inf: no upper bound
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = seed[i];
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& value) override {
    value = harmonic_flux_squared(std::vector<double>(x, x + n)) * scale;
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    harmonic_flux_squared(std::vector<double>(x, x + n), grad, nullptr);
    for (Index i = 0; i < n; ++i) grad[i] *= scale;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index, Number* g) override {
    double sum = 1.0;
    for (Index i = 0; i < n; ++i) sum += 2.0 * (i % 2 == 0 ? -1.0 : 1.0) * std::cos(x[i]);
    g[0] = 4.0 / kPi * sum;
    for (Index r = 1; r < n; ++r) g[r] = x[r] - x[r - 1];
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    Index k = 0;
    for (Index i = 0; i < n; ++i, ++k) {
      if (values) {
        values[k] = -8.0 / kPi * (i % 2 == 0 ? -1.0 : 1.0) * std::sin(x[i]);
      } else {
        rows[k] = 0;
        cols[k] = i;
      }
    }
    for (Index r = 1; r < n; ++r)
      for (Index j : {r - 1, r}) {
        if (values) {
          values[k] = j == r ? 1.0 : -1.0;
        } else {
          rows[k] = r;
          cols[k] = j;
        }
        ++k;
      }
    return true;
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index, Index* rows, Index* cols, Number* values) override {
    if (!values) {
      Index k = 0;
      for (Index i = 0; i < n; ++i)
        for (Index j = 0; j <= i; ++j, ++k) {
          rows[k] = i;
          cols[k] = j;
        }
      return true;
    }
    std::vector<double> hessian(static_cast<std::size_t>(n * n));
    std::vector<double> gradient(static_cast<std::size_t>(n));
    harmonic_flux_squared(std::vector<double>(x, x + n), gradient.data(), hessian.data());
    Index k = 0;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j, ++k) {
        values[k] = obj_factor * scale * hessian[i * n + j];
        if (i == j)  // the fundamental's curvature; the orderings are linear
          values[k] += lambda[0] * (-8.0 / kPi) * (i % 2 == 0 ? -1.0 : 1.0) * std::cos(x[i]);
      }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    finished = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    result.assign(x, x + n);
  }
};

}  // namespace

struct OppSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new OppNlp;
  bool ok = false;
};

OppSolver::OppSolver() : impl_(std::make_unique<Impl>()) {
  Ipopt::OptionsList& o = *impl_->app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetIntegerValue("max_iter", 200);
  o.SetNumericValue("tol", 1e-10);
  o.SetNumericValue("constr_viol_tol", 1e-12);
  o.SetNumericValue("acceptable_tol", 1e-9);
  o.SetNumericValue("bound_relax_factor", 0.0);  // the bounds as stated
  o.SetStringValue("mu_strategy", "adaptive");
  // No options file: a stray ipopt.opt in the working folder must not change the table.
  impl_->ok = impl_->app->Initialize("") == Ipopt::Solve_Succeeded;
}

OppSolver::~OppSolver() = default;

std::optional<OppSolution> OppSolver::solve(double m, const PulsePattern& seed) {
  if (!impl_->ok) return std::nullopt;
  if (seed.angles.empty()) {  // six-step: nothing to choose
    if (std::abs(modulation_index(seed) - m) > 1e-10) return std::nullopt;
    return OppSolution{seed, flux_distortion(seed)};
  }
  OppNlp& nlp = static_cast<OppNlp&>(*Ipopt::GetRawPtr(impl_->nlp));
  nlp.seed = seed.angles;
  for (double& a : nlp.seed) a = std::clamp(a, 0.0, kPi / 2);
  std::sort(nlp.seed.begin(), nlp.seed.end());
  nlp.target = m / seed.first_level;
  nlp.scale = 1.0 / std::max(harmonic_flux_squared(nlp.seed), 1e-12);
  nlp.finished = false;
  try {
    impl_->app->OptimizeTNLP(impl_->nlp);
  } catch (...) {  // Ipopt's own exception types do not derive from std::exception
    return std::nullopt;
  }
  if (!nlp.finished) return std::nullopt;
  OppSolution solution{{seed.first_level, nlp.result}, 0.0};
  for (double& a : solution.pattern.angles) a = std::clamp(a, 0.0, kPi / 2);
  for (std::size_t i = 1; i < solution.pattern.angles.size(); ++i)
    solution.pattern.angles[i] =
        std::max(solution.pattern.angles[i], solution.pattern.angles[i - 1]);
  if (!(std::abs(modulation_index(solution.pattern) - m) <= 1e-10)) return std::nullopt;
  solution.flux_distortion = flux_distortion(solution.pattern);
  return solution;
}

}  // namespace enmpc::sim::opp
