#pragma once
// The trace held in memory as columns: the columns of trace.csv and `transitions`, one vector
// of doubles each. For the writers that hand whole columns on (results.mat, the Python
// module's NumPy arrays); trace.csv streams its rows instead.

#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "trace_sink.hpp"

namespace enmpc::sim {

class ColumnTraceSink final : public TraceSink {
 public:
  static constexpr std::array<const char*, 15> kColumns = {"t",
                                                           "w",
                                                           "v",
                                                           "i_alpha",
                                                           "i_beta",
                                                           "lambda_alpha",
                                                           "lambda_beta",
                                                           "lambda_alpha_est",
                                                           "lambda_beta_est",
                                                           "u1",
                                                           "u2",
                                                           "u3",
                                                           "F_e",
                                                           "F_L",
                                                           "transitions"};

  // Keeps every `every`-th row (--trace-every); with `neutral_point` (a converter that has
  // one) a last column v_np [V].
  explicit ColumnTraceSink(long every = 1, bool neutral_point = false)
      : every_(every), neutral_point_(neutral_point) {}

  // The names of the columns kept: kColumns, then v_np with a neutral point.
  std::vector<const char*> names() const {
    std::vector<const char*> all(kColumns.begin(), kColumns.end());
    if (neutral_point_) all.push_back("v_np");
    return all;
  }

  void row(const TraceRow& r) override {
    if (index_++ % every_ != 0) return;
    const double values[kColumns.size()] = {r.t,
                                            r.w,
                                            r.x.v,
                                            r.x.i_alpha,
                                            r.x.i_beta,
                                            r.x.lambda_alpha,
                                            r.x.lambda_beta,
                                            r.lambda_est.alpha,
                                            r.lambda_est.beta,
                                            r.u[0],
                                            r.u[1],
                                            r.u[2],
                                            r.F_e,
                                            r.F_L,
                                            static_cast<double>(r.transitions)};
    for (std::size_t i = 0; i < kColumns.size(); ++i) columns_[i].push_back(values[i]);
    if (neutral_point_) columns_[kColumns.size()].push_back(r.v_np);
  }

  const std::vector<double>& column(std::size_t i) const { return columns_[i]; }
  // Moves column i out (the sink keeps an empty one).
  std::vector<double> take(std::size_t i) { return std::exchange(columns_[i], {}); }

 private:
  long every_;
  bool neutral_point_;
  long index_ = 0;
  std::array<std::vector<double>, kColumns.size() + 1> columns_;
};

}  // namespace enmpc::sim
