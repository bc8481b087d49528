#pragma once
// Wall times of controller steps in bounded memory: exact below 2048 ns, above that 1024
// buckets per octave (each bucket's width < 0.1 % of its values). Quantiles are the bucket's
// lower edge, so at most 0.1 % below the exact order statistic; mean and max are exact
// (docs/metrics.md).

#include <cstdint>
#include <vector>

namespace enmpc::sim {

class DurationHistogram {
 public:
  DurationHistogram();
  void add(std::int64_t ns);
  std::uint64_t count() const { return count_; }
  double mean() const;
  double max() const { return static_cast<double>(max_); }
  // The ceil(q n)-th smallest value (q in (0, 1]), to the bucket resolution; 0 when empty.
  double quantile(double q) const;

 private:
  std::vector<std::uint64_t> buckets_;
  std::uint64_t count_ = 0;
  double sum_ = 0;  // [ns], summed in step order
  std::int64_t max_ = 0;
};

}  // namespace enmpc::sim
