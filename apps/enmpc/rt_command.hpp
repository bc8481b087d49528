#pragma once
// `enmpc rt`: the controller and the simulated plant in a periodic loop at the sampling rate
// (10 kHz for Ts = 100 us) on absolute deadlines (clock_nanosleep, CLOCK_MONOTONIC); reports
// deadline misses and a latency histogram.

#include <string>

#include <CLI/CLI.hpp>

namespace enmpc::app {

struct RtOptions {
  double duration = 1.0;  // wall time run [s]
  int nu = 1;             // control horizon Nu
  double speed = 2.0;     // final speed reference [m/s] (ramp 0.2 s, as `enmpc run`)
  long node_budget = 0;   // anytime-mode budget; 0 (flag absent) = exact search
  bool fifo = false;      // ask for SCHED_FIFO (needs CAP_SYS_NICE)
  bool json = false;
};

void add_rt_options(CLI::App& command, RtOptions& options);

// Empty if the flags are usable, else one line naming the flag and its allowed range.
std::string check_rt_options(const RtOptions& options);

// 0 if every deadline was met, 1 if any was missed.
int rt_command(const RtOptions& options);

}  // namespace enmpc::app
