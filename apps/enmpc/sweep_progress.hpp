#pragma once
// Progress of a long job on stderr: on a terminal one live line rewritten in place, otherwise
// a plain line every few seconds (logs of batch jobs stay short), nothing with --quiet.

#include <chrono>
#include <string>

namespace enmpc::app {

class ProgressLine {
 public:
  // Not on a terminal, the first line comes `first_line_after` after the start.
  ProgressLine(std::string what, bool quiet,
               std::chrono::milliseconds first_line_after = std::chrono::seconds(5));
  // `done` of `total` units (`unit`), `extra` appended (e.g. "2 failed"); `rate_done` units
  // done by this process, for the rate and ETA.
  void update(double done, double total, double rate_done, const std::string& unit,
              const std::string& extra, bool final);

 private:
  std::string what_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
  std::chrono::milliseconds first_line_after_;
  bool shown_ = false;
};

}  // namespace enmpc::app
