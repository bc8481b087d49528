/* Bare-metal replay (Cortex-M7 / M4F under QEMU): the controller, through the C interface,
 * decides on the recorded states of embedded/state_table.h; every decision must be the
 * host's, and the instructions of every enmpc_step() are counted with SysTick under
 * qemu -icount (docs/EMBEDDED.md). Exit status 0 only if every decision agrees. */
#include <stdint.h>

#include "enmpc/enmpc.h"
#include "semihosting.h"
#include "state_table.h"
#ifdef ENMPC_REPLAY_FCS_MPC
#include "enmpc/fcs_mpc.h"
#include "fcs_mpc_state_table.h"
#endif

#define SYST_CSR (*(volatile uint32_t*)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t*)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t*)0xE000E018u)
#define TICK_MASK 0x00FFFFFFu

static union {
  double align;
  unsigned char bytes[4096];
} memory;

static uint32_t ticks_between(uint32_t start, uint32_t end) {
  return (start - end) & TICK_MASK;
}

static void print_field(const char* name, uint64_t value) {
  semihosting_write(" ");
  semihosting_write(name);
  semihosting_write("=");
  semihosting_write_u64(value);
}

static int replay(enmpc_controller* c, int nu, const enmpc_recorded_state* states, int count) {
  enmpc_params params;
  enmpc_measurements m;
  enmpc_decision d;
  uint64_t total = 0, max = 0, nodes = 0;
  int i, j, mismatches = 0;
  enmpc_default_params(&params);
  params.control_horizon = nu;
  enmpc_default_schedule(&params);
  params.flux_source = ENMPC_FLUX_GIVEN;
  if (enmpc_configure(c, &params) != ENMPC_OK) {
    semihosting_write("FAIL: enmpc_configure: ");
    semihosting_write(enmpc_message(c));
    semihosting_write("\n");
    return 1;
  }
  for (i = 0; i < count; ++i) {
    const enmpc_recorded_state* s = &states[i];
    uint32_t start, end, ticks;
#ifdef ENMPC_C_FLOAT
    const uint8_t expected = s->expected_float;
#else
    const uint8_t expected = s->expected_double;
#endif
    if (s->window_start) enmpc_reset(c, s->previous, (enmpc_real)s->integral_error);
    m.i_alpha = (enmpc_real)s->i_alpha;
    m.i_beta = (enmpc_real)s->i_beta;
    m.lambda_alpha = (enmpc_real)s->lambda_alpha;
    m.lambda_beta = (enmpc_real)s->lambda_beta;
    m.v = (enmpc_real)s->v;
    m.load_force = (enmpc_real)s->load_force;
    for (j = 0; j < ENMPC_MAX_REFERENCES; ++j) m.w[j] = (enmpc_real)s->w[j < 5 ? j : 4];
    start = SYST_CVR;
    enmpc_step(c, &m, &d);
    end = SYST_CVR;
    ticks = ticks_between(start, end);
    total += ticks;
    if (ticks > max) max = ticks;
    nodes += d.nodes;
    if (d.switch_state != expected || d.fault) ++mismatches;
  }
  semihosting_write("result");
  print_field("nu", (uint64_t)nu);
  print_field("real_bytes", (uint64_t)enmpc_real_bytes());
  print_field("steps", (uint64_t)count);
  print_field("mismatches", (uint64_t)mismatches);
  print_field("nodes", nodes);
  print_field("ticks_total", total);
  print_field("ticks_max", max);
  semihosting_write("\n");
  return mismatches != 0;
}

#ifdef ENMPC_REPLAY_FCS_MPC
/* The FCS-MPC's controller: its lattice (about 11 kB in double) lives in it. */
static union {
  double align;
  unsigned char bytes[16384];
} fcs_memory;

/* The FCS-MPC on its table (the plant's flux given, each window resumed from the closed loop's
 * controller state): the host's
 * decisions, instructions per step. */
static int replay_fcs_mpc(int horizon, const enmpc_fcs_mpc_recorded_state* states, int count) {
  enmpc_fcs_mpc* c = 0;
  enmpc_fcs_mpc_params params;
  enmpc_fcs_mpc_measurements m;
  enmpc_fcs_mpc_decision d;
  uint64_t total = 0, max = 0, nodes = 0;
  int i, mismatches = 0;
  if (enmpc_fcs_mpc_memory_size() > sizeof fcs_memory.bytes ||
      enmpc_fcs_mpc_init(fcs_memory.bytes, sizeof fcs_memory.bytes, &c) != ENMPC_OK) {
    semihosting_write("FAIL: enmpc_fcs_mpc_init\n");
    return 1;
  }
  enmpc_fcs_mpc_default_params(&params);
  params.horizon = horizon;
  params.switching_weight = (enmpc_real)ENMPC_FCS_MPC_SWITCHING_WEIGHT;
  params.node_budget = ENMPC_FCS_MPC_NODE_BUDGET;
  params.flux_source = ENMPC_FLUX_GIVEN;
  if (enmpc_fcs_mpc_configure(c, &params) != ENMPC_OK) {
    semihosting_write("FAIL: enmpc_fcs_mpc_configure: ");
    semihosting_write(enmpc_fcs_mpc_message(c));
    semihosting_write("\n");
    return 1;
  }
  for (i = 0; i < count; ++i) {
    const enmpc_fcs_mpc_recorded_state* s = &states[i];
    uint32_t start, end, ticks;
#ifdef ENMPC_C_FLOAT
    const uint8_t expected = s->expected_float;
#else
    const uint8_t expected = s->expected_double;
#endif
    if (s->window_start)
      enmpc_fcs_mpc_resume(c, (enmpc_real)s->angle, (enmpc_real)s->force_integral, s->applied);
    m.i_alpha = (enmpc_real)s->i_alpha;
    m.i_beta = (enmpc_real)s->i_beta;
    m.lambda_alpha = (enmpc_real)s->lambda_alpha;
    m.lambda_beta = (enmpc_real)s->lambda_beta;
    m.v = (enmpc_real)s->v;
    m.w = (enmpc_real)s->w;
    start = SYST_CVR;
    enmpc_fcs_mpc_step(c, &m, &d);
    end = SYST_CVR;
    ticks = ticks_between(start, end);
    total += ticks;
    if (ticks > max) max = ticks;
    nodes += d.nodes;
    if (d.switch_state != expected || d.fault) ++mismatches;
  }
  semihosting_write("result controller=fcs-mpc");
  print_field("n", (uint64_t)horizon);
  print_field("real_bytes", (uint64_t)enmpc_real_bytes());
  print_field("steps", (uint64_t)count);
  print_field("mismatches", (uint64_t)mismatches);
  print_field("nodes", nodes);
  print_field("ticks_total", total);
  print_field("ticks_max", max);
  print_field("memory_bytes", (uint64_t)enmpc_fcs_mpc_memory_size());
  semihosting_write("\n");
  return mismatches != 0;
}
#endif

int main(void) {
  enmpc_controller* c = 0;
  uint32_t start, end, empty, block;
  int failed = 0;
  SYST_RVR = TICK_MASK;
  SYST_CVR = 0;
  SYST_CSR = 5u; /* enabled, processor clock, no interrupt */

  /* Calibration: what an empty measurement costs, and 4096 single instructions. */
  start = SYST_CVR;
  end = SYST_CVR;
  empty = ticks_between(start, end);
  start = SYST_CVR;
  __asm volatile(".rept 4096\n nop\n .endr\n");
  end = SYST_CVR;
  block = ticks_between(start, end);
  semihosting_write("calibration");
  print_field("empty_ticks", empty);
  print_field("nop_ticks", block);
  print_field("nops", 4096);
  print_field("memory_bytes", (uint64_t)enmpc_memory_size());
  semihosting_write("\n");

  if (enmpc_memory_size() > sizeof memory.bytes ||
      enmpc_init(memory.bytes, sizeof memory.bytes, &c) != ENMPC_OK) {
    semihosting_write("FAIL: enmpc_init\n");
    return 1;
  }
  failed |= replay(c, 1, enmpc_states_nu1, ENMPC_STATES_NU1_COUNT);
  failed |= replay(c, 2, enmpc_states_nu2, ENMPC_STATES_NU2_COUNT);
#ifdef ENMPC_REPLAY_FCS_MPC
  failed |= replay_fcs_mpc(5, enmpc_fcs_mpc_states_n5, ENMPC_FCS_MPC_STATES_N5_COUNT);
  failed |= replay_fcs_mpc(10, enmpc_fcs_mpc_states_n10, ENMPC_FCS_MPC_STATES_N10_COUNT);
#endif
  semihosting_write(failed ? "FAIL: a decision differs from the host's\n" : "PASS\n");
  return failed;
}
