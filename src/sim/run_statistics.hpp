#pragma once
// The figures of docs/metrics.md accumulated while the run goes, row by row, in memory that
// does not grow with the duration (a ring of one settling window, a timing histogram).
// compute_metrics() turns them into Metrics; the values are the same, to the bit, as those of
// the former pass over the whole stored trace.

#include <cstdint>
#include <vector>

#include "disturbance_metrics.hpp"
#include "duration_histogram.hpp"
#include "scenario.hpp"
#include "trace_sink.hpp"

namespace enmpc::sim {

struct TimingStats {
  double mean_ns = 0, p50_ns = 0, p99_ns = 0, max_ns = 0;
};

struct RunStatistics {
  long steps = 0;           // control steps simulated (rows of the full trace)
  double sum_sq_error = 0;  // sum of (v - w)^2 from the evaluation start [(m/s)^2]
  long error_samples = 0;   // rows summed into sum_sq_error
  // Integral of (v - w)^2 over the periods of those rows, between the instants too [(m/s)^2 s].
  double sum_sq_error_continuous = 0;
  double sum_sq_current = 0;            // integral of |i_s|^2 over the same periods [A^2 s]
  double max_speed_error = 0;           // max |v - w| from the evaluation start [m/s]
  double max_any_error = 0;             // max |v - w| over the whole run [m/s]
  double settling_time_start = kNever;  // [s], see docs/metrics.md
  double settling_time_load = 0;        // [s]
  double max_flux_estimate_error = 0;   // [Wb]
  TimingStats controller_ns;
  DisturbanceFigures disturbance;  // ripple_rms, load_dip, load_recovery_time
};

class StatisticsAccumulator {
 public:
  explicit StatisticsAccumulator(const Scenario& scenario);
  // One control step: its row, the controller's wall time for it [ns] and the speed error over
  // the period the row starts (StepOutcome's error_sq_integral and peak_error).
  void add(const TraceRow& row, std::int64_t controller_ns, const PeriodIntegrals& period);
  RunStatistics finish() const;

 private:
  // Time from `from` until the windowed error stays within the band up to `until`.
  struct Settling {
    double from, until;
    bool any = false;         // a row fell inside [from, until)
    bool outside = false;     // one of them was outside the band
    bool next_known = false;  // a row inside [from, until) followed the last one outside
    double next_t = 0;        // its time [s]
    void add(double t, double windowed_error, double band);
    double result() const;
  };

  double evaluation_start_, band_;
  std::vector<double> window_;  // the last `window` speed errors v - w [m/s]
  double window_sum_ = 0;
  Settling start_, load_;
  bool has_load_step_;
  RunStatistics stats_;
  DurationHistogram timing_;
  DisturbanceAccumulator disturbance_;
};

}  // namespace enmpc::sim
