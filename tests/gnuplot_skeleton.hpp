#pragma once
// The code of a gnuplot script with every quoted string replaced by S: if user text only
// ever sits inside strings, the skeleton does not depend on it. Used by tests and fuzz targets
// as the check of sim::gnuplot_string's promise.

#include <string>

namespace enmpc::test {

inline std::string gnuplot_skeleton(const std::string& script) {
  std::string code;
  for (std::size_t i = 0; i < script.size(); ++i) {
    const char c = script[i];
    if (c == '\'') {  // single quotes: '' is a quote, nothing else is special
      ++i;
      while (i < script.size() &&
             !(script[i] == '\'' && (i + 1 >= script.size() || script[i + 1] != '\''))) {
        if (script[i] == '\'') ++i;
        ++i;
      }
      code += 'S';
    } else if (c == '"') {  // double quotes: backslash escapes
      ++i;
      while (i < script.size() && script[i] != '"') i += script[i] == '\\' ? 2 : 1;
      code += 'S';
    } else {
      code += c;
    }
  }
  return code;
}

}  // namespace enmpc::test
