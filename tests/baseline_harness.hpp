// A tiny closed loop for the baseline controllers (DTC, FOC): the paper's experiment of
// Section V -- speed reference ramped 0 -> w_final in 0.2 s then held, load 350 N stepped to
// 500 N at 0.5 s -- on sim::Plant, each switching segment applied for its own duration.
// Figures follow docs/metrics.md: rms and max speed error after the ramp, settling time with a
// 5 ms mean of the speed error inside +-band, leg transitions (Table 1 counting) per second.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "enmpc/inverter/switching_pattern.hpp"
#include "sim/plant.hpp"

namespace enmpc::test {

struct Experiment {
  double final_speed = 2.0;     // [m/s]
  double ramp_time = 0.2;       // [s]
  double duration = 1.0;        // [s]
  double load_before = 350;     // [N]
  double load_after = 500;      // [N]
  double load_step_at = 0.5;    // [s]
  double settle_band = 0.003;   // [m/s]
  double settle_window = 5e-3;  // [s]
  int substeps = 1;             // RK4 sub-steps per applied segment
  LimParameters<double> plant{};

  double reference(double t) const { return final_speed * std::min(t / ramp_time, 1.0); }
  double load(double t) const { return t < load_step_at ? load_before : load_after; }
};

struct RunFigures {
  double rms_speed_error = 0;    // after the ramp [m/s]
  double max_speed_error = 0;    // after the ramp [m/s]
  double settling_start = -1;    // [s] from 0
  double settling_load = -1;     // [s] from the load step
  double transitions_per_s = 0;  // leg transitions summed over 3 legs, per s
  double max_current = 0;        // [A]
  double max_flux = 0;           // [Wb]
  double final_speed = 0;        // [m/s]
  bool finite = true;
};

// `controller(state, w, t)` returns the SwitchingPattern<double> for the coming period; its
// period() is the control period.
template <typename Controller>
RunFigures run_experiment(const Experiment& e, double vdc, Controller&& controller) {
  sim::Plant plant(e.plant, e.substeps);
  plant.set_state({});
  RunFigures f;
  std::vector<double> times, errors;
  long transitions_total = 0;
  SwitchIndex last_state = kZeroLow;
  double t = 0;
  while (t < e.duration - 1e-12) {
    const LimState<double> x = plant.state();
    const double w = e.reference(t);
    times.push_back(t);
    errors.push_back(x.v - w);
    const SwitchingPattern<double> pattern = controller(x, w, t);
    for (int i = 0; i < pattern.count; ++i) {
      const SwitchSegment<double>& seg = pattern.segments[i];
      transitions_total += transitions(last_state, seg.state);
      last_state = seg.state;
      if (!plant.advance(primary_voltage(kSwitchStates[seg.state], vdc), e.load(t), seg.duration)) {
        f.finite = false;
        return f;
      }
      f.max_current = std::max(f.max_current, plant.peak_current());
      f.max_flux = std::max(f.max_flux, plant.peak_flux());
    }
    t += pattern.period();
  }
  f.final_speed = plant.state().v;
  f.transitions_per_s = static_cast<double>(transitions_total) / t;
  double sum_sq = 0;
  long count = 0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (times[i] < e.ramp_time) continue;
    sum_sq += errors[i] * errors[i];
    f.max_speed_error = std::max(f.max_speed_error, std::abs(errors[i]));
    ++count;
  }
  f.rms_speed_error = count > 0 ? std::sqrt(sum_sq / static_cast<double>(count)) : 0;
  // Windowed mean error and settling time, as src/sim/metrics.cpp.
  const double period = times.size() > 1 ? times[1] - times[0] : 1;
  const std::size_t window = std::max<std::size_t>(1, std::lround(e.settle_window / period));
  std::vector<double> mean(errors.size());
  double sum = 0;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    sum += errors[i];
    if (i >= window) sum -= errors[i - window];
    mean[i] = sum / static_cast<double>(std::min(i + 1, window));
  }
  const auto settling = [&](double from, double until) {
    std::size_t first = times.size(), last_outside = times.size(), end = times.size();
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (times[i] < from) continue;
      if (times[i] >= until) {
        end = i;
        break;
      }
      if (first == times.size()) first = i;
      if (std::abs(mean[i]) > e.settle_band) last_outside = i;
    }
    if (first == times.size()) return -1.0;
    if (last_outside == times.size()) return 0.0;
    if (last_outside + 1 >= end) return -1.0;
    return times[last_outside + 1] - from;
  };
  f.settling_start = settling(0.0, e.load_step_at);
  f.settling_load = settling(e.load_step_at, e.duration);
  return f;
}

}  // namespace enmpc::test
