#pragma once
// Pareto fronts and distribution figures of a sweep's results (no I/O: testable).

#include <cstddef>
#include <vector>

namespace enmpc::sim {

struct MetricPoint {
  double x, y;  // both to be minimised
};

// Indices of the points no other point dominates (q dominates p: q.x <= p.x and q.y <= p.y,
// one of them strictly), ordered by x then y. Equal points are all kept. O(n log n).
std::vector<std::size_t> pareto_front(const std::vector<MetricPoint>& points);

// Percentile q in [0, 1] of `values` by linear interpolation between order statistics
// (Hyndman & Fan's type 7, numpy's default); NaN for no values.
double percentile(std::vector<double> values, double q);

struct Histogram {
  double low = 0, width = 0;  // bin i covers [low + i width, low + (i+1) width)
  std::vector<long> counts;   // the last bin includes its upper edge
};
// `bins` equal bins over [min, max] of `values` (one bin of width 1 if all are equal).
Histogram histogram(const std::vector<double>& values, int bins);

}  // namespace enmpc::sim
