#pragma once
// The harmonic floor for the rest of the library (docs/opp.md, "Lookup"): the harmonic flux
// distortion σ of the optimal pulse pattern and of ideal SVPWM at a modulation index m and a
// pulse number N = f_sw / f1, and the harmonic current they drive through a machine's leakage.
// Outside its domain a lookup returns NaN and flux_bound_domain_error() says why.

#include <string>

namespace enmpc::sim::opp {

// σ_OPP(m, N): the committed table (opp_table.hpp), never above ideal SVPWM at the same N (a
// floor: where the multi-start found nothing better SVPWM is the best pattern known), taken as a floor over d (a pattern allowed
// more switchings may repeat one with fewer), linear in m between its grid points and a power
// law in N between neighbouring pulse numbers 2d + 1 (log σ linear in log N), σ ∝ 1/N above the
// table's largest pulse number. Domain: the table's first m ≤ m ≤ 4/π, N ≥ 3.
double opp_harmonic_flux(double m, double pulse_number);

// σ of ideal SVPWM (svpwm_flux.hpp) at carrier ratio N, a power law in N between integers.
// Domain: 0 < m ≤ 2/√3, N ≥ 1.
double svpwm_harmonic_flux(double m, double pulse_number);

// "" inside the domain of the lookup (`svpwm` false: the OPP's), else one line saying why.
std::string flux_bound_domain_error(bool svpwm, double m, double pulse_number);

// The harmonic phase current (rms) [A] of a pattern of distortion σ on a dc link `vdc` [V] at
// fundamental angular frequency omega1 [rad/s] through the leakage inductance [H]:
//   I_h = (Vdc/2) · (4/π) σ / (√2 ω1 L_σ),
// since harmonic n of the line-to-neutral voltage, (Vdc/2) b_n, drives (Vdc/2) b_n / (n ω1 L_σ)
// in amplitude, and Σ (b_n/n)² = (4σ/π)².
double harmonic_current_rms(double flux_distortion, double vdc, double omega1,
                            double leakage_inductance);

// The two bounds as currents: opp_harmonic_flux or svpwm_harmonic_flux into
// harmonic_current_rms (NaN outside the domain).
double opp_harmonic_current(double m, double pulse_number, double vdc, double omega1,
                            double leakage_inductance);
double svpwm_harmonic_current(double m, double pulse_number, double vdc, double omega1,
                              double leakage_inductance);

}  // namespace enmpc::sim::opp
