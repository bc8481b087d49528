#pragma once
// trace.csv and switching.csv, written row by row as the run produces them (TraceSinks).

#include <filesystem>
#include <string>
#include <vector>

#include "csv_stream.hpp"
#include "trace_sink.hpp"

namespace enmpc::sim {

// The header of trace.csv, in column order.
inline constexpr const char* kTraceHeader =
    "t,w,v,i_alpha,i_beta,lambda_alpha,lambda_beta,lambda_alpha_est,lambda_beta_est,u1,u2,u3,F_e,F_"
    "L";

// trace.csv: the header, then every `every`-th control step (k = 0, every, 2 every, ...); with
// `neutral_point` (a converter that has one) a last column v_np [V].
class TraceCsvWriter : public TraceSink {
 public:
  explicit TraceCsvWriter(long every = 1, bool neutral_point = false);  // into memory
  TraceCsvWriter(const std::filesystem::path& path, long every = 1,
                 bool neutral_point = false);  // into a file
  void row(const TraceRow& row) override;
  void close() { out_.close(); }
  std::string text() const { return out_.text(); }
  FileDigest digest() const { return out_.digest(); }

 private:
  CsvStream out_;
  long every_;
  bool neutral_point_;
  long index_ = 0;
};

// switching.csv: leg transitions per second in consecutive windows of `window` [s],
// "t,transitions_per_s", the window's first time and its rate. Needs close() for the last,
// possibly shorter, window.
class SwitchingCsvWriter : public TraceSink {
 public:
  explicit SwitchingCsvWriter(double window);
  SwitchingCsvWriter(const std::filesystem::path& path, double window);
  void row(const TraceRow& row) override;
  void close();
  FileDigest digest() const { return out_.digest(); }
  std::string text() {
    close();
    return out_.text();
  }

 private:
  void emit();
  CsvStream out_;
  double window_;
  long rows_ = 0;
  double first_t_ = 0, period_ = 0;
  std::size_t per_window_ = 0;  // known from the second row on
  double window_t_ = 0;         // first time of the open window [s]
  std::size_t in_window_ = 0;
  long count_ = 0;  // transitions in the open window
  bool closed_ = false;
};

// The same into a string, from rows kept in memory (tests, short runs).
std::string trace_csv(const std::vector<TraceRow>& rows, long every = 1);
std::string switching_csv(const std::vector<TraceRow>& rows, double window);

}  // namespace enmpc::sim
