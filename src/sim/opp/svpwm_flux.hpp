#pragma once
// The harmonic flux of ideal carrier-based SVPWM (docs/opp.md): the three legs naturally
// sampled against one triangular carrier of N periods per fundamental period (synchronous,
// integer N, device switching frequency N·f1), the min-max zero sequence added to the sine
// references (the SVPWM of the six sectors). The line-to-neutral voltage of a star-connected
// load, v_a = u_a - (u_a + u_b + u_c)/3, is piecewise constant between the crossings, its flux
// piecewise linear: its mean square is integrated exactly, with no time step and no truncated
// series.

namespace enmpc::sim::opp {

// σ = harmonic flux rms / six-step fundamental flux rms (the normalisation of
// flux_distortion()), for 0 < m ≤ 2/√3 (the linear range) and carrier ratio N ≥ 1. The
// harmonic flux is all of the flux but its mean and its fundamental; a DC part of the voltage
// (possible for even N) is left out, being no harmonic.
double svpwm_flux_distortion(double m, int carrier_ratio);

// The end of SVPWM's linear range, 2/√3, in units of Vdc/2.
constexpr double kSvpwmLinearLimit = 1.1547005383792515;

}  // namespace enmpc::sim::opp
