#pragma once
// Progress of a long `enmpc run` on stderr (simulated seconds done of all runs, ETA): a sink
// that sees every row. Short runs print nothing: the first line comes after a second of wall
// time, so the one-line rule of refusals and the quiet output of quick runs are unchanged.

#include <chrono>
#include <cstdint>

#include "sim/trace_sink.hpp"
#include "sweep_progress.hpp"

namespace enmpc::app {

class RunProgress : public sim::TraceSink {
 public:
  // `total_s`: simulated time of every run of the command [s].
  RunProgress(double total_s, bool quiet) : line_("enmpc run", quiet), total_s_(total_s) {}

  // The runs before the present one have simulated `done_s` [s].
  void start_run(double done_s) { base_s_ = done_s; }

  void row(const sim::TraceRow& row) override {
    if (++rows_ % kRowsPerLook != 0) return;  // a clock read every few thousand steps only
    const auto now = std::chrono::steady_clock::now();
    if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(200))
      return;
    last_ = now;
    const double done = base_s_ + row.t;
    line_.update(done, total_s_, done, "s simulated", "", false);
    shown_ = true;
  }

  // The closing line, only where a progress line was shown.
  void finish() {
    if (shown_) line_.update(total_s_, total_s_, total_s_, "s simulated", "", true);
  }

 private:
  static constexpr std::uint64_t kRowsPerLook = 4096;
  ProgressLine line_;
  double total_s_, base_s_ = 0;
  std::uint64_t rows_ = 0;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
};

}  // namespace enmpc::app
