#include "setting.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "one_line.hpp"

namespace enmpc::sim {

std::optional<double> PluginSettings::number(const std::string& key) const {
  const auto it = values.find(key);
  if (it == values.end()) return std::nullopt;
  if (const double* x = std::get_if<double>(&it->second)) return *x;
  return std::nullopt;
}

std::optional<std::string> PluginSettings::choice(const std::string& key) const {
  const auto it = values.find(key);
  if (it == values.end()) return std::nullopt;
  if (const std::string* x = std::get_if<std::string>(&it->second)) return *x;
  return std::nullopt;
}

const std::vector<double>* PluginSettings::list(const std::string& key) const {
  const auto it = values.find(key);
  return it == values.end() ? nullptr : std::get_if<std::vector<double>>(&it->second);
}

std::string range_text(const Setting& s) {
  const std::string unit = std::string(s.unit) == "-" ? "" : fmt::format(" {}", s.unit);
  if (s.kind == SettingKind::kChoice) return alternatives(s.allowed);
  if (s.integer) return fmt::format("{}..{}{}", s.low, s.high, unit);
  return fmt::format("{}{}, {}]{}", s.low_open ? "(" : "[", s.low, s.high, unit);
}

std::string alternatives(std::span<const char* const> names) {
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i)
    list += std::string(i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return list;
}

namespace {

std::string check_one_number(const Setting& s, double value) {
  const bool inside = std::isfinite(value) && (s.low_open ? value > s.low : value >= s.low) &&
                      value <= s.high && (!s.integer || value == std::floor(value));
  if (inside) return {};
  return fmt::format("must be {} in {} (got {})", s.integer ? "an integer" : "a finite number",
                     range_text(s), value);
}

}  // namespace

std::string check_value(const Setting& s, const SettingValue& value) {
  switch (s.kind) {
    case SettingKind::kNumber:
      if (const double* x = std::get_if<double>(&value)) return check_one_number(s, *x);
      return fmt::format("must be {} in {}", s.integer ? "an integer" : "a number", range_text(s));
    case SettingKind::kChoice:
      if (const std::string* x = std::get_if<std::string>(&value)) {
        for (const char* allowed : s.allowed)
          if (*x == allowed) return {};
        return fmt::format("must be {} (got {})", alternatives(s.allowed), one_line(*x));
      }
      return fmt::format("must be {}", alternatives(s.allowed));
    case SettingKind::kNumberList:
      if (const double* x = std::get_if<double>(&value)) return check_one_number(s, *x);
      if (const auto* list = std::get_if<std::vector<double>>(&value)) {
        if (list->empty() || list->size() > s.max_entries)
          return fmt::format("must list 1..{} values", s.max_entries);
        for (double x : *list)
          if (std::string e = check_one_number(s, x); !e.empty()) return e;
        return {};
      }
      return fmt::format("must be a number or a list of 1..{} numbers", s.max_entries);
  }
  return "is not a setting";
}

std::string check_number_text(const Setting& s, const std::string& text, double& value) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  value = std::strtod(begin, &end);
  const bool number = !text.empty() && end == begin + text.size() && !std::isspace(text[0]);
  if (!number)
    return fmt::format("must be {} in {} (got {})", s.integer ? "an integer" : "a finite number",
                       range_text(s), one_line(text));
  return check_one_number(s, value);
}

const Setting* find_setting(std::span<const Setting> table, const std::string& key) {
  for (const Setting& s : table)
    if (key == s.key) return &s;
  return nullptr;
}

}  // namespace enmpc::sim
