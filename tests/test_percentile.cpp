// The one percentile (src/sim/percentile.hpp), against hand-computed nearest-rank values.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/duration_histogram.hpp"
#include "sim/percentile.hpp"

namespace enmpc::sim {
namespace {

TEST(Percentile, NearestRankOfFiveValues) {
  // n = 5: the ceil(5 q)-th smallest of 15 20 35 40 50.
  const std::vector<double> v = {50, 15, 40, 20, 35};
  EXPECT_EQ(nearest_rank_percentile(v, 0.05), 15);  // ceil(0.25) = 1st
  EXPECT_EQ(nearest_rank_percentile(v, 0.30), 20);  // ceil(1.5) = 2nd
  EXPECT_EQ(nearest_rank_percentile(v, 0.40), 20);  // ceil(2) = 2nd
  EXPECT_EQ(nearest_rank_percentile(v, 0.50), 35);  // ceil(2.5) = 3rd
  EXPECT_EQ(nearest_rank_percentile(v, 1.00), 50);  // 5th
  EXPECT_EQ(nearest_rank_percentile(v, 0.0), 15);   // below the first rank: the smallest
}

TEST(Percentile, NearestRankOfTenValues) {
  const std::vector<double> v = {3, 6, 7, 8, 8, 10, 13, 15, 16, 20};
  EXPECT_EQ(nearest_rank_percentile(v, 0.25), 7);   // ceil(2.5) = 3rd
  EXPECT_EQ(nearest_rank_percentile(v, 0.50), 8);   // 5th
  EXPECT_EQ(nearest_rank_percentile(v, 0.75), 15);  // ceil(7.5) = 8th
  EXPECT_EQ(nearest_rank_percentile(v, 0.99), 20);  // ceil(9.9) = 10th
  EXPECT_TRUE(std::isnan(nearest_rank_percentile({}, 0.5)));
}

TEST(Percentile, ExactRanksSurviveTheRoundingOfQTimesN) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  // 0.07 x 100 is 7.000000000000001 in double: still the 7th smallest.
  EXPECT_EQ(nearest_rank_percentile(v, 0.07), 7);
  EXPECT_EQ(nearest_rank_percentile(v, 0.99), 99);
  EXPECT_EQ(nearest_rank_percentile(v, 0.999), 100);  // ceil(99.9) = 100th
}

TEST(Percentile, TheHistogramOfTimingsGivesTheSameRanks) {
  DurationHistogram h;
  std::vector<double> v;
  for (std::int64_t x : {900, 5, 17, 1200, 17, 64, 3, 2000, 450, 8}) {
    h.add(x);  // below 2048 ns the histogram is exact
    v.push_back(static_cast<double>(x));
  }
  for (double q : {0.1, 0.25, 0.5, 0.7, 0.9, 0.99, 1.0})
    EXPECT_EQ(h.quantile(q), nearest_rank_percentile(v, q)) << q;
}

}  // namespace
}  // namespace enmpc::sim
