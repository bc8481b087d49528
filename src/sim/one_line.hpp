#pragma once
// Error messages are one line: text from the user (a TOML string, a flag's value) is echoed
// with its control characters escaped.

#include <string>
#include <string_view>

namespace enmpc::sim {

// `text` with line breaks as \n and \r, tabs as \t and other control characters as spaces.
std::string one_line(std::string_view text);

}  // namespace enmpc::sim
