// The tail of the per-step search time of the trade-off formulation (docs/TRADEOFF.md,
// "Real time"): work against preemption. Each benchmark iteration replays the recorded states
// of both paper experiments (2 x 10,000 steps) through a fresh controller and times every step.
// Replays are deterministic, so the minimum over the iterations of one state's time is its work
// without preemption; the raw percentiles include what the shared machine's scheduler adds.
//   build/release/bench/bench_step_tail --benchmark_min_iters=5  (or --benchmark_repetitions)

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "recorded_states.hpp"

namespace enmpc {
namespace {

using Clock = std::chrono::steady_clock;

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size()));
  return v[std::min(v.size() - 1, i)];
}

// The trade-off settings of one benchmark row: Nu, P_j and, with six arguments, Ts [us], the
// copper-loss weight Q_i [1/A^2], the flux weight (0: none, 1: the default 1e6 /Wb^2) and the
// offset time [ms]; with two, the defaults (Ts = 100 us, Q_i = 0).
sim::Scenario tail_scenario(const benchmark::State& state, double speed) {
  const int nu = static_cast<int>(state.range(0));
  const double pj = static_cast<double>(state.range(1));
  sim::Scenario s = bench::experiment(speed, nu, CostFormulation::kTradeoff, pj);
  if (state.range(2) < 0) return s;
  // The default schedule's coarse steps follow Ts (enmpc_params.hpp).
  s.controller.set("Ts", static_cast<double>(state.range(2)) * 1e-6);
  s.controller.set("current_weight", static_cast<double>(state.range(3)));
  if (state.range(4) == 0) s.controller.set("flux_weight", 0.0);
  s.controller.set("offset_time", static_cast<double>(state.range(5)) * 1e-3);
  return s;
}

// Arguments: Nu, P_j [, Ts us, Q_i, flux weight on, offset time ms] (tail_scenario).
void BM_TradeoffStepTail(benchmark::State& state) {
  std::vector<sim::Scenario> scenarios;
  std::vector<std::vector<bench::RecordedStep>> recorded;
  for (double speed : {2.0, 0.1}) {
    scenarios.push_back(tail_scenario(state, speed));
    recorded.push_back(bench::record_steps(scenarios.back()));
  }
  std::size_t count = 0;
  for (const auto& r : recorded) count += r.size();
  std::vector<double> best(count, 1e300), raw;
  std::uint64_t nodes = 0, max_nodes = 0;
  for (auto _ : state) {
    std::size_t i = 0;
    for (std::size_t e = 0; e < recorded.size(); ++e) {
      Enmpc<double> controller(bench::controller_params(scenarios[e]));
      for (const bench::RecordedStep& step : recorded[e]) {
        const auto t0 = Clock::now();
        const EnmpcDecision<double> d = controller.step(step.input);
        const auto t1 = Clock::now();
        benchmark::DoNotOptimize(d);
        const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
        raw.push_back(ns);
        best[i] = std::min(best[i], ns);
        nodes += d.nodes;
        max_nodes = std::max<std::uint64_t>(max_nodes, d.nodes);
        ++i;
      }
    }
  }
  state.counters["work_p50_us"] = quantile(best, 0.5) / 1e3;
  state.counters["work_p99.9_us"] = quantile(best, 0.999) / 1e3;
  state.counters["work_max_us"] = *std::max_element(best.begin(), best.end()) / 1e3;
  state.counters["raw_p99.9_us"] = quantile(raw, 0.999) / 1e3;
  state.counters["raw_over_1ms"] =
      static_cast<double>(std::count_if(raw.begin(), raw.end(), [](double x) { return x > 1e6; }));
  state.counters["nodes_mean"] = static_cast<double>(nodes) / static_cast<double>(raw.size());
  state.counters["nodes_max"] = static_cast<double>(max_nodes);
}
BENCHMARK(BM_TradeoffStepTail)
    ->Args({1, 3000, -1, 0, 0, 0})
    ->Args({2, 3000, -1, 0, 0, 0})
    ->Args({3, 3000, -1, 0, 0, 0})
    // The copper-loss study's points at comparable current (sweeps/tradeoff_loss.toml): Ts =
    // 100 us, Nu 2, Q_i 30, Pj 1e4 and Ts = 10 us, Nu 1, Q_i 30, Pj 1000 (offset time 10 ms).
    ->Args({2, 10000, 100, 30, 1, 10})
    ->Args({1, 1000, 10, 30, 1, 10})
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace enmpc

BENCHMARK_MAIN();
