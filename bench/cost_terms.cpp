// How large the terms of the trade-off cost are, and how much each separates the candidates
// (studies/tradeoff/sweep_tables.md): replays the recorded closed loop of each paper
// experiment (trade-off formulation, Nu = 1) and, at every step, evaluates the 8 candidates term by
// term from the definitions of studies/tradeoff/README.md (written out here, as in
// tests/test_tradeoff.cpp).
//   build/release/bench/cost_terms [Pj]
// Prints, per experiment, medians over the steps of: each term at the optimum, each term's
// spread (max - min over the feasible candidates), and how often the flux term changes the
// decision (argmin of switching + speed terms differs from the optimum).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "recorded_states.hpp"

namespace enmpc {
namespace {

struct Terms {
  double switching = 0, speed = 0, flux = 0;
  bool feasible = true;
  double total() const { return switching + speed + flux; }
};

// One Nu = 1 candidate u: the switching term, then Q e^2 per predicted instant with a zero
// vector after the first step, then Q_lambda (|lambda_r(k+N)| - lambda*)^2. `w` already holds
// the reference shift.
Terms terms(const EnmpcParams<double>& p, LimState<double> x, int previous, int u0, const double* w,
            double load) {
  const auto model = LimCoefficients<double>::from(LimParameters<double>{});  // Table 2
  const double vdc = TwoLevelParameters<double>{}.vdc;                        // 400 V, as recorded
  Terms t;
  int u_prev = previous;
  for (int j = 0; j < p.prediction_steps; ++j) {
    const int u = j < 1 ? u0 : kZeroLow;
    if (j < 1) t.switching += p.P[0] * transitions(kSwitchStates[u_prev], kSwitchStates[u]);
    x = euler_step(model, x, primary_voltage(kSwitchStates[u], vdc), load,
                   p.step_multiples[j] * p.Ts);
    if (std::hypot(x.lambda_alpha, x.lambda_beta) > p.flux_max ||
        std::hypot(x.i_alpha, x.i_beta) > p.current_max)
      t.feasible = false;
    t.speed += p.Q * (x.v - w[j + 1]) * (x.v - w[j + 1]);
    u_prev = u;
  }
  const TradeoffObjective<double>& o = *p.tradeoff_objective();
  const double e = std::hypot(x.lambda_alpha, x.lambda_beta) - o.flux_reference;
  t.flux = o.flux_weight * e * e;
  return t;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

void report(double speed, double pj) {
  const sim::Scenario s = bench::experiment(speed, 1, CostFormulation::kTradeoff, pj);
  const EnmpcParams<double> p = bench::controller_params(s);
  const auto steps = bench::record_steps(s);
  LimEnmpc<double> controller(p);
  std::vector<double> at_opt_s, at_opt_q, at_opt_f, spread_q, spread_f, flux;
  long decisive = 0, counted = 0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (static_cast<double>(k) * p.Ts < 0.2) {  // from the end of the ramp on
      controller.step(steps[k].input);
      continue;
    }
    const double shift = controller.reference_offset();
    const int previous = controller.applied();
    const EnmpcDecision<double> d = controller.step(steps[k].input);
    std::array<double, kMaxPredictionSteps + 1> w{};
    for (int j = 0; j <= p.prediction_steps; ++j) w[j] = steps[k].input.w[j] + shift;
    std::vector<Terms> all;
    for (int u = 0; u < 8; ++u)
      all.push_back(
          terms(p, steps[k].input.measured, previous, u, w.data(), controller.load_estimate()));
    double qmin = 1e300, qmax = -1e300, fmin = 1e300, fmax = -1e300;
    int best = -1, best_without_flux = -1;
    for (int u = 0; u < 8; ++u) {
      const Terms& t = all[u];
      if (!t.feasible) continue;
      qmin = std::min(qmin, t.speed), qmax = std::max(qmax, t.speed);
      fmin = std::min(fmin, t.flux), fmax = std::max(fmax, t.flux);
      if (best < 0 || t.total() < all[best].total()) best = u;
      if (best_without_flux < 0 ||
          t.switching + t.speed < all[best_without_flux].switching + all[best_without_flux].speed)
        best_without_flux = u;
    }
    if (best < 0 || !d.feasible) continue;
    ++counted;
    decisive += best != best_without_flux;
    at_opt_s.push_back(all[best].switching);
    at_opt_q.push_back(all[best].speed);
    at_opt_f.push_back(all[best].flux);
    spread_q.push_back(qmax - qmin);
    spread_f.push_back(fmax - fmin);
    flux.push_back(
        std::hypot(steps[k].input.measured.lambda_alpha, steps[k].input.measured.lambda_beta));
  }
  fmt::print("| {} | {} | {:.3f} | {:.3g} | {:.3g} | {:.3g} | {:.3g} | {:.3g} | {:.1f} % |\n",
             speed, pj, median(flux), median(at_opt_s), median(at_opt_q), median(at_opt_f),
             median(spread_q), median(spread_f),
             100.0 * static_cast<double>(decisive) / static_cast<double>(counted));
}

}  // namespace
}  // namespace enmpc

int main(int argc, char** argv) {
  const double pj = argc > 1 ? std::atof(argv[1]) : 1000;
  fmt::print(
      "| speed [m/s] | Pj | median flux estimate [Wb] | switching term at the optimum | Q term "
      "at the optimum | flux term at the optimum | Q-term spread over candidates | flux-term "
      "spread | steps where the flux term changes the decision |\n|---|---|---|---|---|---|---|---"
      "|---|\n");
  for (double speed : {2.0, 0.1}) enmpc::report(speed, pj);
}
