// Statements of docs/machines.md held against runs of the CLI.
// The controllers' gains come from the machine the run configures: the induction machine's FOC
// and DTC by the tuning rule of control/induction_tuning.hpp, the PMSM's FOC from the bandwidths
// on its [machine]. The reference is the rule written in the machine's own terms (not the code's
// expressions), for a machine other than the default one; a gain the user gives wins.
// The PMSM's ENMPC keeps a steady speed offset after the load step, and K = 15 removes it.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "child_process.hpp"

namespace enmpc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / fmt::format("enmpc_tuning_{}_{}", ::getpid(), name);
}

json summary_of(const fs::path& folder) {
  std::ifstream in(folder / "summary.json");
  return json::parse(in);
}

// motulator's 2.2 kW induction machine in its inverse-Gamma form: Rs = 3.7 ohm, R_R = 2.1 ohm,
// L_sigma = 21 mH, L_M = 224 mH, 2 pole pairs, J = 0.015 kg m^2. As a T circuit with no rotor
// leakage: Ls = L_M + L_sigma, Lr = Lm = L_M.
constexpr double kRs = 3.7, kRR = 2.1, kLsigma = 0.021, kLM = 0.224, kJ = 0.015;
const std::string kMachine = fmt::format(
    "[machine]\ntype = \"induction\"\nRs = {}\nRr = {}\nLs = {}\nLr = {}\nLm = {}\nJ = {}\n", kRs,
    kRR, kLM + kLsigma, kLM, kLM, kJ);

// The tuning rule of docs/machines.md in inverse-Gamma terms: sigma Ls = L_sigma and
// (1 - sigma) Ls / Tr = R_R when Lr = Lm, so
//   FOC: current Kp = L_sigma 2000, Ki = (Rs + R_R) 2000; speed Kp = 2 J 200, Ki = J 200^2;
//   DTC: speed Kp = 2 J 100, Ki = J 100^2.
TEST(MachineStatements, InductionFocAndDtcAreTunedOnTheConfiguredMachine) {
  const fs::path dir = temp("induction");
  fs::create_directories(dir);
  std::ofstream(dir / "m.toml") << "duration = 0.02\n"
                                << kMachine
                                << "[[controller]]\ntype = \"foc\"\n"
                                   "[[controller]]\ntype = \"dtc\"\n"
                                   "[[controller]]\ntype = \"foc\"\nlabel = \"FOC user\"\n"
                                   "speed_kp = 1.5\ncurrent_ki = 900.0\n";
  const test::Finished r = test::run_enmpc(
      {"run", "--quiet", (dir / "m.toml").string(), "--out", (dir / "out").string()}, dir / "log");
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const json foc = summary_of(dir / "out" / "foc")["controller"];
  EXPECT_NEAR(foc["speed_kp"].get<double>(), 2 * kJ * 200, 1e-9);  // 6.0 N m/(rad/s)
  EXPECT_NEAR(foc["speed_ki"].get<double>(), kJ * 200 * 200, 1e-9);
  EXPECT_NEAR(foc["current_kp"].get<double>(), kLsigma * 2000, 1e-9);  // 42 V/A
  EXPECT_NEAR(foc["current_ki"].get<double>(), (kRs + kRR) * 2000, 1e-6);
  EXPECT_DOUBLE_EQ(foc["model"]["M"].get<double>(), kJ);

  const json dtc = summary_of(dir / "out" / "dtc")["controller"];
  EXPECT_NEAR(dtc["speed_kp"].get<double>(), 2 * kJ * 100, 1e-9);
  EXPECT_NEAR(dtc["speed_ki"].get<double>(), kJ * 100 * 100, 1e-9);

  // A gain the user gives wins; the others stay the machine's.
  const json user = summary_of(dir / "out" / "foc-user")["controller"];
  EXPECT_DOUBLE_EQ(user["speed_kp"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(user["current_ki"].get<double>(), 900.0);
  EXPECT_NEAR(user["current_kp"].get<double>(), kLsigma * 2000, 1e-9);
  fs::remove_all(dir);
}

// scenarios/machines/induction.toml with another machine: the file names no gains, so the
// machine given on top gets its own (a file that wrote the default machine's gains would keep
// speed_kp = 35.6).
TEST(MachineStatements, TheInductionScenarioFileTunesOnTheMachineGivenOnTop) {
  const fs::path dir = temp("induction_file");
  const test::Finished r = test::run_enmpc(
      {"run", "--quiet", ENMPC_SOURCE_DIR "/scenarios/machines/induction.toml", "--duration",
       "0.02", "--set", fmt::format("machine.J={}", kJ), "--out", (dir / "out").string()},
      dir.string() + "_log");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(summary_of(dir / "out" / "foc")["controller"]["speed_kp"].get<double>(), 2 * kJ * 200,
              1e-9);
  EXPECT_NEAR(summary_of(dir / "out" / "dtc-50-us")["controller"]["speed_ki"].get<double>(),
              kJ * 100 * 100, 1e-9);
  fs::remove_all(dir);
}

// The PMSM's FOC derives its gains from the model it is given (control/pmsm_foc.hpp: speed
// Kp = 2 J omega_s - B, current Kp = L omega_c): that model is the configured machine.
TEST(MachineStatements, PmsmFocModelIsTheConfiguredMachine) {
  const fs::path dir = temp("pmsm");
  const test::Finished r =
      test::run_enmpc({"run", "--quiet", "--machine", "pmsm", "--controller", "foc", "--duration",
                       "0.01", "--set", "machine.J=0.05", "--set", "machine.Ld=0.002", "--set",
                       "machine.Lq=0.002", "--out", (dir / "out").string()},
                      dir.string() + "_log");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json model = summary_of(dir / "out")["controller"]["model"];
  EXPECT_DOUBLE_EQ(model["J"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(model["Ld"].get<double>(), 0.002);
  fs::remove_all(dir);
}

// The mean of w - v [rad/s] over [from, until) of a trace.csv.
double mean_speed_error(const fs::path& trace, double from, double until) {
  std::ifstream in(trace);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t,w,v,", 0), 0u) << line;
  double sum = 0;
  int n = 0;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string t, w, v;
    std::getline(row, t, ',');
    std::getline(row, w, ',');
    std::getline(row, v, ',');
    const double time = std::stod(t);
    if (time >= from && time < until) {
      sum += std::stod(w) - std::stod(v);
      ++n;
    }
  }
  EXPECT_GT(n, 0);
  return n > 0 ? sum / n : 0.0;
}

// scenarios/machines/pmsm.toml, ENMPC: the load is not predicted (load_knowledge = "none") and
// the integrated error E of eq (14) (K = 1.5 per period) reaches integral_limit = 1000 during the
// ramp; clamped, Pi E^2 no longer depends on the input, so nothing acts on the offset: 0.046
// rad/s under 200 N m (docs/machines.md). K = 15 keeps E off the clamp and removes it.
TEST(MachineStatements, PmsmEnmpcKeepsASteadyOffsetAfterTheLoadStepThatKRemoves) {
  const fs::path dir = temp("pmsm_offset");
  for (const char* k : {"1.5", "15"}) {
    const fs::path out = dir / k;
    const test::Finished r = test::run_enmpc(
        {"run", "--quiet", ENMPC_SOURCE_DIR "/scenarios/machines/pmsm.toml", "--duration", "1.5",
         "--set", fmt::format("controller.K={}", k), "--out", out.string()},
        dir.string() + "_log");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const double offset = mean_speed_error(out / "enmpc" / "trace.csv", 1.0, 1.5);
    if (std::string(k) == "1.5") {
      EXPECT_GT(offset, 0.03) << k;  // measured 0.046 rad/s
      EXPECT_LT(offset, 0.07) << k;
    } else {
      EXPECT_LT(std::fabs(offset), 0.005) << k;  // measured 0.0001 rad/s
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace enmpc
