#pragma once
// A plug-in's number keys bound to the members of its parameter struct, so that each key is
// written once: the table of the registry (range, unit, help), the read from the run's
// [machine] or [converter] table and the write into summary.json all go through it.

#include <array>
#include <cstddef>

#include <nlohmann/json.hpp>

#include "sim/plugin_registry.hpp"
#include "sim/scenario.hpp"

namespace enmpc::sim {

template <class Parameters>
struct PluginField {
  PluginNumber number;
  double Parameters::*member;
};

// The registry's view of the fields: their PluginNumber entries, in order.
template <class Parameters, std::size_t N>
constexpr std::array<PluginNumber, N> plugin_numbers(const PluginField<Parameters> (&fields)[N]) {
  std::array<PluginNumber, N> numbers{};
  for (std::size_t i = 0; i < N; ++i) numbers[i] = fields[i].number;
  return numbers;
}

// Every field given in `table` overrides p's value; the others keep p's defaults.
template <class Parameters, std::size_t N>
void read_fields(const PluginSettings& table, const PluginField<Parameters> (&fields)[N],
                 Parameters& p) {
  for (const PluginField<Parameters>& f : fields)
    p.*f.member = table.number(f.number.key, p.*f.member);
}

// Every field's value, under its key.
template <class Parameters, std::size_t N>
void write_fields(const Parameters& p, const PluginField<Parameters> (&fields)[N],
                  nlohmann::json& json) {
  for (const PluginField<Parameters>& f : fields) json[f.number.key] = p.*f.member;
}

}  // namespace enmpc::sim
