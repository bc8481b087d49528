#pragma once
// Number flags checked on their text, before CLI11 converts it, against the settings table
// (sim/settings.hpp): `--duration abc` and `--duration 1e9` both get the flag's range, and a
// flag that `run`, `rt` and `bench` share has one range in all three.

#include <cmath>
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

#include "sim/settings.hpp"

namespace enmpc::app {

// Only text that is no number is refused here; a number out of range is left to the
// command's own check, whose message ("--speed must be ... (got 99)") the Python module
// repeats word for word.
inline CLI::Validator number_check(const sim::NumberSetting& setting) {
  return CLI::Validator(
      [&setting](std::string& text) {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        const bool number = !text.empty() && end == text.c_str() + text.size();
        if (number && std::isfinite(value)) return std::string();
        double ignored = 0;
        return sim::check_number_text(setting, text, ignored);
      },
      "", "range");
}

// The same for a flag only one command has (not in the settings table).
inline CLI::Validator integer_check(const char* flag, double low, double high) {
  return CLI::Validator(
      [flag, low, high](std::string& text) {
        const sim::NumberSetting setting{flag, flag, {}, low, high, false, true, "-", ""};
        double value = 0;
        return sim::check_number_text(setting, text, value);
      },
      "", "range");
}

}  // namespace enmpc::app
