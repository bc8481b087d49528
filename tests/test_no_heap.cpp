// No heap in the loop (STYLE.md, item 5): with every global operator new/delete (and, outside
// sanitizer builds, malloc/calloc/realloc) counted, the controller steps, the estimator updates
// and the product's loop after setup allocate nothing. Setup may allocate.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "counting_allocator.hpp"
#include "enmpc/control/dtc.hpp"
#include "enmpc/control/enmpc.hpp"
#include "enmpc/control/foc.hpp"
#include "enmpc/control/generic_enmpc.hpp"
#include "enmpc/estimation/drift_compensated_flux_estimator.hpp"
#include "enmpc/estimation/voltage_model_flux_estimator.hpp"
#include "enmpc/inverter/npc3_converter.hpp"
#include "enmpc/model/lim_machine.hpp"
#include "sim/simulation.hpp"
#include "sim/trace_sink.hpp"

namespace enmpc {
namespace {

using test::CountAllocations;

// A plausible operating point that moves a little every step, so that the search and the
// estimators take their ordinary paths, with a non-finite sample now and then (fault path).
LimState<double> measured(int k) {
  const double s = 0.01 * (k % 17);
  return {8.0 + s, -3.0 - s, 0.12 - 0.01 * s, 0.05 + 0.01 * s, 1.9 + 0.001 * (k % 7)};
}

TEST(NoHeap, CounterSeesAnAllocation) {  // the counter can fail the tests below
  CountAllocations count;
  auto p = std::make_unique<std::vector<int>>(100);
  EXPECT_GE(count.allocations(), 2u);
  if (test::kCountsMalloc) {
    const std::uint64_t before = count.allocations();
    void* raw = std::malloc(64);
    EXPECT_EQ(count.allocations(), before + 1);
    std::free(raw);
  }
}

TEST(NoHeap, EnmpcStepNu1To3) {
  for (int nu = 1; nu <= 3; ++nu) {
    EnmpcParams<double> p;
    p.control_horizon = nu;
    set_default_schedule(p);
    for (int delay = 0; delay <= 1; ++delay) {
      p.computation_delay = delay;
      Enmpc<double> controller(p);  // setup
      EnmpcInput<double> input;
      input.w.fill(2.0);
      CountAllocations count;
      for (int k = 0; k < 300; ++k) {
        input.measured = measured(k);
        if (k % 50 == 49) input.measured.v = std::numeric_limits<double>::quiet_NaN();
        input.load_force = k % 2 ? 350.0 : 500.0;
        (void)controller.step(input);
      }
      EXPECT_EQ(count.allocations(), 0u) << "Nu " << nu << " delay " << delay;
    }
  }
}

TEST(NoHeap, EnmpcStepWithNodeBudgetAndInfeasibleStart) {
  EnmpcParams<double> p;
  p.control_horizon = 2;
  p.node_budget = 40;
  Enmpc<double> controller(p);
  EnmpcInput<double> input;
  input.w.fill(2.0);
  input.measured = {60.0, 0.0, 0.5, 0.0, 0.0};  // beyond both limits: least-violating path
  CountAllocations count;
  for (int k = 0; k < 100; ++k) (void)controller.step(input);
  EXPECT_EQ(count.allocations(), 0u);
}

TEST(NoHeap, DtcAndFocStep) {
  Dtc<double> dtc(DtcParams<double>{});
  Foc<double> foc(FocParams<double>{});
  CountAllocations count;
  for (int k = 0; k < 500; ++k) {
    const LimState<double> x = measured(k);
    const double speed = k % 100 == 99 ? std::numeric_limits<double>::infinity() : x.v;
    (void)dtc.step(measured_current_and_speed<double>({x.i_alpha, x.i_beta}, speed, 2.0));
    (void)foc.step(measured_current_and_speed<double>({x.i_alpha, x.i_beta}, speed, 2.0));
  }
  EXPECT_EQ(count.allocations(), 0u);
}

TEST(NoHeap, FluxEstimatorUpdates) {
  const LimParameters<double> m;
  VoltageModelFluxEstimator<double> voltage_model(m, 1e-4);
  DriftCompensationParams<double> low_pass;
  low_pass.correction = FluxCorrection::kLowPass;
  DriftCompensatedFluxEstimator<double> lp(m, 1e-4, low_pass);
  DriftCompensatedFluxEstimator<double> cm(m, 1e-4, DriftCompensationParams<double>{});
  double sum = 0;
  CountAllocations count;
  for (int k = 0; k < 1000; ++k) {
    const LimState<double> x = measured(k);
    const AlphaBeta<double> v{k % 3 ? 266.0 : -133.0, k % 2 ? 230.0 : 0.0};
    voltage_model.update(v, {x.i_alpha, x.i_beta});
    (void)lp.update(v, {x.i_alpha, x.i_beta}, x.v);
    (void)cm.update(v, {x.i_alpha, x.i_beta}, x.v);
    sum +=
        voltage_model.secondary_flux().alpha + lp.secondary_flux().beta + cm.secondary_flux().alpha;
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

// Counts the allocations of the product's loop (simulate()) between two of its rows: every
// control step in between (sample, estimate, decide, apply over each segment, observe, the
// statistics) runs after setup.
class CountingSink final : public sim::TraceSink {
 public:
  static constexpr long kFrom = 100, kTo = 2100;  // rows
  void row(const sim::TraceRow& r) override {
    if (rows_ == kFrom) count_.emplace();
    if (rows_ == kTo) {
      allocations = count_->allocations();
      count_.reset();
    }
    ++rows_;
    speed = r.x.v;
    checksum += r.lambda_est.alpha;
  }
  std::uint64_t allocations = ~std::uint64_t{0};  // none counted yet
  double speed = 0, checksum = 0;

 private:
  long rows_ = 0;
  std::optional<CountAllocations> count_;
};

void expect_loop_steps_allocate_nothing(sim::Scenario s) {
  s.duration = static_cast<double>(CountingSink::kTo + 10) * sim::control_period(s);
  ASSERT_EQ(sim::validate(s), "");
  CountingSink sink;
  ASSERT_FALSE(sim::simulate(s, &sink).failed) << s.label;
  EXPECT_EQ(sink.allocations, 0u) << s.label;
  EXPECT_TRUE(std::isfinite(sink.checksum));
  // The loop moved the motor (ENMPC on the low-pass estimate does not follow the reference from
  // standstill, docs/HARDENING.md: it runs the mover backwards).
  EXPECT_GT(std::abs(sink.speed), 0.1) << s.label << ": the loop did not run the motor";
}

TEST(NoHeap, SimulatorStepEveryController) {
  for (const char* controller : {"enmpc", "dtc", "foc"}) {
    for (const char* estimator : {"voltage-model", "low-pass", "current-model-blend"}) {
      sim::Scenario s;
      s.controller = {controller, {}};
      s.controller.set("flux_estimator", estimator);
      // The trade-off formulation does not start from rest on the low-pass estimate
      // (studies/tradeoff/README.md); this test is about allocations, so it runs objective (13)
      // there.
      if (s.controller.type == "enmpc") s.controller.set("formulation", "paper");
      s.label = std::string(controller) + " " + estimator;
      expect_loop_steps_allocate_nothing(s);
    }
  }
}

// simulate() as a whole: all its allocations are setup (controller, statistics), so their
// number does not grow with the number of steps.
TEST(NoHeap, SimulateAllocatesOnlyAtSetup) {
  sim::Scenario s;
  std::uint64_t allocations[2] = {};
  const double durations[2] = {0.05, 0.2};
  for (int i = 0; i < 2; ++i) {
    s.duration = durations[i];
    CountAllocations count;
    const sim::SimulationResult r = sim::simulate(s);
    allocations[i] = count.allocations();
    ASSERT_FALSE(r.failed);
  }
  std::printf("simulate(): %llu allocations for 500 steps, %llu for 2000 steps\n",
              static_cast<unsigned long long>(allocations[0]),
              static_cast<unsigned long long>(allocations[1]));
  EXPECT_EQ(allocations[0], allocations[1]);
  EXPECT_LT(allocations[1], 50u);
}

TEST(NoHeap, GenericEnmpcOnNpc3StepNu1To3) {
  using Controller = GenericEnmpc<LimMachine<double>, Npc3Converter<double>>;
  for (int nu = 1; nu <= 3; ++nu)
    for (int delay = 0; delay <= 1; ++delay) {
      EnmpcParams<double> p;
      p.control_horizon = nu;
      set_default_schedule(p);
      p.computation_delay = delay;
      Controller controller;  // setup
      ASSERT_EQ(
          controller.configure(p, LimMachine<double>(p.model), Npc3Converter<double>{}, 100, 1e-3),
          Error::kNone);
      Controller::Input input;
      input.w.fill(2.0);
      CountAllocations count;
      for (int k = 0; k < (nu == 3 ? 40 : 300); ++k) {
        input.measured = measured(k);
        input.converter.v_np = 0.1 * (k % 11);
        if (k % 50 == 49) input.measured.v = std::numeric_limits<double>::quiet_NaN();
        (void)controller.step(input);
      }
      EXPECT_EQ(count.allocations(), 0u) << "Nu " << nu << " delay " << delay;
    }
}

}  // namespace
}  // namespace enmpc
