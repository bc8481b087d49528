#pragma once
// results.mat for MATLAB users (`enmpc run --format mat`): MAT-file version 5 (MATLAB, Octave,
// scipy.io.loadmat) written with matio, holding
//   trace    a struct of column vectors: the columns of trace.csv and `transitions`;
//   summary  a struct with the keys of summary.json (objects nest, lists of numbers become
//            row vectors, lists of equal-length lists matrices, strings char arrays).
// A version-5 file cannot be appended to, so the trace is kept in memory until the run ends
// (15 doubles per kept step; --trace-every thins it).

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "trace_sink.hpp"

namespace enmpc::sim {

class MatTraceSink final : public TraceSink {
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

  explicit MatTraceSink(long every = 1) : every_(every) {}
  void row(const TraceRow& row) override;
  const std::vector<double>& column(std::size_t i) const { return columns_[i]; }

 private:
  long every_;
  long index_ = 0;
  std::array<std::vector<double>, kColumns.size()> columns_;
};

// Writes `trace` and `summary` to `path` through a temporary sibling and a rename. Returns an
// error message, or empty on success.
std::string write_mat(const std::filesystem::path& path, const MatTraceSink& trace,
                      const nlohmann::json& summary);

}  // namespace enmpc::sim
