/* The C interface as a C99 program sees it (built with -std=c99 -pedantic -Werror): memory
 * query and caller-owned buffer, validation with code and message, steps with diagnostics,
 * faults on nonsense, reset. Exit status 0 when every check holds. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "enmpc/enmpc.h"
#include "enmpc/fcs_mpc.h"

static int failures = 0;

#define CHECK(condition)                                                            \
  do {                                                                              \
    if (!(condition)) {                                                             \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #condition); \
      ++failures;                                                                   \
    }                                                                               \
  } while (0)

/* Static storage, aligned for any scalar: what firmware without a heap would use. */
static union {
  double align_double;
  long long align_long;
  unsigned char bytes[4096];
} memory;

/* The FCS-MPC's buffer: its lattice (about 11 kB in double) lives in the controller. */
static union {
  double align_double;
  long long align_long;
  unsigned char bytes[16384];
} fcs_memory;

/* The FCS-MPC interface: memory, validation with message, a step from rest, a fault. */
static void check_fcs_mpc(void) {
  enmpc_fcs_mpc* f = NULL;
  enmpc_fcs_mpc_params p;
  enmpc_fcs_mpc_measurements fm;
  enmpc_fcs_mpc_decision fd;
  CHECK(enmpc_fcs_mpc_memory_size() + 1 <= sizeof fcs_memory.bytes);
  CHECK(enmpc_fcs_mpc_init(fcs_memory.bytes + 1, sizeof fcs_memory.bytes - 1, &f) == ENMPC_OK);
  memset(&fm, 0, sizeof fm);
  CHECK(enmpc_fcs_mpc_step(f, &fm, &fd) == ENMPC_ERROR_NOT_CONFIGURED && fd.fault == 1);
  enmpc_fcs_mpc_default_params(&p);
  p.switching_weight = 0;
  CHECK(enmpc_fcs_mpc_configure(f, &p) == ENMPC_ERROR_PARAMS);
  CHECK(strncmp(enmpc_fcs_mpc_message(f), "params.switching_weight: ", 25) == 0);
  enmpc_fcs_mpc_default_params(&p);
  CHECK(enmpc_fcs_mpc_configure(f, &p) == ENMPC_OK);
  fm.w = (enmpc_real)0.1; /* from rest, a speed reference: the current loop must act */
  CHECK(enmpc_fcs_mpc_step(f, &fm, &fd) == ENMPC_OK);
  CHECK(fd.fault == 0 && fd.switch_state < 8 && fd.id_reference > 0);
  fm.i_beta = NAN;
  CHECK(enmpc_fcs_mpc_step(f, &fm, &fd) == ENMPC_OK && fd.fault == 1 && fd.switch_state == 6);
}

static void fill_reference(const enmpc_controller* c, enmpc_measurements* m, enmpc_real w) {
  int i;
  for (i = 0; i < enmpc_reference_count(c); ++i) m->w[i] = w;
}

int main(void) {
  enmpc_controller* c = NULL;
  enmpc_params params;
  enmpc_measurements m;
  enmpc_decision d;
  int k, active = 0;

  CHECK(enmpc_real_bytes() == sizeof(enmpc_real));
  CHECK(enmpc_memory_size() > 0 && enmpc_memory_size() + 1 <= sizeof memory.bytes);

  /* Init: null pointers, a buffer too small, then an odd address with exactly the size
   * asked for (the library aligns inside it). */
  CHECK(enmpc_init(NULL, sizeof memory.bytes, &c) == ENMPC_ERROR_NULL);
  CHECK(enmpc_init(memory.bytes, enmpc_memory_size() - 1, &c) == ENMPC_ERROR_MEMORY_SIZE);
  CHECK(enmpc_init(memory.bytes + 1, enmpc_memory_size(), &c) == ENMPC_OK);
  CHECK(c != NULL && (unsigned char*)c >= memory.bytes + 1);
  CHECK((unsigned char*)c < memory.bytes + 1 + enmpc_memory_size());

  /* Not configured: a safe state (zero vector, lower switches) and the fault flag. */
  memset(&m, 0, sizeof m);
  CHECK(enmpc_step(c, &m, &d) == ENMPC_ERROR_NOT_CONFIGURED);
  CHECK(d.fault == 1 && d.switch_state == 6);

  /* The paper's defaults (Section IV-A, Table 2). */
  enmpc_default_params(&params);
  CHECK(params.control_horizon == 1 && params.prediction_steps == 4);
  CHECK(params.step_multiples[0] == 1 && params.step_multiples[2] == 4);
  CHECK(fabs((double)params.Ts - 100e-6) < 1e-10 && fabs((double)params.Q - 1e6) < 1e-3);
  CHECK(fabs((double)params.model.Rs - 5.3685) < 1e-5);

  /* Validation: each bad field gives ENMPC_ERROR_PARAMS and a message naming it. */
  params.control_horizon = 7;
  CHECK(enmpc_configure(c, &params) == ENMPC_ERROR_PARAMS);
  CHECK(strstr(enmpc_message(c), "params.control_horizon") != NULL);
  CHECK(strstr(enmpc_message(c), "1..6") != NULL);
  enmpc_default_params(&params);
  params.Ts = (enmpc_real)NAN;
  CHECK(enmpc_configure(c, &params) == ENMPC_ERROR_PARAMS);
  CHECK(strstr(enmpc_message(c), "params.Ts") != NULL);
  enmpc_default_params(&params);
  params.model.Lm = params.model.Ls * 2;
  CHECK(enmpc_configure(c, &params) == ENMPC_ERROR_PARAMS);
  CHECK(strstr(enmpc_message(c), "params.model") != NULL);
  CHECK(strstr(enmpc_message(c), "sigma") != NULL);
  enmpc_default_params(&params);
  params.flux_source = 5;
  CHECK(enmpc_configure(c, &params) == ENMPC_ERROR_PARAMS);
  CHECK(strstr(enmpc_message(c), "params.flux_source") != NULL);
  CHECK(strchr(enmpc_message(c), '\n') == NULL);
  /* A rejected configuration leaves the controller unusable, not half-set. */
  CHECK(enmpc_step(c, &m, &d) == ENMPC_ERROR_NOT_CONFIGURED && d.fault == 1);

  /* The trade-off fields: defaults are EnmpcParams'; out of range names the field. */
  enmpc_default_params(&params);
  CHECK(params.formulation == ENMPC_FORMULATION_PAPER && params.current_weight == 0);
  CHECK(fabs((double)params.flux_weight - 1e6) < 1e-3);
  CHECK(fabs((double)params.flux_reference - 0.3) < 1e-6);
  CHECK(fabs((double)params.load_observer_time - 2e-3) < 1e-9);
  CHECK(fabs((double)params.offset_time - 50e-3) < 1e-9);
  CHECK(params.Pi == 500 && params.K == 150 && params.integral_limit == 1000);
  params.formulation = 2;
  CHECK(enmpc_configure(c, &params) == ENMPC_ERROR_PARAMS);
  CHECK(strstr(enmpc_message(c), "params.formulation") != NULL);
  params.formulation = ENMPC_FORMULATION_TRADEOFF;
  params.load_observer_time = 0;
  CHECK(enmpc_configure(c, &params) == ENMPC_ERROR_PARAMS);
  CHECK(strstr(enmpc_message(c), "load_observer_time") != NULL);
  CHECK(strstr(enmpc_message(c), "> 0") != NULL); /* the message is not cut short */
  params.Pi = -1; /* objective (13)'s: the trade-off formulation does not read it */
  CHECK(enmpc_configure(c, &params) == ENMPC_ERROR_PARAMS);
  CHECK(strstr(enmpc_message(c), "load_observer_time") != NULL);
  params.load_observer_time = (enmpc_real)2e-3;
  CHECK(enmpc_configure(c, &params) == ENMPC_OK);
  params.Pi = 500;
  params.load_observer_time = 0;
  params.formulation = ENMPC_FORMULATION_PAPER; /* objective 13 does not read it */
  CHECK(enmpc_configure(c, &params) == ENMPC_OK);
  params.current_weight = -1;
  CHECK(enmpc_configure(c, &params) == ENMPC_ERROR_PARAMS);
  CHECK(strstr(enmpc_message(c), "params.current_weight") != NULL);

  /* The trade-off schedule follows the formulation and Ts: 1, 1, 4, 4, 8 periods at 100 us,
   * 1, 1, 16, 16, 32 at 25 us; objective 13's stays 1, 1, 4, 4 at any Ts. */
  enmpc_default_params(&params);
  params.formulation = ENMPC_FORMULATION_TRADEOFF;
  enmpc_default_schedule(&params);
  CHECK(params.prediction_steps == 5 && params.step_multiples[2] == 4);
  CHECK(params.step_multiples[4] == 8);
  params.Ts = (enmpc_real)25e-6;
  enmpc_default_schedule(&params);
  CHECK(params.prediction_steps == 5 && params.step_multiples[1] == 1);
  CHECK(params.step_multiples[2] == 16 && params.step_multiples[4] == 32);
  CHECK(enmpc_configure(c, &params) == ENMPC_OK);
  params.formulation = ENMPC_FORMULATION_PAPER;
  enmpc_default_schedule(&params);
  CHECK(params.prediction_steps == 4 && params.step_multiples[2] == 4);

  /* Nu = 2 with its default schedule. */
  enmpc_default_params(&params);
  params.control_horizon = 2;
  enmpc_default_schedule(&params);
  CHECK(params.prediction_steps == 4);
  CHECK(enmpc_configure(c, &params) == ENMPC_OK);
  CHECK(strcmp(enmpc_message(c), "params: ok") == 0);
  CHECK(enmpc_reference_count(c) == 5);
  CHECK(enmpc_reference_time(c, 0) == 0 && enmpc_reference_time(c, 4) == 10);

  /* From rest towards 2 m/s: the controller applies active vectors, with diagnostics. */
  memset(&m, 0, sizeof m);
  fill_reference(c, &m, (enmpc_real)0.1);
  for (k = 0; k < 20; ++k) {
    CHECK(enmpc_step(c, &m, &d) == ENMPC_OK);
    CHECK(d.switch_state < 8 && d.fault == 0 && d.limits_hit == 0);
    CHECK(d.nodes > 0 && isfinite((double)d.cost) && d.cost >= 0);
    active += d.switch_state < 6;
  }
  CHECK(active > 0);
  CHECK(d.legs[0] <= 1 && d.legs[1] <= 1 && d.legs[2] <= 1);

  /* Nonsense input: a valid state and the fault flag; the next sane step is fine again. */
  m.v = (enmpc_real)NAN;
  CHECK(enmpc_step(c, &m, &d) == ENMPC_OK);
  CHECK(d.fault == 1 && (d.switch_state == 6 || d.switch_state == 7));
  m.v = 0;
  CHECK(enmpc_step(c, &m, &d) == ENMPC_OK && d.fault == 0);

  /* Reset is a true restart: the same inputs give the same decisions again. */
  {
    uint8_t first[10];
    enmpc_real cost[10];
    enmpc_reset(c, 6, 0);
    for (k = 0; k < 10; ++k) {
      enmpc_step(c, &m, &d);
      first[k] = d.switch_state;
      cost[k] = d.cost;
    }
    enmpc_reset(c, 6, 0);
    for (k = 0; k < 10; ++k) {
      enmpc_step(c, &m, &d);
      CHECK(d.switch_state == first[k] && d.cost == cost[k]);
    }
  }

  /* Given flux: an impossible flux far beyond the limit makes every sequence infeasible. */
  params.flux_source = ENMPC_FLUX_GIVEN;
  CHECK(enmpc_configure(c, &params) == ENMPC_OK);
  m.lambda_alpha = 5;
  CHECK(enmpc_step(c, &m, &d) == ENMPC_OK);
  CHECK(d.limits_hit == 1 && d.fault == 0 && d.switch_state < 8);

  check_fcs_mpc();

  if (failures == 0)
    printf("test_capi (%u-byte enmpc_real): all checks passed\n", (unsigned)enmpc_real_bytes());
  return failures == 0 ? 0 : 1;
}
