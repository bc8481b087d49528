// Google Benchmark of the ENMPC controller (Release build):
//  - BM_Step/Nu        one decision of the exact search, on states recorded from the 2 m/s and
//                      0.1 m/s experiments, replayed in order (so J_opt is seeded as in the loop);
//  - BM_Baseline/Nu    Algorithm 1 transcribed straightforwardly, on the same states;
//  - BM_StepBudget/Nu  the anytime mode; counters give the 99.9th percentile per step;
//  - BM_Experiment     the whole 1 s high-speed experiment, sim::simulate(Scenario{}).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <vector>

#include "algorithm1_baseline.hpp"
#include "sim/percentile.hpp"
#include "sim/recorded_steps.hpp"
#include "sim/simulation.hpp"

namespace enmpc::bench {
namespace {

using sim::controller_params;
using sim::experiment;
using sim::record_steps;
using sim::RecordedStep;

// Both experiments, each recorded in closed loop with the horizon benchmarked.
struct Recording {
  EnmpcParams<double> params;
  std::vector<RecordedStep> steps;
};

const Recording& recording(int nu) {
  static std::map<int, Recording> cache;
  auto it = cache.find(nu);
  if (it != cache.end()) return it->second;
  Recording r;
  const sim::Scenario fast = experiment(2.0, nu), slow = experiment(0.1, nu);
  r.params = controller_params(fast);
  r.steps = record_steps(fast);
  const auto more = record_steps(slow);
  r.steps.insert(r.steps.end(), more.begin(), more.end());
  return cache.emplace(nu, std::move(r)).first->second;
}

// Replays the recording through `controller` in windows of kWindow consecutive steps spread
// evenly over both experiments and visited in a scrambled order, so that any number of
// iterations samples the whole of both runs. A window starts from the recorded E(k) and
// u(k-1); within it J_opt is seeded by the previous optimum as in the closed loop (the first
// step of each window is unseeded).
constexpr std::size_t kWindow = 10;
constexpr std::size_t kWindows = 1000;

template <typename Body>
void replay(benchmark::State& state, const Recording& r, LimEnmpc<double>& controller, Body body) {
  const std::size_t spacing = r.steps.size() / kWindows;
  std::size_t window = 0, offset = 0, start = 0;
  for (auto _ : state) {
    if (offset == 0) {
      start = ((window * 7919) % kWindows) * spacing;  // 7919 is prime: a full permutation
      controller.reset(r.steps[start].previous, r.steps[start].integral_error);
    }
    body(r.steps[start + offset]);
    if (++offset == kWindow) {
      offset = 0;
      window = (window + 1) % kWindows;
    }
  }
}

void BM_Step(benchmark::State& state) {
  const int nu = static_cast<int>(state.range(0));
  const Recording& r = recording(nu);
  LimEnmpc<double> controller(r.params);
  std::uint64_t nodes = 0, steps = 0;
  replay(state, r, controller, [&](const RecordedStep& s) {
    const EnmpcDecision<double> d = controller.step(s.input);
    benchmark::DoNotOptimize(d);
    nodes += d.nodes;
    ++steps;
  });
  state.counters["nodes"] = double(nodes) / double(steps);
  state.counters["exhaustive_nodes"] = double(controller.search().exhaustive_nodes());
}
BENCHMARK(BM_Step)->DenseRange(1, 5);

void BM_Baseline(benchmark::State& state) {
  const int nu = static_cast<int>(state.range(0));
  const Recording& r = recording(nu);
  const Algorithm1Baseline baseline(r.params);
  const std::size_t spacing = r.steps.size() / kWindows;
  std::size_t k = 0;
  std::uint64_t nodes = 0, steps = 0;
  for (auto _ : state) {
    const RecordedStep& s = r.steps[((k++ * 7919) % kWindows) * spacing];
    const BaselineResult result = baseline.step(s.input, s.integral_error, s.previous);
    benchmark::DoNotOptimize(result);
    nodes += result.nodes;
    ++steps;
  }
  state.counters["nodes"] = double(nodes) / double(steps);
}
BENCHMARK(BM_Baseline)->DenseRange(1, 5);

// The anytime mode with a node budget; per-step times give the tail.
void BM_StepBudget(benchmark::State& state) {
  const int nu = static_cast<int>(state.range(0));
  const Recording& r = recording(nu);
  EnmpcParams<double> params = r.params;
  params.node_budget = static_cast<std::uint32_t>(state.range(1));
  LimEnmpc<double> controller(params);
  std::vector<double> ns;
  ns.reserve(200000);
  std::uint64_t exhausted = 0, steps = 0;
  replay(state, r, controller, [&](const RecordedStep& s) {
    const auto started = std::chrono::steady_clock::now();
    const EnmpcDecision<double> d = controller.step(s.input);
    const auto finished = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(d);
    if (ns.size() < ns.capacity())
      ns.push_back(std::chrono::duration<double, std::nano>(finished - started).count());
    exhausted += d.budget_exhausted;
    ++steps;
  });
  state.counters["p50_ns"] = sim::nearest_rank_percentile(ns, 0.5);  // sim/percentile.hpp
  state.counters["p999_ns"] = sim::nearest_rank_percentile(ns, 0.999);
  state.counters["max_ns"] = *std::max_element(ns.begin(), ns.end());
  state.counters["budget_bites_pct"] = 100.0 * double(exhausted) / double(steps);
}
BENCHMARK(BM_StepBudget)->Args({5, 4000})->Args({5, 8000});

void BM_Experiment(benchmark::State& state) {
  sim::Scenario scenario;  // the paper's high-speed experiment, Nu = 1, 1 s
  for (auto _ : state) {
    const sim::SimulationResult result = sim::simulate(scenario);
    benchmark::DoNotOptimize(result.leg_transitions);
  }
}
BENCHMARK(BM_Experiment)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace enmpc::bench

BENCHMARK_MAIN();
