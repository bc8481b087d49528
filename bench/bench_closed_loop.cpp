// The closed loop's cost with and without the energy ledger (StepOutcome::energy,
// docs/model.md "Power and energy"): the paper's ENMPC loop over the first 0.1 s of the default
// run, and the plant alone (a held switch state), each with accounting off (0) and on (1).
//   build/test/bench/bench_closed_loop --benchmark_repetitions=5 \
//     --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <memory>

#include "sim/closed_loop.hpp"
#include "sim/enmpc_loop.hpp"

namespace enmpc::sim {
namespace {

constexpr long kSteps = 1000;  // 0.1 s of Ts = 100 us

void BM_PaperLoop(benchmark::State& state) {
  Scenario s;
  s.duration = kSteps * 1e-4;
  for (auto _ : state) {
    state.PauseTiming();
    LimClosedLoop loop = make_lim_enmpc_loop(s);
    loop.set_energy_accounting(state.range(0) != 0);
    state.ResumeTiming();
    double sink = 0;
    for (long k = 0; k < kSteps; ++k) sink += loop.step().energy.dc_input;
    benchmark::DoNotOptimize(sink);
  }
  state.SetItemsProcessed(state.iterations() * kSteps);
}
BENCHMARK(BM_PaperLoop)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Alternates two active vectors every period: the plant's RK4 and the ledger only.
class Alternate final : public LoopController {
 public:
  double period() const override { return 1e-4; }
  SwitchingPattern<double> step(double t, const LimState<double>&, double) override {
    return SwitchingPattern<double>::hold(static_cast<long>(t * 1e4) % 2 == 0 ? 0 : 3, 1e-4);
  }
  void observe(const SwitchingPattern<double>&, const LimState<double>&) override {}
  AlphaBeta<double> secondary_flux_estimate() const override { return {}; }
  LoopCounters counters() const override { return {}; }
};

void BM_PlantOnly(benchmark::State& state) {
  Scenario s;
  for (auto _ : state) {
    state.PauseTiming();
    LimClosedLoop loop(LimMachine<double>(), TwoLevelConverter<double>({s.vdc}),
                       std::make_unique<Alternate>(), s);
    loop.set_energy_accounting(state.range(0) != 0);
    state.ResumeTiming();
    double sink = 0;
    for (long k = 0; k < kSteps; ++k) sink += loop.step().energy.dc_input;
    benchmark::DoNotOptimize(sink);
  }
  state.SetItemsProcessed(state.iterations() * kSteps);
}
BENCHMARK(BM_PlantOnly)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace enmpc::sim

BENCHMARK_MAIN();
