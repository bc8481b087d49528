#include "trace_writers.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace enmpc::sim {

TraceCsvWriter::TraceCsvWriter(long every, bool neutral_point)
    : every_(std::max(1L, every)), neutral_point_(neutral_point) {
  fmt::format_to(std::back_inserter(out_.buffer()), "{}{}\n", kTraceHeader,
                 neutral_point_ ? ",v_np" : "");
}

TraceCsvWriter::TraceCsvWriter(const std::filesystem::path& path, long every, bool neutral_point)
    : out_(path), every_(std::max(1L, every)), neutral_point_(neutral_point) {
  fmt::format_to(std::back_inserter(out_.buffer()), "{}{}\n", kTraceHeader,
                 neutral_point_ ? ",v_np" : "");
}

void TraceCsvWriter::row(const TraceRow& r) {
  if (index_++ % every_ != 0) return;
  fmt::format_to(std::back_inserter(out_.buffer()),
                 "{:.7f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:"
                 ".6g},{:.9g},{:.9g}",
                 r.t, r.w, r.x.v, r.x.i_alpha, r.x.i_beta, r.x.lambda_alpha, r.x.lambda_beta,
                 r.lambda_est.alpha, r.lambda_est.beta, r.u[0], r.u[1], r.u[2], r.F_e, r.F_L);
  if (neutral_point_) fmt::format_to(std::back_inserter(out_.buffer()), ",{:.9g}", r.v_np);
  out_.buffer().push_back('\n');
  out_.maybe_flush();
}

SwitchingCsvWriter::SwitchingCsvWriter(double window) : window_(window) {
  fmt::format_to(std::back_inserter(out_.buffer()), "t,transitions_per_s\n");
}

SwitchingCsvWriter::SwitchingCsvWriter(const std::filesystem::path& path, double window)
    : out_(path), window_(window) {
  fmt::format_to(std::back_inserter(out_.buffer()), "t,transitions_per_s\n");
}

void SwitchingCsvWriter::emit() {
  fmt::format_to(std::back_inserter(out_.buffer()), "{:.7f},{:.9g}\n", window_t_,
                 static_cast<double>(count_) / (static_cast<double>(in_window_) * period_));
  in_window_ = 0;
  count_ = 0;
  out_.maybe_flush();
}

void SwitchingCsvWriter::row(const TraceRow& r) {
  if (rows_ == 0) first_t_ = r.t;
  if (rows_ == 1) {
    // The period is the step between the first two rows; a window is `window` of them.
    period_ = r.t - first_t_;
    per_window_ =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(window_ / period_)));
  }
  ++rows_;
  if (per_window_ && in_window_ == per_window_) emit();
  if (in_window_ == 0) window_t_ = r.t;
  ++in_window_;
  count_ += r.transitions;
}

void SwitchingCsvWriter::close() {
  if (closed_) return;
  closed_ = true;
  // A run of fewer than two rows has no period: the header alone.
  if (rows_ >= 2 && in_window_ > 0) emit();
  out_.close();
}

std::string trace_csv(const std::vector<TraceRow>& rows, long every) {
  TraceCsvWriter writer(every);
  for (const TraceRow& r : rows) writer.row(r);
  return writer.text();
}

std::string switching_csv(const std::vector<TraceRow>& rows, double window) {
  SwitchingCsvWriter writer(window);
  for (const TraceRow& r : rows) writer.row(r);
  return writer.text();
}

}  // namespace enmpc::sim
