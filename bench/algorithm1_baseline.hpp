#pragma once
// The baseline of the benchmarks (bench/bench_enmpc.cpp's BM_Baseline): a straightforward
// transcription of Algorithm 1 (Section III). Every one of the s = 8^Nu sequences is predicted from
// scratch; a sequence is abandoned as soon as its partial cost exceeds J_opt (step 5); a predicted
// state beyond a limit makes its cost infinite. No sharing, ordering or bounds: what the paper
// timed at 60 us (Nu = 1).

#include <array>
#include <cstdint>
#include <limits>

#include "enmpc/control/enmpc.hpp"

namespace enmpc::bench {

struct BaselineResult {
  SwitchIndex switch_state = kZeroLow;
  double cost = std::numeric_limits<double>::infinity();
  std::uint64_t nodes = 0;  // prediction steps computed
};

class Algorithm1Baseline {
 public:
  // Settings `p`, the motor `model` (Table 2) and the dc link `vdc` [V].
  explicit Algorithm1Baseline(const EnmpcParams<double>& p, const LimParameters<double>& model = {},
                              double vdc = 400)
      : p_(p),
        paper_(p.paper_objective() ? *p.paper_objective() : PaperObjective<double>{}),
        model_(LimCoefficients<double>::from(model)),
        voltages_(voltage_table(vdc)) {}

  // One decision at instant k for measured state x, E(k) and u(k-1) (no computation delay,
  // reference preview on, load unknown to the predictor: the defaults).
  BaselineResult step(const EnmpcInput<double>& input, double integral_error,
                      SwitchIndex previous) const {
    const int nu = p_.control_horizon, n = p_.prediction_steps;
    int s = 1;
    for (int j = 0; j < nu; ++j) s *= kSwitchStateCount;
    BaselineResult result;
    double j_opt = std::numeric_limits<double>::infinity();  // step 1
    for (int i = 0; i < s; ++i) {                            // step 2
      std::array<SwitchIndex, kMaxControlHorizon> u{};
      for (int j = nu - 1, rest = i; j >= 0; --j, rest /= kSwitchStateCount)
        u[j] = static_cast<SwitchIndex>(rest % kSwitchStateCount);
      LimState<double> x = input.measured;
      double E = integral_error, J = 0;
      SwitchIndex u_prev = previous;
      bool complete = true;
      for (int j = 0; j < n; ++j) {  // step 3
        const SwitchIndex uj = j < nu ? u[j] : u_prev;
        if (j < nu) J += p_.P[j] * double(kTransitionTable[u_prev][uj]);
        const double steps = p_.step_multiples[j];
        E = integrate_clamped(E, paper_.K * steps * (input.w[j] - x.v),
                              paper_.integral_limit);                  // eq 14
        x = euler_step(model_, x, voltages_[uj], 0.0, p_.Ts * steps);  // eqs 1-5
        ++result.nodes;
        if (x.flux_magnitude() > p_.flux_max || x.current_magnitude() > p_.current_max) {
          complete = false;  // J := infinity
          break;
        }
        const double e = x.v - input.w[j + 1];
        J += p_.Q * e * e + paper_.Pi * E * E;  // step 4, objective 13
        if (J > j_opt) {                        // step 5
          complete = false;
          break;
        }
        u_prev = uj;
      }
      if (complete && J < j_opt) {  // step 6
        j_opt = J;
        result.switch_state = u[0];
        result.cost = J;
      }
    }
    return result;  // step 7
  }

 private:
  EnmpcParams<double> p_;
  PaperObjective<double> paper_;  // Algorithm 1 is objective (13)
  LimCoefficients<double> model_;
  std::array<AlphaBeta<double>, kSwitchStateCount> voltages_;
};

}  // namespace enmpc::bench
