#pragma once
// ripple_rms, load_dip and load_recovery_time (docs/metrics.md), accumulated row by row in
// memory bounded by the recovery window (kRecoveryWindow / Tc rows), whatever the duration;
// and the continuous-time ripple_rms and load_dip over the same windows, from each period's
// integral of the speed error between the instants (error_quadrature.hpp).

#include <limits>
#include <vector>

#include "error_quadrature.hpp"
#include "scenario.hpp"

namespace enmpc::sim {

// A time that never came (never settled, never recovered): NaN, so that it can enter no mean,
// front or percentile as a number. summary.json writes null, comparison.md "–", CSV an empty
// cell; a sweep stores NULL (docs/metrics.md).
inline constexpr double kNever = std::numeric_limits<double>::quiet_NaN();

struct DisturbanceFigures {
  double ripple_rms = 0;          // [m/s]; 0 if no row is left outside the exclusions
  double load_dip = 0;            // [m/s]; 0 without a load step
  double load_recovery_time = 0;  // [s]; 0 without a load step, kNever if not recovered in time
  // Continuous time: NaN (summary.json null) when no period falls in the window, the load
  // step's included (none without a step).
  double ripple_rms_continuous = std::numeric_limits<double>::quiet_NaN();  // [m/s]
  double load_dip_continuous = std::numeric_limits<double>::quiet_NaN();    // [m/s]
};

class DisturbanceAccumulator {
 public:
  static constexpr double kExclusion = 0.05;       // [s] after each reference corner, load step
  static constexpr double kRecoveryWindow = 0.25;  // [s] after the load step
  static constexpr double kBandFloor = 0.003;      // [m/s]

  explicit DisturbanceAccumulator(const Scenario& scenario);
  // One row: its time, speed error v - w at it, the trailing windowed mean of that error and
  // the error over the period [t, t + Tc) that starts there.
  void add(double t, double error, double windowed_error, const PeriodIntegrals& period);
  DisturbanceFigures finish() const;

 private:
  // The scenario's reference breakpoints and load steps (not copied: the accumulator lives
  // within simulate(scenario)); rows come in time order, so one index into each suffices.
  const Scenario& scenario_;
  double evaluation_start_;
  std::size_t next_point_ = 0, next_step_ = 0;
  double excluded_until_ = -1;  // [s]
  bool has_load_step_ = false;
  double load_time_ = 0;
  double sum_sq_ = 0;
  long count_ = 0;
  double dip_ = 0;
  double period_ = 0;             // Tc [s]
  double sum_sq_continuous_ = 0;  // integral of (v - w)^2 over the ripple windows [(m/s)^2 s]
  double dip_continuous_ = 0;
  long periods_after_step_ = 0;
  std::vector<double> t_, mean_;  // windowed error over the recovery window
};

}  // namespace enmpc::sim
