/**
 * @file
 * C99 interface to the long-horizon current FCS-MPC (docs/fcs_mpc.md): FOC's speed loop and
 * rotor-flux orientation, and a direct current controller minimising the squared current error
 * plus lambda_u per leg transition over N periods, solved exactly by a sphere decoder; with the
 * voltage-model flux estimator (eq 15) of enmpc.h built in.
 *
 * The same pattern as enmpc.h: the caller owns the memory (enmpc_fcs_mpc_memory_size(), any
 * alignment), enmpc_fcs_mpc_configure() checks a plain parameter struct, enmpc_fcs_mpc_step()
 * runs once per sampling period. Nothing allocates, throws or reads a clock. enmpc_real,
 * enmpc_motor, enmpc_status and enmpc_flux_source are enmpc.h's.
 */
#ifndef ENMPC_FCS_MPC_H
#define ENMPC_FCS_MPC_H

#include "enmpc/enmpc.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest horizon N (kFcsMpcMaxHorizon of the C++ core). */
#define ENMPC_FCS_MPC_MAX_HORIZON 12

/** Every setting (FcsMpcParams); start from enmpc_fcs_mpc_default_params(). */
typedef struct enmpc_fcs_mpc_params {
  enmpc_motor model;
  enmpc_real vdc;              /**< DC-link voltage of eq (9) [V] */
  enmpc_real Ts;               /**< sampling period [s], 1e-6 .. 1e-2 */
  int horizon;                 /**< N, 1..ENMPC_FCS_MPC_MAX_HORIZON */
  int long_steps;              /**< the last long_steps of the N are long ones, 0..N */
  int long_step_periods;       /**< a long step's length in Ts, 1..64 */
  enmpc_real switching_weight; /**< lambda_u [A^2 per leg transition], > 0 */
  int prediction_substeps;     /**< RK4 steps per Ts in the prediction, 1..16 */
  enmpc_real flux_reference;   /**< |lambda_r|* [Wb] */
  enmpc_real speed_kp;         /**< speed PI [N/(m/s)] */
  enmpc_real speed_ki;         /**< speed PI [N/m] */
  enmpc_real force_max;        /**< |F*| limit [N] */
  enmpc_real current_max;      /**< |i*| limit [A] */
  uint32_t node_budget;        /**< sphere-decoder nodes after the first leaf; 0 = exact */
  int computation_delay;       /**< 0 or 1 period */
  int flux_source;             /**< an enmpc_flux_source */
} enmpc_fcs_mpc_params;

/** What the drive measured at instant k. */
typedef struct enmpc_fcs_mpc_measurements {
  enmpc_real i_alpha, i_beta;           /**< primary currents [A] */
  enmpc_real v;                         /**< mover speed [m/s] */
  enmpc_real lambda_alpha, lambda_beta; /**< secondary flux [Wb]; read with ENMPC_FLUX_GIVEN */
  enmpc_real w;                         /**< speed reference w(k) [m/s] */
} enmpc_fcs_mpc_measurements;

/** What the controller decided at instant k. */
typedef struct enmpc_fcs_mpc_decision {
  uint8_t switch_state;       /**< index into U (eq 10) the inverter holds over the next period */
  uint8_t legs[3];            /**< its leg positions u1, u2, u3 (1 = upper switch on) */
  enmpc_real cost;            /**< J of the chosen sequence [A^2] */
  uint32_t nodes;             /**< sphere-decoder nodes of this step */
  enmpc_real force_reference; /**< F* [N] */
  enmpc_real id_reference;    /**< id* [A] */
  enmpc_real iq_reference;    /**< iq* [A] */
  int budget_exhausted;       /**< the node budget stopped the search (best leaf applied) */
  int fault;                  /**< unusable input or settings: a safe zero vector was returned */
} enmpc_fcs_mpc_decision;

typedef struct enmpc_fcs_mpc enmpc_fcs_mpc;

/** Bytes of memory one controller needs, alignment slack included. */
size_t enmpc_fcs_mpc_memory_size(void);
/** The defaults of docs/fcs_mpc.md (Table 2's LIM, Vdc 400 V, Ts 25 us, N 5). */
void enmpc_fcs_mpc_default_params(enmpc_fcs_mpc_params* params);
/** Builds an unconfigured controller in `memory` (`size` bytes). */
enmpc_status enmpc_fcs_mpc_init(void* memory, size_t size, enmpc_fcs_mpc** controller);
/** Checks and applies `params`, then resets. On ENMPC_ERROR_PARAMS the controller stays
 * unconfigured and enmpc_fcs_mpc_message() names the field and what is allowed. */
enmpc_status enmpc_fcs_mpc_configure(enmpc_fcs_mpc* controller, const enmpc_fcs_mpc_params* params);
/** One line about the last enmpc_fcs_mpc_configure(): "ok" or what is wrong. */
const char* enmpc_fcs_mpc_message(const enmpc_fcs_mpc* controller);
/** Back to a start: integrators empty, the inverter at 000, the estimator at zero flux. */
enmpc_status enmpc_fcs_mpc_reset(enmpc_fcs_mpc* controller);
/** Back to a known running state (a restart, a replay): rotor-flux angle `angle` [rad], speed-PI
 * integral `force_integral` [N], the inverter holding switch state `applied` (0..7); no previous
 * solution, the estimator at zero flux. ENMPC_ERROR_PARAMS (and nothing changed) if `applied`
 * is not 0..7 or a number is not finite. */
enmpc_status enmpc_fcs_mpc_resume(enmpc_fcs_mpc* controller, enmpc_real angle,
                                  enmpc_real force_integral, uint8_t applied);
/** One sampling instant. Always fills `decision` with a valid switch state; unusable
 * measurements (non-finite, a current beyond ENMPC_CURRENT_PLAUSIBILITY x current_max) give
 * the zero vector with fault = 1 for that step. */
enmpc_status enmpc_fcs_mpc_step(enmpc_fcs_mpc* controller,
                                const enmpc_fcs_mpc_measurements* measurements,
                                enmpc_fcs_mpc_decision* decision);

#ifdef __cplusplus
}
#endif

#endif /* ENMPC_FCS_MPC_H */
