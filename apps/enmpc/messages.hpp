#pragma once
// Every message of the tool is one line on stderr: text that came from the user (labels,
// paths, values) is echoed with its control characters escaped (sim/one_line.hpp).

#include <string>

#include <fmt/format.h>

#include "sim/one_line.hpp"

namespace enmpc::app {

inline void print_error(const std::string& text) {
  fmt::print(stderr, "enmpc: error: {}\n", sim::one_line(text));
}

inline void print_warning(const std::string& text) {
  fmt::print(stderr, "enmpc: warning: {}\n", sim::one_line(text));
}

}  // namespace enmpc::app
