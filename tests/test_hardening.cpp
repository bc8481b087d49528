// Hardening (issue 5): controllers given nonsense return a valid switch state and raise the
// fault flag; impossible plants are refused and a diverging plant stops the run with a failed
// summary and no trace. Every defect the fuzzers found is reproduced here.

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "enmpc/control/dtc.hpp"
#include "enmpc/control/enmpc.hpp"
#include "enmpc/control/foc.hpp"
#include "sim/metrics.hpp"
#include "sim/run_writer.hpp"
#include "sim/scenario_file.hpp"
#include "sim/simulation.hpp"
#include "sim/writers.hpp"

namespace enmpc {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
const std::vector<double> kNonFinite{kNan, kInf, -kInf};
const std::vector<double> kAbsurd{1e300,
                                  -1e300,
                                  1e20,
                                  -1e20,
                                  std::numeric_limits<double>::max(),
                                  -std::numeric_limits<double>::denorm_min()};

// A plausible sample at 2 m/s (the fields the controllers read).
LimState<double> sane() {
  return {8.0, -3.0, 0.12, 0.05, 1.95};
}

void set_field(LimState<double>& x, int field, double value) {
  double* fields[] = {&x.i_alpha, &x.i_beta, &x.lambda_alpha, &x.lambda_beta, &x.v};
  *fields[field] = value;
}

// ---- ENMPC -------------------------------------------------------------------------------

EnmpcInput<double> enmpc_input() {
  EnmpcInput<double> in;
  in.measured = sane();
  in.load_force = 350;
  in.w.fill(2.0);
  return in;
}

Enmpc<double> enmpc(int nu) {
  EnmpcParams<double> p;
  p.control_horizon = nu;
  set_default_schedule(p);
  p.load_knowledge = LoadKnowledge::kMeasured;  // so the load is read
  return Enmpc<double>(p);
}

// Fields 0..4 of the measurement (currents, estimated flux, speed), 5 the load, 6.. the
// references.
void set_enmpc_field(EnmpcInput<double>& in, int field, double value) {
  if (field < 5) {
    set_field(in.measured, field, value);
  } else if (field == 5) {
    in.load_force = value;
  } else {
    in.w[static_cast<std::size_t>(field - 6)] = value;
  }
}

TEST(Nonsense, EnmpcNonFiniteInputFaultsWithAZeroState) {
  for (int nu = 1; nu <= 3; ++nu) {
    Enmpc<double> c = enmpc(nu);
    for (int field = 0; field < 6 + c.reference_count(); ++field) {
      for (double bad : kNonFinite) {
        EnmpcInput<double> in = enmpc_input();
        set_enmpc_field(in, field, bad);
        const EnmpcDecision<double> d = c.step(in);
        EXPECT_TRUE(d.fault) << "Nu " << nu << " field " << field << " value " << bad;
        EXPECT_TRUE(d.switch_state == kZeroLow || d.switch_state == kZeroHigh);
        EXPECT_TRUE(std::isfinite(c.integral_error()));
      }
    }
    EXPECT_FALSE(c.step(enmpc_input()).fault) << "Nu " << nu << " does not recover";
  }
}

TEST(Nonsense, EnmpcAbsurdAndNegativeInputGivesAValidStateAndRecovers) {
  for (int nu = 1; nu <= 3; ++nu) {
    Enmpc<double> c = enmpc(nu);
    for (int field = 0; field < 6 + c.reference_count(); ++field) {
      for (double bad : kAbsurd) {
        EnmpcInput<double> in = enmpc_input();
        set_enmpc_field(in, field, bad);
        const EnmpcDecision<double> d = c.step(in);
        EXPECT_LT(d.switch_state, kSwitchStateCount);
        EXPECT_TRUE(std::isfinite(c.integral_error()));
      }
    }
    EnmpcInput<double> backwards = enmpc_input();  // negative speed, currents, load, reference
    backwards.measured = {-8.0, 3.0, -0.12, -0.05, -1.95};
    backwards.load_force = -350;
    backwards.w.fill(-2.0);
    for (int k = 0; k < 5; ++k) EXPECT_FALSE(c.step(backwards).fault);
    EXPECT_FALSE(c.step(enmpc_input()).fault) << "Nu " << nu << " does not recover";
  }
}

TEST(Nonsense, EnmpcInvalidSettingsAreRefusedAndEveryStepFaults) {
  std::vector<EnmpcParams<double>> bad(8);
  bad[0].model.Ls = 0;
  bad[1].model.Lm = std::sqrt(bad[1].model.Ls * bad[1].model.Lr);
  bad[2].model.M = -2.78;
  bad[3].Ts = kNan;
  bad[4].Q = -1;
  bad[5].flux_max = kInf;
  bad[6].control_horizon = 7;
  bad[7].integral_limit = kNan;
  for (const EnmpcParams<double>& p : bad) {
    Enmpc<double> c;
    EXPECT_NE(c.configure(p), Error::kNone);
    const EnmpcDecision<double> d = c.step(enmpc_input());
    EXPECT_TRUE(d.fault);
    EXPECT_LT(d.switch_state, kSwitchStateCount);
  }
}

// ---- DTC and FOC -------------------------------------------------------------------------

// Field 0..3 of what DTC and FOC read: i_alpha, i_beta, v, w(k).
void set_drive_field(LimMeasurement<double>& in, int field, double value) {
  double* fields[] = {&in.measured.i_alpha, &in.measured.i_beta, &in.measured.v, &in.w[0]};
  *fields[field] = value;
}

TEST(Nonsense, DtcNonFiniteAbsurdAndNegativeInput) {
  Dtc<double> c{DtcParams<double>{}};
  for (int k = 0; k < 10; ++k) ASSERT_FALSE(c.step(measured_current_and_speed<double>({8, -3}, 1.95, 2.0)).fault);
  for (int field = 0; field < 4; ++field) {
    for (double bad : kNonFinite) {
      Dtc<double>::Input in = measured_current_and_speed<double>({8, -3}, 1.95, 2.0);
      set_drive_field(in, field, bad);
      const DtcDecision<double> d = c.step(in);
      EXPECT_TRUE(d.fault) << field << " " << bad;
      EXPECT_TRUE(d.switch_state == kZeroLow || d.switch_state == kZeroHigh);
    }
    for (double bad : kAbsurd) {
      Dtc<double>::Input in = measured_current_and_speed<double>({8, -3}, 1.95, 2.0);
      set_drive_field(in, field, bad);
      const DtcDecision<double> d = c.step(in);
      EXPECT_LT(d.switch_state, kSwitchStateCount);
      EXPECT_GE(d.sector, 0);
      EXPECT_LT(d.sector, 6);
    }
  }
  for (int k = 0; k < 5; ++k) EXPECT_LT(c.step(measured_current_and_speed<double>({-8, 3}, -1.95, -2.0)).switch_state, 8);
  EXPECT_FALSE(c.step(measured_current_and_speed<double>({8, -3}, 1.95, 2.0)).fault);
  DtcParams<double> zero_inductance;
  zero_inductance.model.Lr = 0;
  Dtc<double> refused;
  EXPECT_NE(refused.configure(zero_inductance), Error::kNone);
  EXPECT_TRUE(refused.step(measured_current_and_speed<double>({8, -3}, 1.95, 2.0)).fault);
}

void expect_valid_pattern(const Foc<double>& c, const FocDecision<double>& d) {
  ASSERT_GE(d.pattern.count, 1);
  ASSERT_LE(d.pattern.count, kMaxSwitchSegments);
  double total = 0;
  for (int i = 0; i < d.pattern.count; ++i) {
    EXPECT_LT(d.pattern.segments[i].state, kSwitchStateCount);
    EXPECT_GE(d.pattern.segments[i].duration, 0);
    total += d.pattern.segments[i].duration;
  }
  EXPECT_NEAR(total, c.carrier_period(), 1e-12 * c.carrier_period());
  EXPECT_TRUE(std::isfinite(c.angle()));
}

TEST(Nonsense, FocNonFiniteAbsurdAndNegativeInput) {
  Foc<double> c{FocParams<double>{}};
  for (int k = 0; k < 10; ++k) ASSERT_FALSE(c.step(measured_current_and_speed<double>({8, -3}, 1.95, 2.0)).fault);
  for (int field = 0; field < 4; ++field) {
    for (double bad : kNonFinite) {
      Foc<double>::Input in = measured_current_and_speed<double>({8, -3}, 1.95, 2.0);
      set_drive_field(in, field, bad);
      const FocDecision<double> d = c.step(in);
      EXPECT_TRUE(d.fault) << field << " " << bad;
      expect_valid_pattern(c, d);
    }
    for (double bad : kAbsurd) {
      Foc<double>::Input in = measured_current_and_speed<double>({8, -3}, 1.95, 2.0);
      set_drive_field(in, field, bad);
      expect_valid_pattern(c, c.step(in));
    }
  }
  for (int k = 0; k < 5; ++k) expect_valid_pattern(c, c.step(measured_current_and_speed<double>({-8, 3}, -1.95, -2.0)));
  const FocDecision<double> d = c.step(measured_current_and_speed<double>({8, -3}, 1.95, 2.0));
  EXPECT_FALSE(d.fault) << "does not recover";
  expect_valid_pattern(c, d);
}

// Found by fuzz_controllers (fuzz/corpus/fuzz_controllers/regression_foc_carrier_period_overflow):
// a carrier of 1e-303 Hz passes validate() (finite, > 0); with a speed of -1e300 m/s,
// omega_e Tc overflowed, the rotor-flux angle became NaN and stayed NaN, every later step
// returning 000 without a fault. Now such a step faults and the angle is kept.
TEST(Nonsense, RegressionFocAngleOverflowFaultsAndKeepsTheAngle) {
  FocParams<double> p;
  p.carrier_frequency = 1.0481e-303;
  p.force_max = 8.66497e-275;
  Foc<double> c;
  ASSERT_EQ(c.configure(p), Error::kNone);
  (void)c.step(measured_current_and_speed<double>({-3.99902, 2.0828e-273}, 0, 0.0400391));
  const FocDecision<double> d = c.step(measured_current_and_speed<double>({-1e300, -1e300}, -1e300, -1e300));
  EXPECT_TRUE(d.fault);
  expect_valid_pattern(c, d);
  expect_valid_pattern(c, c.step(measured_current_and_speed<double>({20, 0}, 0, 0)));

  Foc<double> fast{FocParams<double>{}};  // the same with the default carrier
  EXPECT_TRUE(fast.step(measured_current_and_speed<double>({8, -3}, 1e307, 2.0)).fault);
  expect_valid_pattern(fast, fast.step(measured_current_and_speed<double>({8, -3}, 1.95, 2.0)));
}

// Found by fuzz_controllers (regression_foc_subnormal_carrier): a subnormal carrier frequency
// (5e-314 Hz) is finite and > 0, but its period is infinite; configure() accepted it and the
// angle became NaN. configure() now refuses it.
TEST(Nonsense, RegressionFocSubnormalCarrierIsRefused) {
  FocParams<double> p;
  p.carrier_frequency = 5.12279e-314;
  Foc<double> c;
  EXPECT_EQ(c.configure(p), Error::kFocNonPositiveCarrier);
  const FocDecision<double> d = c.step(measured_current_and_speed<double>({78.7, 0}, 1e300, kInf));
  EXPECT_TRUE(d.fault);
  EXPECT_TRUE(c.step(measured_current_and_speed<double>({5.8e-275, 0}, 0, 0)).fault);
  EXPECT_TRUE(std::isfinite(c.angle()));
}

// Found by fuzz_controllers: currents of ~1e87 A and more, finite, overflowed the primary-flux
// integral of eq 15 to NaN, and sector_of() cast NaN to int (undefined behaviour, flagged by
// UBSan) on that and every later step. Now the step faults and the integral restarts.
TEST(Nonsense, RegressionDtcFluxOverflowFaultsAndRecovers) {
  Dtc<double> c{DtcParams<double>{}};
  (void)c.step(measured_current_and_speed<double>({-63.7, 1.4e87}, 9.7e-309, 9.8e-309));
  DtcDecision<double> d{};
  int faults = 0;
  for (int k = 0; k < 4; ++k) {
    d = c.step(measured_current_and_speed<double>({1e308, -1e308}, 0, 0));
    faults += d.fault;
    EXPECT_LT(d.switch_state, kSwitchStateCount);
  }
  EXPECT_GE(faults, 1);
  for (int k = 0; k < 3; ++k) d = c.step(measured_current_and_speed<double>({8, -3}, 1.95, 2.0));
  EXPECT_FALSE(d.fault);
  EXPECT_TRUE(std::isfinite(c.primary_flux().alpha));
  EXPECT_EQ(sector_of(AlphaBeta<double>{kNan, 0}), 0);
}

// ---- The scenario reader -----------------------------------------------------------------

// Found by fuzz_scenario_file: toml++ 3.3.0 reaches TOML_UNREACHABLE (undefined behaviour) in
// is_non_ascii_horizontal_whitespace for a code point in U+00A1..U+0499, U+2C5E..U+2FFF,
// U+3001..U+3057 or U+FB26..U+FEFE where it asks whether whitespace stands (upstream #190,
// #295). The build compiles it from a copy with upstream's fix (cmake/toml_patched.cmake); the
// ASan+UBSan build of this test stops on the undefined behaviour if the copy is unpatched.

// UTF-8 of a code point below U+10000.
std::string utf8(char32_t c) {
  std::string s;
  if (c < 0x80) {
    s += static_cast<char>(c);
  } else if (c < 0x800) {
    s += static_cast<char>(0xC0 | (c >> 6));
    s += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    s += static_cast<char>(0xE0 | (c >> 12));
    s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (c & 0x3F));
  }
  return s;
}

// The ends of each range, and U+00B5 'µ' and U+00B0 '°', which a drive engineer types.
constexpr char32_t kMishandled[] = {0xA1,   0xB0,   0xB5,   0x499,  0x2C5E,
                                    0x2FFF, 0x3001, 0x3057, 0xFB26, 0xFEFE};

TEST(Nonsense, RegressionNonAsciiWhereTomlExpectsWhitespace) {
  for (const char32_t c : kMishandled) {
    // Where a key or a value's end stands: a syntax error, one line naming file and line.
    for (const std::string& text : {"name = \"x\"\n" + utf8(c) + "I = 1\n",
                                    "duration = 0.01 " + utf8(c) + "\n", utf8(c) + " = 1\n"}) {
      sim::ScenarioFile file;
      std::string error;
      EXPECT_FALSE(sim::parse_scenario(text, "bad.toml", file, error)) << text;
      EXPECT_NE(error.find("bad.toml:"), std::string::npos) << error;
      EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    }
  }
}

TEST(Nonsense, RegressionNonAsciiAfterALineEndingBackslashIsText) {
  for (const char32_t c : kMishandled) {
    // TOML: a line-ending backslash trims the line break and the whitespace after it, so the
    // title is the character and what follows (upstream #190's input).
    const std::string text = "title = \"\"\"\\\n  " + utf8(c) +
                             " 100 us\"\"\"\n"
                             "[[controller]]\ntype = \"dtc\"\n";
    sim::ScenarioFile file;
    std::string error;
    ASSERT_TRUE(sim::parse_scenario(text, "ok.toml", file, error)) << error << "\n" << text;
    EXPECT_EQ(file.title, utf8(c) + " 100 us");
  }
}

// Found by fuzz_scenario_file (regression_newline_in_toml_error): toml++ quotes the character
// it did not expect, here a line break, so the "one line" error had two.
TEST(Nonsense, RegressionTomlErrorWithALineBreakStaysOneLine) {
  sim::ScenarioFile file;
  std::string error;
  EXPECT_FALSE(sim::parse_scenario("duration = 1.0\nx = fal\n", "bad.toml", file, error));
  EXPECT_NE(error.find("bad.toml:2: TOML syntax"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

// ---- The simulator -----------------------------------------------------------------------

TEST(NumericalFaults, ImpossiblePlantsAreRefusedNamingTheCause) {
  // A [plant] key outside its range is refused by the key's own check, naming the key and the
  // range; a plant whose keys are each in range but together not physical by the machine's.
  const LimParameters<double> table2;
  struct Case {
    const char* key;
    double value;
    const char* cause;
  };
  const Case cases[] = {
      {"Ls", 0, "plant.Ls must be a finite number in (0, 10] H (got 0)"},
      {"Lm", std::sqrt(table2.Ls * table2.Lr), "plant parameters: Lm must be < sqrt"},
      {"Lm", 1.01 * std::sqrt(table2.Ls * table2.Lr), "plant parameters: Lm must be < sqrt"},
      {"M", -2.78, "plant.M must be a finite number in (0, 1000000] kg (got -2.78)"},
      {"Rr", kNan, "plant.Rr must be a finite number"},
  };
  for (const Case& c : cases) {
    sim::Scenario s;
    s.plant.set(c.key, c.value);
    const std::string e = sim::validate(s);
    EXPECT_NE(e.find(c.cause), std::string::npos) << e;
  }
}

// A stiff plant (pole pitch 0.1 mm) integrated with one RK4 step per period diverges.
sim::Scenario diverging() {
  sim::Scenario s;
  s.plant.set("h", 1e-4);
  s.plant_substeps = 1;
  s.duration = 0.05;
  return s;
}

TEST(NumericalFaults, DivergingPlantStopsTheRunNamingCauseAndTime) {
  const sim::Scenario s = diverging();
  ASSERT_EQ(sim::validate(s), "");
  sim::TraceRecorder rows;
  const sim::SimulationResult r = sim::simulate(s, &rows);
  ASSERT_TRUE(r.failed);
  EXPECT_NE(r.failure.find("diverged"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("between t = "), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("current limit"), std::string::npos) << r.failure;
  EXPECT_LT(rows.rows.size(), static_cast<std::size_t>(sim::step_count(s)));  // stopped early
  EXPECT_EQ(static_cast<long>(rows.rows.size()), r.statistics.steps);
  for (const sim::TraceRow& row : rows.rows) EXPECT_TRUE(row.x.is_finite());
  // The same scenario with enough sub-steps runs (so the test can tell).
  sim::Scenario fine = s;
  fine.plant_substeps = 400;
  fine.duration = 0.005;
  const sim::SimulationResult ok = sim::simulate(fine);
  EXPECT_FALSE(ok.failed) << ok.failure;
}

TEST(NumericalFaults, FailedRunLeavesNoTraceAndAFailedSummary) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("enmpc_hardening_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  sim::Scenario good;
  good.duration = 0.01;
  ASSERT_EQ(sim::simulate_into(good, dir).error, "");
  ASSERT_TRUE(std::filesystem::exists(dir / "trace.csv"));  // a complete earlier run

  const sim::Scenario bad = diverging();
  const sim::RunRecord r = sim::simulate_into(bad, dir);
  ASSERT_TRUE(r.result.failed);
  ASSERT_EQ(r.error, "");
  EXPECT_FALSE(std::filesystem::exists(dir / "trace.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "switching.csv"));
  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_NE(summary["failure"].get<std::string>().find("diverged"), std::string::npos);
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().extension() == ".partial", false) << entry.path();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace enmpc
