/**
 * @file
 * C99 interface to the ENMPC speed controller (objective 13 or the trade-off formulation of
 * docs/TRADEOFF.md, Algorithm 1) with its voltage-model flux estimator (eq 15), for drive
 * firmware and foreign-language bindings.
 *
 * The caller owns the memory: ask enmpc_memory_size(), give a buffer of that size (any
 * alignment: enmpc_init() aligns inside it) to enmpc_init(), then enmpc_configure() from a plain
 * parameter struct (checked; an error code plus a one-line message) and call enmpc_step() once per
 * sampling period. Nothing allocates, throws or reads a clock.
 *
 * The scalar is `double`, or `float` when ENMPC_C_FLOAT is defined; the library and its
 * callers must agree (enmpc_real_bytes() says what the library was built with).
 */
#ifndef ENMPC_ENMPC_H
#define ENMPC_ENMPC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#ifdef ENMPC_C_FLOAT
typedef float enmpc_real;
#else
typedef double enmpc_real;
#endif

/** Largest control horizon Nu (kMaxControlHorizon of the C++ core). */
#define ENMPC_MAX_CONTROL_HORIZON 6
/** Largest number of prediction steps N (kMaxPredictionSteps). */
#define ENMPC_MAX_PREDICTION_STEPS 16
/** Entries of enmpc_measurements.w: w(k) and the end of every prediction step, plus a delay. */
#define ENMPC_MAX_REFERENCES (ENMPC_MAX_PREDICTION_STEPS + 2)
/** A measured current whose magnitude exceeds this many times params.current_max (500 A for the
 * paper's 50 A limit), or that is not finite, is taken for a sensor fault, not for the
 * machine's current: enmpc_step() faults that step and its flux estimator skips the sample. */
#define ENMPC_CURRENT_PLAUSIBILITY 10

typedef enum enmpc_status {
  ENMPC_OK = 0,
  ENMPC_ERROR_NULL = 1,          /**< a required pointer argument is NULL */
  ENMPC_ERROR_MEMORY_SIZE = 2,   /**< the buffer is smaller than enmpc_memory_size() */
  ENMPC_ERROR_PARAMS = 4,        /**< a parameter is impossible: see enmpc_message() */
  ENMPC_ERROR_NOT_CONFIGURED = 5 /**< step before a successful enmpc_configure() */
} enmpc_status;

/** Where the secondary flux the controller predicts from comes from. */
typedef enum enmpc_flux_source {
  ENMPC_FLUX_ESTIMATED = 0, /**< the built-in voltage-model estimator (eq 15) (default) */
  ENMPC_FLUX_GIVEN = 1      /**< the caller passes lambda_alpha/beta in the measurements */
} enmpc_flux_source;

/** The objective of the search (EnmpcObjective, docs/controller.md). */
typedef enum enmpc_formulation {
  ENMPC_FORMULATION_PAPER = 0,   /**< objective (13) as printed (default; `enmpc reproduce`) */
  ENMPC_FORMULATION_TRADEOFF = 1 /**< speed error, P_j T_j and a terminal flux term (TRADEOFF.md) */
} enmpc_formulation;

/** The controller's motor model (LimParameters), SI units; defaults are Table 2. */
typedef struct enmpc_motor {
  enmpc_real Rs; /**< primary resistance [ohm] */
  enmpc_real Rr; /**< secondary resistance [ohm] */
  enmpc_real Ls; /**< primary inductance [H] */
  enmpc_real Lr; /**< secondary inductance [H] */
  enmpc_real Lm; /**< magnetizing inductance [H] */
  enmpc_real h;  /**< pole pitch [m] */
  enmpc_real M;  /**< mover mass [kg] */
  enmpc_real D;  /**< viscous friction [kg/s] */
  enmpc_real np; /**< pole pairs [-] */
} enmpc_motor;

/** Every setting of the controller: the motor model (LimMachine) and the dc link
 * (TwoLevelConverter), the settings of both objectives (EnmpcParams), then `formulation` and the
 * settings of each objective (PaperObjective, TradeoffObjective): only those of the chosen one
 * are read, so a struct zeroed by hand keeps working for objective (13) once its three fields
 * are set. Start from enmpc_default_params(). */
typedef struct enmpc_params {
  enmpc_motor model;
  enmpc_real vdc;                                     /**< DC-link voltage [V] */
  enmpc_real Ts;                                      /**< sampling period [s] */
  int control_horizon;                                /**< Nu, 1..ENMPC_MAX_CONTROL_HORIZON */
  int prediction_steps;                               /**< N, Nu..ENMPC_MAX_PREDICTION_STEPS */
  uint8_t step_multiples[ENMPC_MAX_PREDICTION_STEPS]; /**< step lengths in Ts, 1..100 */
  enmpc_real Q;                            /**< speed-error weight [1/(m/s)^2] (objective 13) */
  enmpc_real P[ENMPC_MAX_CONTROL_HORIZON]; /**< switching weights P_j (objective 13) */
  enmpc_real flux_max;                     /**< secondary-flux limit [Wb] */
  enmpc_real current_max;                  /**< primary-current limit [A] */
  enmpc_real current_weight; /**< Q_i: copper-loss weight on |i_s(k+j)|^2 [1/A^2]; 0 = off */
  int load_measured;         /**< 1: predict with the measured load force; 0: with F_L = 0 */
  int reference_preview;     /**< 1: use w(k+j) over the horizon; 0: hold w(k) */
  int computation_delay;     /**< 0 or 1 period */
  uint32_t node_budget;      /**< anytime mode: at most this many nodes; 0 = no budget (exact) */
  int flux_source;           /**< an enmpc_flux_source */
  int formulation;           /**< an enmpc_formulation: which of the two groups below is read */
  /* ENMPC_FORMULATION_PAPER, objective (13): */
  enmpc_real Pi;             /**< integrated-error weight [-] (objective 13) */
  enmpc_real K;              /**< integral gain [1/(m/s)] per period (eq 14) */
  enmpc_real integral_limit; /**< |E| saturation of eq (14) */
  /* ENMPC_FORMULATION_TRADEOFF (docs/TRADEOFF.md): */
  enmpc_real flux_weight;        /**< Q_lambda: terminal flux-magnitude error weight [1/Wb^2] */
  enmpc_real flux_reference;     /**< lambda*: secondary-flux magnitude to hold [Wb] */
  enmpc_real load_observer_time; /**< T_o of the load-force observer [s], > 0 */
  enmpc_real offset_time;        /**< T_i of the reference shift [s]; 0 = off */
} enmpc_params;

/** What the drive measured at instant k. */
typedef struct enmpc_measurements {
  enmpc_real i_alpha, i_beta;           /**< primary currents [A] */
  enmpc_real v;                         /**< mover speed [m/s] */
  enmpc_real lambda_alpha, lambda_beta; /**< secondary flux [Wb]; read with ENMPC_FLUX_GIVEN */
  enmpc_real load_force;                /**< [N]; read when load_measured = 1 */
  /** Speed reference [m/s]: w[i] at k + enmpc_reference_time(i) periods, for
   * i < enmpc_reference_count(). */
  enmpc_real w[ENMPC_MAX_REFERENCES];
} enmpc_measurements;

/** What the controller decided at instant k. */
typedef struct enmpc_decision {
  uint8_t switch_state; /**< index into U (eq 10) the inverter holds over the next period */
  uint8_t legs[3];      /**< its leg positions u1, u2, u3 (1 = upper switch on) */
  enmpc_real cost;      /**< J* of the objective (infinite when no sequence was finite) */
  uint32_t nodes;       /**< prediction steps spent */
  int limits_hit;       /**< no sequence kept flux and current within limits */
  int budget_exhausted; /**< the node budget ran out (best found so far applied) */
  int fault;            /**< unusable input or settings: a safe zero vector was returned */
} enmpc_decision;

typedef struct enmpc_controller enmpc_controller;

/** Bytes of enmpc_real the library was built with (4 or 8). */
size_t enmpc_real_bytes(void);
/** Bytes of memory one controller needs, alignment slack included. */
size_t enmpc_memory_size(void);

/** The paper's settings (Section IV-A, Table 2): Nu = 1, schedule Ts, Ts, 4Ts, 4Ts. */
void enmpc_default_params(enmpc_params* params);
/** Sets the default prediction schedule for params->control_horizon, formulation and Ts
 * (set_default_schedule: the trade-off schedule's coarse steps keep their time at any Ts). */
void enmpc_default_schedule(enmpc_params* params);

/** Builds an unconfigured controller in `memory` (`size` bytes); `*controller` points into it. */
enmpc_status enmpc_init(void* memory, size_t size, enmpc_controller** controller);

/** Checks and applies `params`, then resets. On ENMPC_ERROR_PARAMS the controller stays
 * unconfigured (every step returns a safe state with fault = 1) and enmpc_message() names the
 * field and what is allowed. */
enmpc_status enmpc_configure(enmpc_controller* controller, const enmpc_params* params);

/** One line about the last enmpc_configure() or refused enmpc_reset(): "ok" or what is wrong
 * (static storage). */
const char* enmpc_message(const enmpc_controller* controller);

/** Back to a start: switch state `previous` held (index into U, 6 = all lower switches on),
 * integrated error E = `integral_error`; the flux estimator restarts from zero flux at the
 * current of the next step. Returns ENMPC_ERROR_PARAMS and changes nothing if `previous` is
 * not 0..7 or `integral_error` is not finite (enmpc_message() says which);
 * ENMPC_ERROR_NOT_CONFIGURED before a successful enmpc_configure(). */
enmpc_status enmpc_reset(enmpc_controller* controller, uint8_t previous, enmpc_real integral_error);

/** Number of entries of enmpc_measurements.w read, and the time of entry i in periods. */
int enmpc_reference_count(const enmpc_controller* controller);
int enmpc_reference_time(const enmpc_controller* controller, int i);

/** One sampling instant. Always fills `decision` with a valid switch state; returns
 * ENMPC_ERROR_NOT_CONFIGURED (with decision->fault = 1) when not configured. Unusable
 * measurements (non-finite values, a current beyond ENMPC_CURRENT_PLAUSIBILITY) give the zero
 * vector with decision->fault = 1 for that step; the built-in estimator does not integrate such
 * a current sample and integrates the periods it missed at the next usable one, so the steps
 * after it decide normally. */
enmpc_status enmpc_step(enmpc_controller* controller, const enmpc_measurements* measurements,
                        enmpc_decision* decision);

#ifdef __cplusplus
}
#endif

#endif /* ENMPC_ENMPC_H */
