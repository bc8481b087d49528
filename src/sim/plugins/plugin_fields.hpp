#pragma once
// A plug-in's number keys bound to the members of its parameter struct, so that each key is
// written once: the table of the registry (range, unit, help), the read from the run's tables
// and the write into summary.json all go through it.

#include <array>
#include <cstddef>

#include <nlohmann/json.hpp>

#include "enmpc/error.hpp"
#include "sim/setting.hpp"

namespace enmpc::sim {

// "" for Error::kNone, else its message.
inline std::string message_of(Error e) {
  return e == Error::kNone ? std::string() : describe(e);
}

template <class Parameters>
struct PluginField {
  Setting setting;
  double Parameters::*member = nullptr;
  // For a member that is not a plain double (an optional, a derived quantity): how a given
  // value is stored and how the value is read back. Used when `member` is null.
  void (*store)(Parameters&, double) = nullptr;
  double (*load)(const Parameters&) = nullptr;
};

// The registry's view of the fields: their Setting rows, in order.
template <class Parameters, std::size_t N>
constexpr std::array<Setting, N> field_settings(const PluginField<Parameters> (&fields)[N]) {
  std::array<Setting, N> settings{};
  for (std::size_t i = 0; i < N; ++i) settings[i] = fields[i].setting;
  return settings;
}

// Every field given in `table` overrides p's value; the others keep p's.
template <class Parameters, std::size_t N>
void read_fields(const PluginSettings& table, const PluginField<Parameters> (&fields)[N],
                 Parameters& p) {
  for (const PluginField<Parameters>& f : fields) {
    const std::optional<double> given = table.number(f.setting.key);
    if (!given) continue;
    if (f.member) {
      p.*f.member = *given;
    } else {
      f.store(p, *given);
    }
  }
}

// Every field's value, under its key.
template <class Parameters, std::size_t N>
void write_fields(const Parameters& p, const PluginField<Parameters> (&fields)[N],
                  nlohmann::json& json) {
  for (const PluginField<Parameters>& f : fields)
    json[f.setting.key] = f.member ? p.*f.member : f.load(p);
}

}  // namespace enmpc::sim
