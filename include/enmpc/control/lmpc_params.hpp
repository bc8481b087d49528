#pragma once
/// @file
/// Settings of the linearised continuous-set MPC with PWM, the paper's "MPC controller of [10]"
/// (Sections I, III and Fig. 5). Formulation, defaults and the studies behind them: docs/lmpc.md.

#include <cmath>
#include <cstdint>

#include "enmpc/error.hpp"

#include "enmpc/model/lim_parameters.hpp"

namespace enmpc {

/// Largest control horizon Nu (voltage moves) accepted.
inline constexpr int kLmpcMaxControlHorizon = 5;
/// Largest prediction horizon N accepted [periods].
inline constexpr int kLmpcMaxPredictionSteps = 20;
/// Fewest and most sides of the polygons that replace the flux and current circles.
inline constexpr int kLmpcMinPolygonSides = 12;
inline constexpr int kLmpcMaxPolygonSides = 24;

/// How the model linearised over one period is made discrete.
enum class LmpcDiscretisation : std::uint8_t {
  kZeroOrderHold,  ///< exact for the affine model with V held: matrix exponential (default)
  kEuler,          ///< forward Euler, the paper's discretisation for ENMPC (Section II-A)
};

/// Which solver answers the QP.
enum class LmpcSolver : std::uint8_t {
  kIpopt,      ///< Ipopt (interior point, COIN-OR), in src/sim
  kActiveSet,  ///< the tailored dense dual active-set solver (Goldfarb-Idnani), header-only;
               ///< the default: it agrees with Ipopt to 1e-6 and is ~1000x faster (docs/lmpc.md)
};

/// What the predictor knows of the load force F_L (as EnmpcParams).
enum class LmpcLoadKnowledge : std::uint8_t {
  kNone,      ///< predicts with F_L = 0; the integral term absorbs the load (default)
  kMeasured,  ///< predicts with the measured F_L
};

/// Everything the linearised MPC needs. Defaults: docs/lmpc.md says where each comes from.
template <typename Scalar>
struct LmpcParams {
  LimParameters<Scalar> model{};             ///< nominal motor model (Table 2)
  Scalar vdc = Scalar(400);                  ///< DC-link voltage [V] (eq 9 scaling)
  Scalar carrier_frequency = Scalar(10000);  ///< PWM carrier = sampling frequency [Hz]
  int prediction_steps = 10;                 ///< N [periods]
  int control_horizon = 2;                   ///< Nu [moves]; V held after move Nu-1
  LmpcDiscretisation discretisation = LmpcDiscretisation::kZeroOrderHold;
  Scalar Q = Scalar(1e6);                ///< speed-error weight [1/(m/s)^2] (as objective 13)
  Scalar Pi = Scalar(500);               ///< integrated-error weight [-] (as objective 13)
  Scalar K = Scalar(150);                ///< integral gain per period [1/(m/s)] (as eq 14)
  Scalar integral_limit = Scalar(1000);  ///< |E| at which eq (14) saturates (as ENMPC)
  Scalar flux_reference = Scalar(0.2);   ///< |lambda_r|* [Wb]
  Scalar flux_weight = Scalar(1e5);      ///< weight on (|lambda_r| - |lambda_r|*)^2 [1/Wb^2]
  Scalar R = Scalar(1e-3);               ///< voltage-increment weight [1/V^2]
  int polygon_sides = 16;                ///< sides of the polygons inscribed in the limit circles
  Scalar slack_linear = Scalar(1e10);    ///< weight on each slack s (a fraction of the limit)
  Scalar slack_quadratic = Scalar(1e6);  ///< weight on s^2
  Scalar flux_max = Scalar(0.45);        ///< secondary-flux limit [Wb] (Section II-C)
  Scalar current_max = Scalar(50);       ///< primary-current limit [A] (Section II-C)
  LmpcLoadKnowledge load_knowledge = LmpcLoadKnowledge::kNone;
  bool reference_preview = true;  ///< w(k+j) at each predicted instant, else hold w(k)
  LmpcSolver solver = LmpcSolver::kActiveSet;
  int max_iterations = 200;          ///< solver iteration limit; beyond it the fallback applies
  Scalar tolerance = Scalar(1e-12);  ///< solver convergence tolerance (Ipopt `tol`)
  bool warm_start = true;            ///< start from the previous solution, shifted

  constexpr Scalar period() const { return Scalar(1) / carrier_frequency; }
  /// Decision variables: (V_alpha, V_beta) per move, then the flux and the current slack.
  constexpr int variable_count() const { return 2 * control_horizon + 2; }

  Error validate() const {
    const auto finite_nonneg = [](Scalar x) { return std::isfinite(x) && x >= 0; };
    const auto finite_pos = [](Scalar x) { return std::isfinite(x) && x > 0; };
    if (model.validate() != Error::kNone) return Error::kLmpcModel;
    if (!finite_pos(vdc)) return Error::kLmpcNonPositiveVdc;
    if (!(carrier_frequency >= Scalar(100) && carrier_frequency <= Scalar(100000)))
      return Error::kLmpcCarrierRange;
    if (control_horizon < 1 || control_horizon > kLmpcMaxControlHorizon)
      return Error::kLmpcControlHorizonRange;
    if (prediction_steps < control_horizon || prediction_steps > kLmpcMaxPredictionSteps)
      return Error::kLmpcPredictionRange;
    if (!finite_nonneg(Q) || !finite_nonneg(Pi) || !finite_nonneg(K) ||
        !finite_nonneg(flux_weight) || !finite_nonneg(slack_linear) ||
        !finite_nonneg(slack_quadratic) || !finite_nonneg(R))
      return Error::kLmpcNegativeWeight;
    if (!finite_pos(R) || !finite_pos(slack_quadratic)) return Error::kLmpcNonPositiveIncrement;
    if (!finite_pos(flux_reference)) return Error::kLmpcNonPositiveFlux;
    if (polygon_sides < kLmpcMinPolygonSides || polygon_sides > kLmpcMaxPolygonSides)
      return Error::kLmpcPolygonRange;
    if (!finite_pos(flux_max) || !finite_pos(current_max)) return Error::kLmpcNonPositiveLimit;
    if (!finite_pos(integral_limit)) return Error::kLmpcNegativeWeight;
    if (max_iterations < 1 || !(tolerance > 0) || !(tolerance <= Scalar(1e-3)))
      return Error::kLmpcSolverLimits;
    return Error::kNone;
  }
};

}  // namespace enmpc
