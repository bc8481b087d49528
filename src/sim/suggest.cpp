#include "suggest.hpp"

#include <algorithm>
#include <vector>

#include <fmt/format.h>

namespace enmpc::sim {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // Three rows of the dynamic programme: d[i][j] = distance of a[0, i) and b[0, j).
  const std::size_t n = b.size();
  std::vector<std::size_t> two_back(n + 1), previous(n + 1), current(n + 1);
  for (std::size_t j = 0; j <= n; ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= n; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        current[j] = std::min(current[j], two_back[j - 2] + 1);  // swapped neighbours
    }
    std::swap(two_back, previous);
    std::swap(previous, current);
  }
  return previous[n];
}

std::string closest_name(std::string_view word, std::span<const std::string> candidates) {
  // The edits allowed scale with the name itself, not with a table prefix or dashes all
  // candidates share ("controller.bogus" is not a typo of "controller.nu").
  std::string_view name_part = word.substr(word.find_first_not_of('-') == std::string_view::npos
                                               ? word.size()
                                               : word.find_first_not_of('-'));
  if (const std::size_t dot = name_part.rfind('.'); dot != std::string_view::npos)
    name_part.remove_prefix(dot + 1);
  const std::size_t allowed = std::max<std::size_t>(1, name_part.size() / 3);
  std::size_t best = allowed + 1;
  std::string best_name;
  for (const std::string& candidate : candidates) {
    if (candidate == word) continue;
    // The distance is at least the difference in length: skip what cannot be within `allowed`
    // (a long nonsense word costs nothing then).
    const std::size_t gap = word.size() > candidate.size() ? word.size() - candidate.size()
                                                           : candidate.size() - word.size();
    if (gap > allowed) continue;
    const std::size_t d = edit_distance(word, candidate);
    if (d < best && d < word.size()) {
      best = d;
      best_name = candidate;
    }
  }
  return best_name;
}

std::string did_you_mean(std::string_view word, std::span<const std::string> candidates) {
  const std::string name = closest_name(word, candidates);
  return name.empty() ? std::string() : fmt::format(" (did you mean {}?)", name);
}

}  // namespace enmpc::sim
