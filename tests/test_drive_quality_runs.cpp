// The drive-quality figures of whole closed-loop runs against references outside the code:
// the literature's ideal-SVPWM distortion relative to the optimal pulse pattern (1.07-1.14 x at
// high pulse numbers: Holtz; Geyer, "Model predictive control of high power converters", ch. 3)
// and the physics of a floor (no controller below it). The operating point of
// docs/DRIVE_QUALITY.md: 0 -> 2 m/s in 0.2 s under a constant 350 N, steady from 0.5 s.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "sim/metrics.hpp"
#include "sim/scenario_file.hpp"
#include "sim/simulation.hpp"

namespace {

using namespace enmpc::sim;

ScenarioFile steady_2ms() {
  ScenarioFile file;
  std::string error;
  const auto path =
      std::filesystem::path(ENMPC_SOURCE_DIR) / "scenarios/drive_quality/steady_2ms.toml";
  EXPECT_TRUE(load_scenario_file(path, file, error)) << error;
  return file;
}

Metrics run(const ScenarioFile& file, const std::string& label) {
  for (const Scenario& s : file.runs)
    if (s.label == label) {
      const SimulationResult r = simulate(s);
      EXPECT_FALSE(r.failed) << r.failure;
      return compute_metrics(s, r);
    }
  ADD_FAILURE() << "no controller " << label;
  return {};
}

// FOC's carrier-based SVPWM at N ~ 32 lies where the literature puts ideal SVPWM: 1.07-1.14 x
// the OPP; a real current loop adds a little (the sampled control, the dead time of one period).
TEST(DriveQualityRuns, FocSvpwmAtHighPulseNumberSitsJustAboveTheFloor) {
  const Metrics m = run(steady_2ms(), "FOC-SVPWM 5 kHz");
  ASSERT_TRUE(std::isfinite(m.harmonic_current_vs_opp));
  EXPECT_GT(m.pulse_number, 25);
  EXPECT_GE(m.harmonic_current_vs_opp, 1.0);
  EXPECT_LE(m.harmonic_current_vs_opp, 1.25);
  EXPECT_NEAR(m.harmonic_current, m.harmonic_current_opp * m.harmonic_current_vs_opp, 1e-12);
}

// No controller beats the floor, and the one whose cost cannot see the harmonics (objective
// (13) scores the speed) is far above it: issue figures 5.4 x at N ~ 10.5 (4.21 A, TDD 30 %).
TEST(DriveQualityRuns, NoControllerIsBelowTheFloorAndTheSpeedCostIsFarAboveIt) {
  const ScenarioFile file = steady_2ms();
  for (const char* label : {"FOC-SVPWM 2 kHz", "DTC 100 us", "DTC 10 us", "ENMPC (13), Pj 1"}) {
    const Metrics m = run(file, label);
    ASSERT_TRUE(std::isfinite(m.harmonic_current_vs_opp)) << label;
    EXPECT_GE(m.harmonic_current_vs_opp, 1.0) << label;
  }
  const Metrics enmpc = run(file, "ENMPC (13), Pj 1");
  EXPECT_NEAR(enmpc.harmonic_current, 4.21, 0.05 * 4.21);
  EXPECT_NEAR(enmpc.current_tdd, 30, 0.05 * 30);
  EXPECT_NEAR(enmpc.harmonic_current_vs_opp, 5.4, 0.05 * 5.4);
  EXPECT_NEAR(enmpc.harmonic_copper_loss, 416, 0.05 * 416);
}

// The energy ledger reaches the figures: total loss is the machine's plus the inverter's, the
// efficiency their ratio to the output, and the output is the load's 350 N x 2 m/s.
TEST(DriveQualityRuns, LossesAndEfficiencyCloseOnTheLoad) {
  const Metrics m = run(steady_2ms(), "FOC-SVPWM 2 kHz");
  ASSERT_TRUE(std::isfinite(m.total_loss));
  EXPECT_NEAR(m.mechanical_output_power, 350 * 2.0, 0.01 * 700);
  EXPECT_GT(m.inverter_loss, 0);
  EXPECT_GT(m.total_loss, m.stator_copper_loss + m.secondary_copper_loss);
  EXPECT_NEAR(m.efficiency,
              100 * m.mechanical_output_power / (m.mechanical_output_power + m.total_loss), 1e-9);
}

}  // namespace

namespace {

// The energy balance closes on every product run, not only in the ledger's own tests.
TEST(DriveQualityRuns, EveryRunOfTheOperatingPointClosesItsEnergyBalance) {
  for (const Scenario& s : steady_2ms().runs) {
    const SimulationResult r = simulate(s);
    ASSERT_FALSE(r.failed) << r.failure;
    const Metrics m = compute_metrics(s, r);
    ASSERT_TRUE(std::isfinite(m.energy_balance_residual)) << s.label;
    EXPECT_LE(std::fabs(m.energy_balance_residual), 1e-6) << s.label;
    EXPECT_GT(r.energy.dc_input, 0) << s.label;
  }
}

}  // namespace
