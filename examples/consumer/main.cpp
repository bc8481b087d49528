// One ENMPC decision on the paper's motor (Table 2), the same decision through the C
// interface, and a short closed-loop run of the paper's high-speed experiment. Exits 1 if the
// two decisions differ or the run fails.
#include <cmath>
#include <cstdio>
#include <string>

#include <enmpc/enmpc.h>
#include <enmpc/enmpc.hpp>
#include <enmpc/sim/metrics.hpp>
#include <enmpc/sim/simulation.hpp>

int main() {
  // --- enmpc::core: one sampling instant of ENMPC (objective 13, Algorithm 1).
  const enmpc::EnmpcParams<double> params{};  // Nu = 1, Ts = 100 us
  // The LIM of Table 2 on the two-level inverter at 400 V (the defaults of both models).
  enmpc::LimEnmpc<double> controller(params, enmpc::LimMachine<double>(),
                                     enmpc::TwoLevelConverter<double>({400.0}));
  enmpc::EnmpcInput<double> input{};
  input.measured = {.i_alpha = 10.0,
                    .i_beta = 5.0,
                    .lambda_alpha = 0.27,
                    .lambda_beta = 0.0,
                    .v = 1.9};  // [A], [A], [Wb], [Wb], [m/s]
  input.w.fill(2.0);            // speed reference [m/s]
  const enmpc::EnmpcDecision<double> decision = controller.step(input);
  std::printf("core: switch state %d, cost %.6g, %u nodes, feasible %d\n",
              int(decision.switch_state), decision.cost, unsigned(decision.nodes),
              int(decision.feasible));

  // --- enmpc::c: the same instant through the C interface, flux given.
  enmpc_params c_params;
  enmpc_default_params(&c_params);
  c_params.flux_source = ENMPC_FLUX_GIVEN;
  alignas(16) static unsigned char memory[1 << 16];
  enmpc_controller* c_controller = nullptr;
  if (enmpc_memory_size() > sizeof memory ||
      enmpc_init(memory, sizeof memory, &c_controller) != ENMPC_OK ||
      enmpc_configure(c_controller, &c_params) != ENMPC_OK) {
    std::fprintf(stderr, "C interface: %s\n",
                 c_controller ? enmpc_message(c_controller) : "init failed");
    return 1;
  }
  enmpc_measurements measured{};
  measured.i_alpha = 10.0;
  measured.i_beta = 5.0;
  measured.lambda_alpha = 0.27;
  measured.v = 1.9;
  for (double& w : measured.w) w = 2.0;
  enmpc_decision c_decision{};
  enmpc_step(c_controller, &measured, &c_decision);
  std::printf("c:    switch state %d, cost %.6g\n", int(c_decision.switch_state), c_decision.cost);
  if (c_decision.switch_state != decision.switch_state) {
    std::fprintf(stderr, "the C interface decided differently from the core\n");
    return 1;
  }

  // --- enmpc::sim: 0.3 s of the paper's high-speed experiment (0 -> 2 m/s in 0.2 s, 350 N).
  enmpc::sim::Scenario scenario;
  scenario.duration = 0.3;  // [s]
  if (const std::string why = enmpc::sim::validate(scenario); !why.empty()) {
    std::fprintf(stderr, "scenario: %s\n", why.c_str());
    return 1;
  }
  const enmpc::sim::SimulationResult result = enmpc::sim::simulate(scenario);
  const enmpc::sim::Metrics metrics = enmpc::sim::compute_metrics(scenario, result);
  if (result.failed || !std::isfinite(metrics.rms_speed_error)) {
    std::fprintf(stderr, "simulation failed: %s\n", result.failure.c_str());
    return 1;
  }
  std::printf("sim:  rms speed error after ramp %.17g m/s\n", metrics.rms_speed_error);
  return 0;
}
