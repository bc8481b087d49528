#pragma once
// Error messages are one line: text from the user (a TOML string, a flag's value) is echoed
// with its control characters escaped.

#include <string>
#include <string_view>

namespace enmpc::sim {

// `text` with line breaks as \n and \r, tabs as \t and other control characters (C0, DEL and
// the C1 controls U+0080..U+009F) as spaces: nothing in it can move a terminal's cursor.
std::string one_line(std::string_view text);

// Whether text[i], text[i + 1] encode a C1 control character (U+0080..U+009F) in UTF-8.
bool is_c1_control(std::string_view text, std::size_t i);

}  // namespace enmpc::sim
