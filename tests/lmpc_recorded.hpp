#pragma once
// QPs of the linearised MPC rebuilt from recorded closed-loop states: a run is simulated, and
// every control step's instant (measured state with the estimated flux, the voltage applied
// over the previous period, E(k), the reference) is rebuilt from its trace row.

#include <cmath>
#include <vector>

#include "enmpc/control/lmpc_qp.hpp"
#include "sim/lmpc_loop.hpp"
#include "sim/simulation.hpp"

namespace enmpc::test {

struct RecordedInstant {
  LimState<double> x0;
  AlphaBeta<double> previous;
  double integral_error;
  std::array<double, kLmpcMaxPredictionSteps + 1> w;
};

// A short LMPC experiment: ramp to `speed` in 0.1 s, 350 N stepping to 500 N at `load_step` s.
inline sim::Scenario lmpc_experiment(double speed, double duration, double rs_scale = 1.0,
                                     LmpcSolver solver = LmpcSolver::kActiveSet) {
  sim::Scenario s;
  s.controller = {"lmpc", {}};
  s.label = "LMPC";
  s.controller.set("solver", solver == LmpcSolver::kIpopt ? "ipopt" : "active-set");
  if (rs_scale != 1.0) s.plant.set("rs_scale", rs_scale);
  s.reference = sim::ramp_then_hold(speed, 0.1);
  s.load = sim::StepProfile(350.0, {{0.6 * duration, 500.0}});
  s.duration = duration;
  return s;
}

// The controller settings the loop uses for `s` (vdc and limits are the run's).
inline LmpcParams<double> lmpc_params_of(const sim::Scenario& s) {
  return sim::lmpc_settings(s).params;
}

inline std::vector<RecordedInstant> record_instants(const sim::Scenario& s,
                                                    const std::vector<sim::TraceRow>& rows) {
  const LmpcParams<double> p = lmpc_params_of(s);
  const double Tc = p.period();
  std::vector<RecordedInstant> out;
  double integral = 0;
  AlphaBeta<double> previous{};
  for (const sim::TraceRow& row : rows) {
    RecordedInstant in;
    in.x0 = row.x;
    in.x0.lambda_alpha = row.lambda_est.alpha;
    in.x0.lambda_beta = row.lambda_est.beta;
    in.previous = previous;
    in.integral_error = integral;
    for (int j = 0; j <= p.prediction_steps; ++j) in.w[j] = s.reference(row.t + j * Tc);
    out.push_back(in);
    // The average voltage of the leg duties (eq 9 is linear in u), then eq (14).
    const double d1 = row.u[0], d2 = row.u[1], d3 = row.u[2];
    previous = {1.5 * s.vdc * (2.0 / 3 * d1 - d2 / 3 - d3 / 3),
                1.5 * s.vdc * (-d2 + d3) / std::sqrt(3.0)};
    const double next = integral + p.K * (row.w - row.x.v);
    integral = std::fmax(-p.integral_limit, std::fmin(p.integral_limit, next));
  }
  return out;
}

inline void build_recorded(const LmpcParams<double>& p, const RecordedInstant& r,
                           LmpcQp<double>& qp, LmpcPrediction<double>& pred) {
  LmpcInstant<double> in;
  in.x0 = r.x0;
  in.previous = r.previous;
  in.integral_error = r.integral_error;
  in.load = 0;
  in.w = r.w.data();
  build_lmpc_qp(p, LimCoefficients<double>::from(p.model), in, qp, pred);
}

}  // namespace enmpc::test
