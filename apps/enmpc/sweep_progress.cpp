#include "sweep_progress.hpp"

#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>

namespace enmpc::app {
namespace {

std::string clock_text(double seconds) {
  if (!(seconds >= 0) || seconds > 1e7) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

}  // namespace

ProgressLine::ProgressLine(std::string what, bool quiet, std::chrono::milliseconds first_line_after)
    : what_(std::move(what)),
      quiet_(quiet),
      tty_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_),
      first_line_after_(first_line_after) {}

void ProgressLine::update(double done, double total, double rate_done, const std::string& unit,
                          const std::string& extra, bool final) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  // Not a terminal: a line every 5 s (the first after first_line_after_), and the last one.
  const std::chrono::milliseconds wait = shown_ ? std::chrono::seconds(5) : first_line_after_;
  if (!tty_ && !final && now - last_ < wait) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? rate_done / elapsed : 0;
  const std::string line =
      fmt::format("{}: {:g}/{:g} {} ({:.1f} %){}, {:.3g} {}/s, {} {}", what_, done, total, unit,
                  total > 0 ? 100.0 * done / total : 100.0, extra.empty() ? "" : ", " + extra, rate,
                  unit, final ? "took" : "ETA",
                  clock_text(final      ? elapsed
                             : rate > 0 ? (total - done) / rate
                                        : -1));
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), final ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
  shown_ = true;
}

}  // namespace enmpc::app
