// Google Benchmark of the generic ENMPC search (generic_search.hpp, Release build), one
// decision from scratch (no seed) per iteration, on the LIM states recorded in closed loop
// from the paper's 2 m/s and 0.1 m/s experiments (recorded_states.hpp), visited in a
// scrambled order:
//  - BM_FastSearch/Nu        the LIM's own search (lim_two_level_search.hpp), the reference;
//  - BM_GenericLim2l/Nu      the generic search on LIM x two-level (same decisions, bit for bit);
//  - BM_GenericLimNpc3/Nu    the generic search on LIM x three-level NPC with Q_np = 100 /V^2;
//                            the recorded machine state, u(k-1) the NPC twin of the recorded
//                            two-level state (a leg at 1 -> +1, at 0 -> -1), and a neutral-point
//                            voltage spread over +-5 V.
// Counters: nodes = prediction steps per decision; exhaustive_nodes = S^Nu N (every sequence
// from scratch); visited_pct = 100 nodes / exhaustive_nodes (the pruning figure).
// Run: build/dev/bench/bench_generic_search --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <map>
#include <vector>

#include "enmpc/control/enmpc_search.hpp"
#include "enmpc/inverter/npc3_converter.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "enmpc/model/lim_machine.hpp"
#include "recorded_states.hpp"

namespace enmpc::bench {
namespace {

using Lim = LimMachine<double>;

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

// The k-th state visited: a full permutation of the recording (7919 is prime).
std::size_t visit(std::size_t k, std::size_t size) {
  return (k * 7919) % size;
}

template <typename Solve, typename Exhaustive>
void run(benchmark::State& state, const Recording& r, Solve solve, Exhaustive exhaustive) {
  std::size_t k = 0;
  std::uint64_t nodes = 0;
  for (auto _ : state) {
    const RecordedStep& s = r.steps[visit(k++, r.steps.size())];
    const std::uint32_t n = solve(s, k);
    nodes += n;
    benchmark::DoNotOptimize(n);
  }
  state.counters["nodes"] = double(nodes) / double(k);
  state.counters["exhaustive_nodes"] = double(exhaustive);
  state.counters["visited_pct"] = 100.0 * double(nodes) / double(k) / double(exhaustive);
}

void BM_FastSearch(benchmark::State& state) {
  const Recording& r = recording(static_cast<int>(state.range(0)));
  EnmpcSearch<Lim, TwoLevelConverter<double>> search;
  search.configure(r.params, Lim(), TwoLevelConverter<double>());
  run(
      state, r,
      [&](const RecordedStep& s, std::size_t) {
        return search
            .solve(s.input.measured, {}, s.integral_error, s.previous, s.input.w.data(), 0.0,
                   nullptr, kUnlimitedNodes)
            .nodes;
      },
      search.exhaustive_nodes());
}
BENCHMARK(BM_FastSearch)->DenseRange(1, 3);

void BM_GenericLim2l(benchmark::State& state) {
  const Recording& r = recording(static_cast<int>(state.range(0)));
  GenericSearch<Lim, TwoLevelConverter<double>> search;
  search.configure(r.params, Lim(), TwoLevelConverter<double>());
  run(
      state, r,
      [&](const RecordedStep& s, std::size_t) {
        return search
            .solve(s.input.measured, {}, s.integral_error, s.previous, s.input.w.data(), 0.0,
                   nullptr, kUnlimitedNodes)
            .nodes;
      },
      search.exhaustive_nodes());
}
BENCHMARK(BM_GenericLim2l)->DenseRange(1, 3);

void BM_GenericLimNpc3(benchmark::State& state) {
  const Recording& r = recording(static_cast<int>(state.range(0)));
  GenericSearch<Lim, Npc3Converter<double>> search;
  EnmpcParams<double> params = r.params;
  params.neutral_point_weight = 100.0;  // [1/V^2]
  search.configure(params, Lim(), Npc3Converter<double>({400.0, 1e-3}));
  run(
      state, r,
      [&](const RecordedStep& s, std::size_t k) {
        const SwitchIndex previous = sim::npc3_twin(s.previous);
        const double v_np = -5.0 + 10.0 * double(k % 101) / 100.0;  // [V]
        return search
            .solve(s.input.measured, {v_np}, s.integral_error, previous, s.input.w.data(), 0.0,
                   nullptr, kUnlimitedNodes)
            .nodes;
      },
      search.exhaustive_nodes());
}
BENCHMARK(BM_GenericLimNpc3)->DenseRange(1, 3);

}  // namespace
}  // namespace enmpc::bench

BENCHMARK_MAIN();
