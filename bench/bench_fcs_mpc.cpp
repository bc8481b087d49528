// The long-horizon current FCS-MPC's step time on recorded states of both paper experiments
// (0 -> 2 m/s and 0 -> 0.1 m/s in 0.2 s, load 350 -> 500 N at 0.5 s, 1 s each; Ts = 25 us, so
// 2 x 40,000 steps). Each iteration replays them through a fresh controller and times every
// step; replays are deterministic, so the minimum over iterations of one state's time is its
// work without preemption (the p99.9 the real-time target reads), the raw percentiles what the
// shared machine's scheduler adds. Arguments: N, 10 lambda_u [A^2], long steps, node budget
// (0: exact).
//   build/release/bench/bench_fcs_mpc --benchmark_min_iters=3

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "sim/fcs_mpc_loop.hpp"
#include "sim/percentile.hpp"
#include "sim/profiles.hpp"

namespace enmpc {
namespace {

using Clock = std::chrono::steady_clock;

double quantile(const std::vector<double>& v, double q) {
  return sim::nearest_rank_percentile(v, q);
}

sim::Scenario experiment(double speed, const benchmark::State& state) {
  sim::Scenario s;
  s.reference = sim::ramp_then_hold(speed, 0.2);
  s.controller.type = "fcs-mpc";
  s.controller.set("horizon", static_cast<double>(state.range(0)));
  s.controller.set("switching_weight", static_cast<double>(state.range(1)) / 10.0);
  s.controller.set("long_steps", static_cast<double>(state.range(2)));
  s.controller.set("node_budget", static_cast<double>(state.range(3)));
  return s;
}

void BM_FcsMpcStep(benchmark::State& state) {
  std::vector<FcsMpcParams<double>> params;
  std::vector<std::vector<LimMeasurement<double>>> recorded;
  for (double speed : {2.0, 0.1}) {
    const sim::Scenario s = experiment(speed, state);
    params.push_back(sim::fcs_mpc_params(s));
    recorded.push_back(sim::record_fcs_mpc_inputs(s));
  }
  std::size_t count = 0;
  for (const auto& r : recorded) count += r.size();
  std::vector<double> best(count, 1e300), raw;
  raw.reserve(count);
  double nodes = 0, max_nodes = 0;
  for (auto _ : state) {
    raw.clear();
    nodes = max_nodes = 0;
    std::size_t i = 0;
    for (std::size_t e = 0; e < recorded.size(); ++e) {
      FcsMpc<double> controller(params[e]);
      for (const LimMeasurement<double>& input : recorded[e]) {
        const auto t0 = Clock::now();
        const auto decision = controller.step(input);
        const auto t1 = Clock::now();
        benchmark::DoNotOptimize(decision);
        const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
        raw.push_back(ns);
        best[i] = std::min(best[i], ns);
        ++i;
        nodes += static_cast<double>(decision.nodes);
        max_nodes = std::max(max_nodes, static_cast<double>(decision.nodes));
      }
    }
  }
  state.counters["work_p50_us"] = quantile(best, 0.5) / 1e3;
  state.counters["work_p99.9_us"] = quantile(best, 0.999) / 1e3;
  state.counters["work_max_us"] = quantile(best, 1.0) / 1e3;
  state.counters["raw_p99.9_us"] = quantile(raw, 0.999) / 1e3;
  state.counters["Ts/2_us"] = params[0].sampling_period / 2 * 1e6;
  state.counters["nodes_mean"] = nodes / static_cast<double>(count);
  state.counters["nodes_max"] = max_nodes;
}

// N, 10 lambda_u, long steps, node budget: the front of scenarios/drive_quality/fcs_mpc_2ms.toml
// at N = 5, and longer horizons; the exact search at N = 10 grows without bound in the start-up
// transient (seconds for one step), so N = 10 runs with a budget.
BENCHMARK(BM_FcsMpcStep)
    ->Args({5, 10, 0, 0})
    ->Args({5, 100, 0, 0})
    ->Args({5, 300, 0, 0})
    ->Args({5, 1000, 0, 0})
    ->Args({5, 10, 0, 2000})
    ->Args({3, 100, 0, 0})
    ->Args({8, 100, 0, 0})
    ->Args({10, 100, 0, 4000})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace enmpc

BENCHMARK_MAIN();
