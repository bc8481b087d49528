// The one closed loop (src/sim/closed_loop.hpp) advances a converter's own state with the phase
// currents: on the NPC inverter, a leg clamped to the neutral point draws its phase current
// from it, dv_np/dt = -i_np / (2 C) (docs/converters.md). Checked against a trapezoidal
// quadrature of the clamped phases' currents sampled once a period.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "enmpc/inverter/npc3_converter.hpp"
#include "enmpc/model/lim_machine.hpp"
#include "sim/closed_loop.hpp"

namespace enmpc::sim {
namespace {

using Lim = LimMachine<double>;
using Npc3 = Npc3Converter<double>;

// Holds one switch state.
class HoldState final : public BasicLoopController<Lim, Npc3> {
 public:
  explicit HoldState(SwitchIndex u) : u_(u) {}
  double period() const override { return 1e-4; }
  SwitchingPattern<double> step(double, const LimState<double>&, double) override {
    return SwitchingPattern<double>::hold(u_, period());
  }
  void observe(const SwitchingPattern<double>&, const LimState<double>&) override {}
  AlphaBeta<double> secondary_flux_estimate() const override { return {}; }
  LoopCounters counters() const override { return {}; }

 private:
  SwitchIndex u_;
};

TEST(ClosedLoopConverter, TheNeutralPointIntegratesTheClampedPhaseCurrent) {
  Scenario s;
  s.load = StepProfile(0.0, {});
  s.plant_substeps = 100;
  const double C = 1e-3;
  const SwitchIndex u = npc3_index({1, 0, 0});  // legs b and c at the neutral point
  const Lim machine{LimParameters<double>{}};   // Table 2
  ClosedLoop<Lim, Npc3> loop(machine, Npc3({s.vdc, C}), std::make_unique<HoldState>(u), s);
  std::vector<double> i_np;        // i_b + i_c at each period start [A]
  for (int k = 0; k < 200; ++k) {  // 20 ms: the current rises towards (V/Rs)
    const ThreePhase<double> i = to_three_phase(machine.primary_current(loop.plant()));
    i_np.push_back(i.b + i.c);
    ASSERT_FALSE(loop.step().failed);
  }
  const ThreePhase<double> last = to_three_phase(machine.primary_current(loop.plant()));
  i_np.push_back(last.b + last.c);
  double charge = 0;  // integral of i_np over 20 ms, trapezoidal [A s]
  for (std::size_t k = 1; k < i_np.size(); ++k) charge += 0.5 * (i_np[k - 1] + i_np[k]) * 1e-4;
  // dv_np/dt = -i_np/(2C) in physical volts, v_np on eq (9)'s scale (2/3 of it).
  const double expected = -charge / (3 * C);
  ASSERT_GT(std::fabs(expected), 1.0);  // a measurable drift [V]
  EXPECT_NEAR(loop.converter_state().v_np, expected, 0.01 * std::fabs(expected));
}

}  // namespace
}  // namespace enmpc::sim
