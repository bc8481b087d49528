#include "drive_quality.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "error_quadrature.hpp"
#include "opp/opp_bound.hpp"
#include "plugin_registry.hpp"

namespace enmpc::sim {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr double kTimeTolerance = 1e-9;  // [s] against the rounding of k Tc and of sub-steps

// "" if the profile holds one value over (from, until), else the first time it changes.
template <class Profile>
std::string changes_inside(const Profile& profile, const std::vector<Breakpoint>& points,
                           double from, double until, const char* what) {
  const double at_start = profile(from);
  for (const Breakpoint& b : points)
    if (b.t > from && b.t < until && (b.value != at_start || profile(b.t) != at_start))
      return fmt::format("{} changes inside the steady window (at {} s, window {}-{} s)", what, b.t,
                         from, until);
  if (profile(until) != at_start)
    return fmt::format("{} changes inside the steady window ({}-{} s)", what, from, until);
  return {};
}

// The steady window's metrics, in summary order: the signal ones, then the losses (the
// ledger's), which can be null on their own.
constexpr std::pair<double DriveQuality::*, const char*> kSignal[] = {
    {&DriveQuality::electrical_periods, "electrical_periods"},
    {&DriveQuality::fundamental_frequency, "fundamental_frequency"},
    {&DriveQuality::modulation_index, "modulation_index"},
    {&DriveQuality::steady_switching_hz, "steady_switching_hz"},
    {&DriveQuality::pulse_number, "pulse_number"},
    {&DriveQuality::fundamental_current, "fundamental_current"},
    {&DriveQuality::phase_current_rms, "phase_current_rms"},
    {&DriveQuality::harmonic_current, "harmonic_current"},
    {&DriveQuality::current_thd, "current_thd"},
    {&DriveQuality::current_tdd, "current_tdd"},
    {&DriveQuality::harmonic_current_opp, "harmonic_current_opp"},
    {&DriveQuality::harmonic_current_vs_opp, "harmonic_current_vs_opp"},
};
constexpr std::pair<double DriveQuality::*, const char*> kLosses[] = {
    {&DriveQuality::stator_copper_loss, "stator_copper_loss"},
    {&DriveQuality::stator_copper_fundamental, "stator_copper_fundamental"},
    {&DriveQuality::stator_copper_harmonic, "stator_copper_harmonic"},
    {&DriveQuality::secondary_copper_loss, "secondary_copper_loss"},
    {&DriveQuality::secondary_copper_fundamental, "secondary_copper_fundamental"},
    {&DriveQuality::secondary_copper_harmonic, "secondary_copper_harmonic"},
    {&DriveQuality::harmonic_copper_loss, "harmonic_copper_loss"},
    {&DriveQuality::inverter_loss, "inverter_loss"},
    {&DriveQuality::total_loss, "total_loss"},
    {&DriveQuality::mechanical_output_power, "mechanical_output_power"},
    {&DriveQuality::efficiency, "efficiency"},
};

}  // namespace

DriveQualitySetup drive_quality_setup(const Scenario& s) {
  DriveQualitySetup setup;
  const SteadyWindow w = steady_window(s);
  setup.steady_from = w.from;
  setup.steady_until = w.until;
  const MachineEntry* machine = find_machine(s.machine.type);
  setup.rated_current = machine ? machine->rated_current(s) : kNoValue;
  setup.harmonic_inductance = machine ? machine->harmonic_inductance(s) : kNoValue;
  setup.vdc = s.vdc;
  setup.settle_band = s.settle_band;
  if (!(w.from < w.until)) {
    setup.window_reason =
        w.from_given ? fmt::format(
                           "the steady window is empty: analysis.steady_from = {} s is not "
                           "before its end {} s",
                           w.from, w.until)
                     : fmt::format(
                           "no steady window: the last reference change or load step plus "
                           "{} s is {} s, not before the run's end {} s (set analysis.steady_from)",
                           kSteadyMargin, w.from, w.until);
  } else if (std::string e = changes_inside(s.reference, s.reference.points(), w.from, w.until,
                                            "the reference");
             !e.empty()) {
    setup.window_reason = e;
  } else if (std::string e2 = changes_inside(s.load, s.load.steps(), w.from, w.until, "the load");
             !e2.empty()) {
    setup.window_reason = e2;
  }
  return setup;
}

DriveQualityAccumulator::DriveQualityAccumulator(DriveQualitySetup setup)
    : setup_(std::move(setup)) {}

void DriveQualityAccumulator::point(const PlantPoint& p) {
  // Whole run: the lowest speed and the position, by the segment's quadrature at its end and
  // the trapezoid between (its points are where the excursion is looked at).
  if (!any_point_) {
    any_point_ = true;
    min_speed_ = p.speed;
  }
  min_speed_ = std::min(min_speed_, p.speed);
  const double w = quadrature_weight(p.j, p.n) * p.dt;  // [s]
  if (p.j == 0) {
    segment_start_position_ = segment_position_ = position_;
    segment_speed_integral_ = 0;
    segment_ = {};
  } else {
    segment_position_ += 0.5 * p.dt * (previous_speed_ + p.speed);
  }
  previous_speed_ = p.speed;
  segment_speed_integral_ += w * p.speed;
  position_ = p.j == p.n ? segment_start_position_ + segment_speed_integral_ : segment_position_;
  max_reverse_ = std::max(max_reverse_, -position_);
  last_t_ = p.t;

  if (ended_) return;
  if (started_) {
    // The point in the flux frame: d along the flux (cos = lambda_alpha/|lambda|).
    const double flux = std::sqrt(p.flux.alpha * p.flux.alpha + p.flux.beta * p.flux.beta);
    const double c = flux > 0 ? p.flux.alpha / flux : 1.0, s = flux > 0 ? p.flux.beta / flux : 0.0;
    const AlphaBeta<double>& i = p.primary_current;
    const AlphaBeta<double>& i2 = p.secondary_current;
    const AlphaBeta<double>& v = p.voltage;
    double* sum = segment_.v;
    sum[kTime] += w;
    sum[kCurrentD] += w * (c * i.alpha + s * i.beta);
    sum[kCurrentQ] += w * (c * i.beta - s * i.alpha);
    sum[kCurrentSq] += w * (i.alpha * i.alpha + i.beta * i.beta);
    sum[kSecondaryD] += w * (c * i2.alpha + s * i2.beta);
    sum[kSecondaryQ] += w * (c * i2.beta - s * i2.alpha);
    sum[kSecondarySq] += w * (i2.alpha * i2.alpha + i2.beta * i2.beta);
    sum[kVoltageD] += w * (c * v.alpha + s * v.beta);
    sum[kVoltageQ] += w * (c * v.beta - s * v.alpha);
    sum[kSpeedError] += w * (p.speed - p.reference);
  }
  if (p.j == p.n) segment_end(p);
}

void DriveQualityAccumulator::segment_end(const PlantPoint& p) {
  if (!started_) {
    if (p.t < setup_.steady_from - kTimeTolerance) return;
    started_ = true;
    origin_t_ = p.t;
    last_end_ = {p.t, 0.0, {}};
    flux_x_ = p.flux.alpha;
    flux_y_ = p.flux.beta;
    return;
  }
  for (std::size_t k = 0; k < kIntegrals; ++k) total_.v[k] += segment_.v[k];
  // Unwrapped: the flux turns by less than pi within one segment.
  const double turned = std::atan2(flux_x_ * p.flux.beta - flux_y_ * p.flux.alpha,
                                   flux_x_ * p.flux.alpha + flux_y_ * p.flux.beta);
  flux_x_ = p.flux.alpha;
  flux_y_ = p.flux.beta;
  const Mark end{p.t, last_end_.angle + turned, total_};
  const double before = std::floor(last_end_.angle / kTwoPi),
               after = std::floor(end.angle / kTwoPi);
  if (before != after) {
    const long k = static_cast<long>(end.angle > last_end_.angle ? after : before);
    const double a =
        (static_cast<double>(k) * kTwoPi - last_end_.angle) / (end.angle - last_end_.angle);
    Mark crossing{last_end_.t + a * (end.t - last_end_.t), static_cast<double>(k) * kTwoPi, {}};
    for (std::size_t j = 0; j < kIntegrals; ++j)
      crossing.sums.v[j] = last_end_.sums.v[j] + a * (end.sums.v[j] - last_end_.sums.v[j]);
    if (k != 0 && crossing.t <= setup_.steady_until + kTimeTolerance) {
      last_crossing_ = crossing;
      revolutions_ = k;
    }
  }
  if (p.t >= setup_.steady_until - kTimeTolerance) ended_ = true;
  last_end_ = end;
}

void DriveQualityAccumulator::period(double t, double period, int transitions,
                                     const EnergyLedger& energy) {
  if (t < setup_.steady_from - kTimeTolerance || t + period > setup_.steady_until + kTimeTolerance)
    return;
  window_periods_ += period;
  window_transitions_ += transitions;
  window_energy_ += energy;
}

DriveQuality DriveQualityAccumulator::finish() const {
  DriveQuality q;
  q.null_reasons.reserve(32);  // one allocation for every reason the figures can have
  q.steady_from = setup_.steady_from;
  q.steady_until = setup_.steady_until;
  q.rated_current = setup_.rated_current;
  auto shared = [](std::string why) { return std::make_shared<const std::string>(std::move(why)); };
  auto null = [&](double DriveQuality::*field, const char* key,
                  const std::shared_ptr<const std::string>& why) {
    q.*field = kNoValue;
    q.null_reasons.push_back({key, why});
  };
  if (any_point_) {
    q.min_speed = min_speed_;
    q.max_reverse_excursion = max_reverse_;
  } else {
    const auto none = shared("the run produced no plant state");
    null(&DriveQuality::min_speed, "min_speed", none);
    null(&DriveQuality::max_reverse_excursion, "max_reverse_excursion", none);
  }

  // One reason for every steady-state figure.
  std::string why = setup_.window_reason;
  const double T = last_crossing_.t - origin_t_;  // whole periods [s]
  const Sums& S = last_crossing_.sums;
  if (why.empty() && (!started_ || last_t_ < setup_.steady_until - kTimeTolerance))
    why = fmt::format("the run stopped at {} s, before the steady window {}-{} s ended", last_t_,
                      setup_.steady_from, setup_.steady_until);
  if (why.empty() && revolutions_ == 0)
    why = fmt::format(
        "the steady window holds less than one electrical period (the flux turned {:.3g} rad "
        "in it)",
        std::fabs(last_end_.angle));
  if (why.empty() && !(T > 0)) why = "the steady window's whole periods take no time";
  if (why.empty()) {
    const double mean_error = S.v[kSpeedError] / T;
    if (!(std::fabs(mean_error) <= setup_.settle_band))
      why = fmt::format(
          "not steady: the speed error's mean over the steady window, {:.4g}, leaves the "
          "settling band +-{}",
          mean_error, setup_.settle_band);
  }
  if (!why.empty()) {
    const auto reason = shared(why);
    for (const auto& [field, key] : kSignal) null(field, key, reason);
    for (const auto& [field, key] : kLosses) null(field, key, reason);
    return q;
  }

  q.electrical_periods = static_cast<double>(std::labs(revolutions_));
  q.fundamental_frequency = q.electrical_periods / T;
  const double sqrt2 = std::numbers::sqrt2;
  // Phasors of the fundamentals (amplitudes, amplitude-invariant) and mean squares [A^2].
  const double i1 = std::hypot(S.v[kCurrentD], S.v[kCurrentQ]) / T;
  const double i_sq = S.v[kCurrentSq] / T;
  const double i2_1 = std::hypot(S.v[kSecondaryD], S.v[kSecondaryQ]) / T;
  const double i2_sq = S.v[kSecondarySq] / T;
  const double v1 = std::hypot(S.v[kVoltageD], S.v[kVoltageQ]) / T;
  // The physical link is 3/2 eq (9)'s Vdc (docs/model.md): six-step gives m = 4/pi.
  q.modulation_index = v1 / (0.75 * setup_.vdc);
  q.fundamental_current = i1 / sqrt2;
  q.phase_current_rms = std::sqrt(i_sq / 2);
  q.harmonic_current = std::sqrt(std::max(0.0, i_sq - i1 * i1) / 2);
  if (q.fundamental_current > 0) {
    q.current_thd = 100 * q.harmonic_current / q.fundamental_current;
  } else {
    null(&DriveQuality::current_thd, "current_thd", shared("no fundamental current"));
  }
  if (setup_.rated_current > 0) {
    q.current_tdd = 100 * q.harmonic_current / setup_.rated_current;
  } else {
    null(&DriveQuality::current_tdd, "current_tdd", shared("the machine has no rated current"));
  }
  if (window_periods_ > 0) {
    // One on-off cycle of a device per two transitions of its leg (docs/metrics.md).
    q.steady_switching_hz = static_cast<double>(window_transitions_) / 3.0 / 2.0 / window_periods_;
    q.pulse_number = q.steady_switching_hz / q.fundamental_frequency;
  } else {
    const auto none = shared("no control period lies inside the steady window");
    null(&DriveQuality::steady_switching_hz, "steady_switching_hz", none);
    null(&DriveQuality::pulse_number, "pulse_number", none);
  }
  // The physical floor at this run's m, f1 and N through the machine's leakage (docs/opp.md):
  // harmonic_current_opp is the optimal pulse pattern's harmonic current, the ratio how far
  // above it the run is. The link the patterns switch is the physical one, 3/2 Vdc.
  {
    const double omega1 = 2 * std::numbers::pi * q.fundamental_frequency;
    const double bound = opp::opp_harmonic_current(
        q.modulation_index, q.pulse_number, 1.5 * setup_.vdc, omega1, setup_.harmonic_inductance);
    if (std::isfinite(bound) && bound > 0) {
      q.harmonic_current_opp = bound;
      q.harmonic_current_vs_opp = q.harmonic_current / bound;
    } else {
      std::string domain = opp::flux_bound_domain_error(false, q.modulation_index, q.pulse_number);
      const auto none = shared(
          domain.empty() ? std::string("the machine has no leakage inductance for the OPP floor")
                         : "no optimal-pulse-pattern floor here: " + domain);
      null(&DriveQuality::harmonic_current_opp, "harmonic_current_opp", none);
      null(&DriveQuality::harmonic_current_vs_opp, "harmonic_current_vs_opp", none);
    }
  }

  // Losses: the ledger's means over the window's control periods, the copper split by the
  // share of the harmonic current in the mean square current of the whole periods.
  const EnergyLedger& e = window_energy_;
  if (!(window_periods_ > 0)) {
    const auto none = shared("no control period lies inside the steady window");
    for (const auto& [field, key] : kLosses) null(field, key, none);
    return q;
  }
  if (e.dc_input == 0 && e.stator_copper == 0 && e.mechanical_output == 0) {
    const auto none =
        shared("the run's models report no energy flows (the energy ledger is empty)");
    for (const auto& [field, key] : kLosses) null(field, key, none);
    return q;
  }
  const double Tw = window_periods_;
  q.stator_copper_loss = e.stator_copper / Tw;
  const double stator_harmonic_share = i_sq > 0 ? std::max(0.0, i_sq - i1 * i1) / i_sq : 0.0;
  q.stator_copper_harmonic = q.stator_copper_loss * stator_harmonic_share;
  q.stator_copper_fundamental = q.stator_copper_loss - q.stator_copper_harmonic;
  q.secondary_copper_loss = e.secondary_copper / Tw;
  if (i2_sq > 0) {
    q.secondary_copper_harmonic =
        q.secondary_copper_loss * std::max(0.0, i2_sq - i2_1 * i2_1) / i2_sq;
    q.secondary_copper_fundamental = q.secondary_copper_loss - q.secondary_copper_harmonic;
    q.harmonic_copper_loss = q.stator_copper_harmonic + q.secondary_copper_harmonic;
  } else {
    const auto none = shared("the machine reports no secondary current");
    null(&DriveQuality::secondary_copper_fundamental, "secondary_copper_fundamental", none);
    null(&DriveQuality::secondary_copper_harmonic, "secondary_copper_harmonic", none);
    if (q.secondary_copper_loss == 0) {
      q.harmonic_copper_loss = q.stator_copper_harmonic;  // no secondary, no secondary loss
    } else {
      null(&DriveQuality::harmonic_copper_loss, "harmonic_copper_loss",
           shared("secondary copper loss without a secondary current to split it by"));
    }
  }
  q.inverter_loss = e.inverter_loss() / Tw;
  q.total_loss = (e.machine_loss() + e.inverter_loss()) / Tw;
  q.mechanical_output_power = (e.mechanical_output - e.friction) / Tw;
  if (q.mechanical_output_power > 0) {
    q.efficiency = 100 * q.mechanical_output_power / (q.mechanical_output_power + q.total_loss);
  } else {
    null(&DriveQuality::efficiency, "efficiency",
         shared("no mechanical output power (the load takes none: braking or standstill)"));
  }
  return q;
}

}  // namespace enmpc::sim
