#pragma once
// Limits on what a user may hand the tool (docs/scenarios.md, docs/HARDENING.md).

#include <cstddef>
#include <string>
#include <string_view>

namespace enmpc::sim {

inline constexpr std::size_t kMaxScenarioFileBytes = 1 << 20;  // 1 MiB
inline constexpr std::size_t kMaxLabelBytes = 80;   // a controller's label (a folder name)
inline constexpr std::size_t kMaxTitleBytes = 200;  // a scenario's name or title

// "" if `text` is 1..`max_bytes` bytes without control characters (line breaks, tabs, ...),
// else what is wrong.
std::string check_user_text(std::string_view text, std::size_t max_bytes);

}  // namespace enmpc::sim
