#pragma once
/// @file
/// Discrete PI controller with an output limit and anti-windup by conditional integration
/// (clamping): the integral is advanced only when the limited output is not saturated, or when
/// the error drives the output back out of saturation (Astrom & Hagglund, "Advanced PID
/// Control", ISA 2006, Sec. 3.5). Forward-Euler integral: I(k+1) = I(k) + Ki dt e(k).
/// The time step is an argument of step(), never stored state.

#include <cmath>
#include <cstdint>

#include "enmpc/error.hpp"

namespace enmpc {

/// Gains and output limits of a PI controller; the units follow the loop it closes
/// (e.g. [N/(m/s)] and [N/m] for a speed loop giving a force).
template <typename Scalar>
struct PiParams {
  Scalar kp = Scalar(1);           ///< proportional gain [output/error]
  Scalar ki = Scalar(0);           ///< integral gain [output/(error s)]
  Scalar output_min = Scalar(-1);  ///< lower output limit [output]
  Scalar output_max = Scalar(1);   ///< upper output limit [output]

  Error validate() const {
    if (!std::isfinite(kp) || !std::isfinite(ki) || kp < 0 || ki < 0) return Error::kPiNegativeGain;
    if (std::isnan(output_min) || std::isnan(output_max) || output_min > output_max)
      return Error::kPiLimitsReversed;
    return Error::kNone;
  }
};

template <typename Scalar>
class PiController {
 public:
  PiController() = default;
  explicit PiController(const PiParams<Scalar>& params) { configure(params); }

  Error configure(const PiParams<Scalar>& params) {
    params_ = params;
    lower_ = params.output_min;
    upper_ = params.output_max;
    reset();
    return params.validate();
  }

  /// Integral part back to `integral` [output], clamped into the output limits.
  void reset(Scalar integral = Scalar(0)) { integral_ = clamp(integral); }

  /// Changes the output limits from now on (e.g. the voltage left for the q axis); the
  /// integral is clamped into them.
  void set_output_limits(Scalar lower, Scalar upper) {
    lower_ = lower;
    upper_ = upper > lower ? upper : lower;
    integral_ = clamp(integral_);
  }

  /// One step of length `dt` [s] on `error` (reference - measurement); `feedforward` is
  /// added before the limit. A non-finite error or dt leaves the integral untouched and
  /// returns the limited feedforward.
  Scalar step(Scalar error, Scalar dt, Scalar feedforward = Scalar(0)) {
    if (!std::isfinite(error) || !std::isfinite(dt) || !std::isfinite(feedforward)) {
      saturated_ = false;
      return clamp(std::isfinite(feedforward) ? feedforward : Scalar(0));
    }
    const Scalar unlimited = feedforward + params_.kp * error + integral_;  // u = Kp e + I
    const Scalar output = clamp(unlimited);
    saturated_ = output != unlimited;
    // Conditional integration: hold I while saturated in the direction the error pushes.
    const bool winding_up = (unlimited > upper_ && error > 0) || (unlimited < lower_ && error < 0);
    if (!winding_up) integral_ = clamp(integral_ + params_.ki * dt * error);  // I += Ki dt e
    return output;
  }

  Scalar integral() const { return integral_; }
  /// The last output was at a limit.
  bool saturated() const { return saturated_; }
  const PiParams<Scalar>& params() const { return params_; }

 private:
  Scalar clamp(Scalar x) const { return x > upper_ ? upper_ : (x < lower_ ? lower_ : x); }

  PiParams<Scalar> params_{};
  Scalar lower_ = Scalar(-1), upper_ = Scalar(1);
  Scalar integral_{};
  bool saturated_ = false;
};

}  // namespace enmpc
