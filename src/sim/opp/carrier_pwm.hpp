#pragma once
// Naturally sampled carrier-based PWM of one leg: the pole is +1 (in units of Vdc/2) where the
// reference is above a triangular carrier of amplitude 1, else -1. The carrier has N periods
// per fundamental period, crosses zero at θ = 0 (rising for polarity +1, falling for -1) and so
// has its extremes at θ = (2j + 1)π/(2N): for odd N the pattern of a quarter-wave symmetric
// reference is quarter-wave symmetric too.

#include <vector>

namespace enmpc::sim::opp {

enum class CarrierReference {
  kSine,         // m sin θ (sinusoidal PWM)
  kSpaceVector,  // m sin θ plus the min-max zero sequence: carrier-based SVPWM
};

// The reference of the leg whose fundamental lags phase a by `shift` [rad], at θ [rad].
double carrier_reference(CarrierReference kind, double m, double shift, double theta);
// The carrier at θ: a triangle of `carrier_ratio` periods per 2π.
double carrier_value(double carrier_ratio, int polarity, double theta);
// The angles in (theta_begin, theta_end) where the reference crosses the carrier, ascending,
// each to 1e-15 rad (bisection on every monotone piece, each split in 8 to catch two roots).
std::vector<double> carrier_crossings(CarrierReference kind, double m, double shift,
                                      double carrier_ratio, int polarity, double theta_begin,
                                      double theta_end);

}  // namespace enmpc::sim::opp
