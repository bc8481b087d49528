#include "duration_histogram.hpp"

#include "percentile.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace enmpc::sim {
namespace {

constexpr int kSubBits = 10;                      // 1024 buckets per octave
constexpr std::uint64_t kExact = 2u << kSubBits;  // values below are counted exactly [ns]
constexpr int kOctaves = 64 - (kSubBits + 1);     // octaves above kExact in a 63-bit value
constexpr std::size_t kBuckets = kExact + kOctaves * (std::size_t{1} << kSubBits);

std::size_t bucket_of(std::uint64_t v) {
  if (v < kExact) return static_cast<std::size_t>(v);
  const int shift =
      static_cast<int>(std::bit_width(v)) - (kSubBits + 1);  // v >> shift in [1024, 2048)
  return kExact + static_cast<std::size_t>(shift - 1) * (1u << kSubBits) +
         static_cast<std::size_t>((v >> shift) - (1u << kSubBits));
}

std::uint64_t lower_edge(std::size_t bucket) {
  if (bucket < kExact) return bucket;
  const std::size_t above = bucket - kExact;
  const int shift = static_cast<int>(above >> kSubBits) + 1;
  const std::uint64_t mantissa = (above & ((1u << kSubBits) - 1)) + (1u << kSubBits);
  return mantissa << shift;
}

}  // namespace

DurationHistogram::DurationHistogram() : buckets_(kBuckets, 0) {}

void DurationHistogram::add(std::int64_t ns) {
  const std::uint64_t v = ns > 0 ? static_cast<std::uint64_t>(ns) : 0;
  ++buckets_[bucket_of(v)];
  ++count_;
  sum_ += static_cast<double>(ns);
  if (count_ == 1 || ns > max_) max_ = ns;
}

double DurationHistogram::mean() const {
  return count_ ? sum_ / static_cast<double>(count_) : 0.0;
}

double DurationHistogram::quantile(double q) const {
  if (!count_) return 0;
  // The rank of sorting all values and taking the nearest-rank percentile (percentile.hpp).
  const std::uint64_t index = nearest_rank_index(q, static_cast<std::size_t>(count_));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < buckets_.size(); ++b) {
    seen += buckets_[b];
    if (seen > index)
      return static_cast<double>(std::min<std::uint64_t>(
          lower_edge(b), static_cast<std::uint64_t>(std::max<std::int64_t>(max_, 0))));
  }
  return max();
}

}  // namespace enmpc::sim
