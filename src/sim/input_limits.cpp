#include "input_limits.hpp"

#include <fmt/format.h>

namespace enmpc::sim {

std::string check_user_text(std::string_view text, std::size_t max_bytes) {
  if (text.empty()) return "must be a non-empty string";
  if (text.size() > max_bytes)
    return fmt::format("must be at most {} bytes (got {})", max_bytes, text.size());
  for (char c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      return "must be one line without control characters (line breaks, tabs)";
  return {};
}

}  // namespace enmpc::sim
