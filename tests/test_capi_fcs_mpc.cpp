// The C interface of the FCS-MPC (include/enmpc/fcs_mpc.h): its parameter checks, its answer
// without a configuration, and its decisions against the C++ controller on recorded states of
// the 2 m/s experiment, with the flux given and with its own estimator (eq 15), bit for bit.

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "enmpc/fcs_mpc.h"
#include "sim/fcs_mpc_loop.hpp"
#include "sim/profiles.hpp"

namespace {

struct CController {
  std::vector<unsigned char> memory = std::vector<unsigned char>(enmpc_fcs_mpc_memory_size() + 3);
  enmpc_fcs_mpc* c = nullptr;
  CController() {
    EXPECT_EQ(enmpc_fcs_mpc_init(memory.data() + 3, memory.size() - 3, &c), ENMPC_OK);
  }
};

TEST(CapiFcsMpc, ChecksItsParametersAndFaultsUnconfigured) {
  CController k;
  enmpc_fcs_mpc_decision d{};
  enmpc_fcs_mpc_measurements m{};
  EXPECT_EQ(enmpc_fcs_mpc_step(k.c, &m, &d), ENMPC_ERROR_NOT_CONFIGURED);
  EXPECT_EQ(d.fault, 1);
  EXPECT_EQ(d.switch_state, 6);
  enmpc_fcs_mpc_params p;
  enmpc_fcs_mpc_default_params(&p);
  p.horizon = 0;
  EXPECT_EQ(enmpc_fcs_mpc_configure(k.c, &p), ENMPC_ERROR_PARAMS);
  EXPECT_EQ(std::string(enmpc_fcs_mpc_message(k.c)).rfind("params.horizon: ", 0), 0U)
      << enmpc_fcs_mpc_message(k.c);
  enmpc_fcs_mpc_default_params(&p);
  p.flux_source = 7;
  EXPECT_EQ(enmpc_fcs_mpc_configure(k.c, &p), ENMPC_ERROR_PARAMS);
  enmpc_fcs_mpc_default_params(&p);
  EXPECT_EQ(enmpc_fcs_mpc_configure(k.c, &p), ENMPC_OK) << enmpc_fcs_mpc_message(k.c);
  m.i_alpha = 1e9;  // beyond the plausibility bound: a sensor fault
  EXPECT_EQ(enmpc_fcs_mpc_step(k.c, &m, &d), ENMPC_OK);
  EXPECT_EQ(d.fault, 1);
}

// Replays the inputs of a simulated run (the sim's estimator or the plant's flux) through the C
// interface and through FcsMpc<double>: the same decisions, every step.
void same_decisions(const char* flux_source) {
  using namespace enmpc::sim;
  Scenario s;
  s.reference = ramp_then_hold(2.0, 0.2);
  s.controller.type = "fcs-mpc";
  s.controller.set("flux_source", std::string(flux_source));
  s.controller.set("switching_weight", 10.0);
  s.duration = 0.3;
  const std::vector<enmpc::LimMeasurement<double>> inputs = record_fcs_mpc_inputs(s);
  ASSERT_FALSE(inputs.empty());
  enmpc::FcsMpc<double> reference(fcs_mpc_params(s));
  CController k;
  enmpc_fcs_mpc_params p;
  enmpc_fcs_mpc_default_params(&p);
  p.switching_weight = 10;
  const bool given = std::strcmp(flux_source, "true") == 0;
  p.flux_source = given ? ENMPC_FLUX_GIVEN : ENMPC_FLUX_ESTIMATED;
  ASSERT_EQ(enmpc_fcs_mpc_configure(k.c, &p), ENMPC_OK) << enmpc_fcs_mpc_message(k.c);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const auto& x = inputs[i].measured;
    enmpc_fcs_mpc_measurements m{x.i_alpha,      x.i_beta,      x.v,
                                 x.lambda_alpha, x.lambda_beta, inputs[i].w[0]};
    enmpc_fcs_mpc_decision d{};
    ASSERT_EQ(enmpc_fcs_mpc_step(k.c, &m, &d), ENMPC_OK);
    const auto want = reference.step(inputs[i]);
    ASSERT_EQ(d.switch_state, want.pattern.segments[0].state) << flux_source << " step " << i;
    ASSERT_EQ(d.fault, want.fault ? 1 : 0);
  }
}

TEST(CapiFcsMpc, DecidesAsTheCoreOnRecordedStatesWithTheFluxGiven) {
  same_decisions("true");
}

TEST(CapiFcsMpc, ItsEstimatorIsTheSimulatorsOnRecordedStates) {
  same_decisions("estimated");
}

}  // namespace
