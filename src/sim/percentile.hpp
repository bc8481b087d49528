#pragma once
// The one percentile of timings and per-step figures (docs/metrics.md): the q-quantile of n
// values is the ceil(q n)-th smallest ("nearest rank", Hyndman & Fan's type 1), so it is always
// one of the values; q = 1 is the largest, q <= 1/n the smallest. summary.json's controller_ns
// (DurationHistogram), `enmpc rt`, `enmpc bench` and bench/bench_enmpc.cpp all use it.
// (Monte-Carlo sweep summaries keep numpy's interpolated percentile, sweep_pareto.hpp.)

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace enmpc::sim {

// 0-based index of the q-quantile among n >= 1 sorted values: ceil(q n) - 1 within [0, n-1].
// The 1e-9 absorbs the rounding of q n (0.07 x 100 = 7.000000000000001 in double).
inline std::size_t nearest_rank_index(double q, std::size_t n) {
  const double rank = std::ceil(q * static_cast<double>(n) - 1e-9) - 1;
  return std::min(rank > 0 ? static_cast<std::size_t>(rank) : std::size_t{0}, n - 1);
}

// The q-quantile of `values` (any order); NaN for none.
inline double nearest_rank_percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto k = static_cast<std::ptrdiff_t>(nearest_rank_index(q, values.size()));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[static_cast<std::size_t>(k)];
}

}  // namespace enmpc::sim
