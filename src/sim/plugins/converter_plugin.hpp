#pragma once
// What a converter plug-in provides (one header per converter in this folder, one line in
// converter_list.hpp): its model type and its keys. Its dc link is the run's vdc.

#include <concepts>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "enmpc/inverter/converter.hpp"
#include "plugin_fields.hpp"
#include "sim/scenario.hpp"

namespace enmpc::sim {

template <class P>
concept ConverterPlugin = requires(const Scenario& s, const typename P::Parameters& p) {
  { P::kType } -> std::convertible_to<const char*>;
  { P::kDescription } -> std::convertible_to<const char*>;
  typename P::Parameters;
  requires Converter<typename P::Model>;
  { P::settings() } -> std::convertible_to<std::span<const Setting>>;
  { P::parameters(s) } -> std::same_as<typename P::Parameters>;  // vdc and [converter]
  { P::model(p) } -> std::same_as<typename P::Model>;
  { P::check(p) } -> std::same_as<std::string>;
  { P::parameters_json(p) } -> std::same_as<nlohmann::json>;
  // The converter's own state by name (empty for a stiff dc link).
  {
    P::state_values(typename P::Model::State{})
    } -> std::same_as<std::vector<std::pair<std::string, double>>>;
};

}  // namespace enmpc::sim
