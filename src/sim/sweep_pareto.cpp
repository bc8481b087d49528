#include "sweep_pareto.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace enmpc::sim {

std::vector<std::size_t> pareto_front(const std::vector<MetricPoint>& points) {
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return points[a].x < points[b].x || (points[a].x == points[b].x && points[a].y < points[b].y);
  });
  std::vector<std::size_t> front;
  // Lowest y among points of strictly smaller x: a point is dominated iff that is <= its y,
  // or a point of the same x has a smaller y.
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < order.size();) {
    std::size_t end = i;
    while (end < order.size() && points[order[end]].x == points[order[i]].x) ++end;
    const double group_min = points[order[i]].y;
    if (group_min < best)
      for (std::size_t k = i; k < end && points[order[k]].y == group_min; ++k)
        front.push_back(order[k]);
    best = std::min(best, group_min);
    i = end;
  }
  return front;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double h = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

Histogram histogram(const std::vector<double>& values, int bins) {
  Histogram h;
  if (values.empty() || bins < 1) return h;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  h.low = *lo;
  h.width = *hi > *lo ? (*hi - *lo) / bins : 1.0;
  h.counts.assign(static_cast<std::size_t>(*hi > *lo ? bins : 1), 0);
  for (double v : values) {
    auto i = static_cast<std::size_t>((v - h.low) / h.width);
    h.counts[std::min(i, h.counts.size() - 1)]++;
  }
  return h;
}

}  // namespace enmpc::sim
