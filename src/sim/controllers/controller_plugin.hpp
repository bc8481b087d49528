#pragma once
// How a controller plug-in (one .cpp in this folder) becomes a ControllerEntry. The plug-in P
// is a struct with
//   kType, kLabel, kDescription                 its entry's names;
//   Settings                                    everything its run needs, resolved;
//   fields()                                    its keys bound to Settings (table order is the
//                                               order in which given keys are applied);
//   defaults<MP>(scenario)                      Settings before any key, on machine plug-in MP
//                                               (MP = void for a machine it does not run on);
//   check(settings, scenario)                   "" or what is wrong (after the keys' ranges);
//   json(settings, scenario, j)                 summary.json entries beyond its keys' own;
//   period(settings)                            its sampling period [s];
//   kRunsOn<MP, CP>                             the pairs it runs on (from its concepts);
//   make<MP, CP>(scenario, settings, nominal machine parameters, converter model)
//                                               its loop adapter on that pair.
// One generic loop (ClosedLoop<M, C>) is instantiated here for every pair kRunsOn allows.

#include <memory>
#include <span>
#include <string>
#include <type_traits>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "sim/closed_loop.hpp"
#include "sim/controller_table.hpp"
#include "sim/one_line.hpp"
#include "sim/plugins/converter_list.hpp"
#include "sim/plugins/machine_list.hpp"
#include "sim/simulate_loop.hpp"

namespace enmpc::sim {

// A controller key bound to the member(s) of its plug-in's Settings.
template <class Settings>
struct ControllerField {
  Setting setting;
  void (*apply)(Settings&, const SettingValue&);
  SettingValue (*get)(const Settings&);
  // Its name in summary.json's controller block; nullptr: not written there.
  const char* summary = nullptr;
  // Whether the key is read in this run (nullptr: always); a key given where it is not read is
  // refused, naming setting.condition.
  bool (*read)(const Scenario&, const Settings&) = nullptr;
};

// The number a field's value holds (a kNumber or a one-entry list).
inline double number_of(const SettingValue& v) {
  if (const double* x = std::get_if<double>(&v)) return *x;
  if (const auto* list = std::get_if<std::vector<double>>(&v); list && !list->empty())
    return list->front();
  return 0;
}
inline const std::string& choice_of(const SettingValue& v) {
  static const std::string kNone;
  const std::string* x = std::get_if<std::string>(&v);
  return x ? *x : kNone;
}

// A number key stored in settings.*Outer.*Member (a double, or an int for an integer key).
template <class Settings, auto Outer, auto Member>
constexpr ControllerField<Settings> number_field(Setting setting, const char* summary) {
  return {setting,
          [](Settings& x, const SettingValue& v) {
            auto& member = (x.*Outer).*Member;
            member = static_cast<std::remove_reference_t<decltype(member)>>(number_of(v));
          },
          [](const Settings& x) -> SettingValue { return static_cast<double>((x.*Outer).*Member); },
          summary};
}

// One name of a choice key and the value it stands for.
template <class E>
struct Named {
  const char* name;
  E value;
};

// The names of `named`, as a choice Setting's allowed values.
template <const auto& named>
inline constexpr auto kNamesOf = [] {
  std::array<const char*, std::size(named)> names{};
  for (std::size_t i = 0; i < names.size(); ++i) names[i] = named[i].name;
  return names;
}();

// A choice key stored in settings.*Outer.*Member, one of the values `named` names.
template <class Settings, auto Outer, auto Member, const auto& named>
constexpr ControllerField<Settings> enum_field(const char* key, const char* flag, const char* help,
                                               const char* summary) {
  return {choice_setting(key, flag, kNamesOf<named>, help),
          [](Settings& x, const SettingValue& v) {
            for (const auto& n : named)
              if (choice_of(v) == n.name) (x.*Outer).*Member = n.value;
          },
          [](const Settings& x) -> SettingValue {
            for (const auto& n : named)
              if ((x.*Outer).*Member == n.value) return std::string(n.name);
            return std::string();
          },
          summary};
}

// A yes/no key stored in the bool settings.*Outer.*Member (summary.json: a JSON boolean).
template <class Settings, auto Outer, auto Member>
constexpr ControllerField<Settings> bool_field(const char* key, const char* help,
                                               const char* summary) {
  return {choice_setting(key, nullptr, kBooleanChoices, help),
          [](Settings& x, const SettingValue& v) { (x.*Outer).*Member = choice_of(v) == "true"; },
          [](const Settings& x) -> SettingValue {
            return std::string((x.*Outer).*Member ? "true" : "false");
          },
          summary};
}

// The machine x converter pair of a run, as plug-in types: f.template operator()<MP, CP>(), or
// none() for types no plug-in has (check_plugins() refuses those first).
template <class F, class None>
auto with_pair(const Scenario& s, F&& f, None&& none) -> decltype(none()) {
  return MachinePlugins::with_type(
      s.machine.type,
      [&]<class MP>() {
        return ConverterPlugins::with_type(
            s.converter.type, [&]<class CP>() { return f.template operator()<MP, CP>(); }, none);
      },
      none);
}

template <class P>
typename P::Settings resolve(const Scenario& s) {
  typename P::Settings settings = MachinePlugins::with_type(
      s.machine.type, [&]<class MP>() { return P::template defaults<MP>(s); },
      [&] { return P::template defaults<void>(s); });
  for (const ControllerField<typename P::Settings>& f : P::fields()) {
    const auto it = s.controller.values.find(f.setting.key);
    if (it != s.controller.values.end()) f.apply(settings, it->second);
  }
  P::finish(settings, s);
  return settings;
}

template <class P>
bool runs_on(const std::string& machine, const std::string& converter) {
  Scenario s;
  s.machine.type = machine;
  s.converter.type = converter;
  return with_pair(
      s, [&]<class MP, class CP>() { return P::template kRunsOn<MP, CP>; }, [] { return false; });
}

template <class P>
std::string check(const Scenario& s) {
  if (!runs_on<P>(s.machine.type, s.converter.type)) {
    std::vector<std::string> pairs;
    MachinePlugins::for_each([&]<class MP>() {
      ConverterPlugins::for_each([&]<class CP>() {
        if (P::template kRunsOn<MP, CP>) pairs.push_back(fmt::format("{} on {}", MP::kType, CP::kType));
      });
    });
    return fmt::format("controller {} does not run on machine {} with converter {} (it runs on: {})",
                       P::kType, one_line(s.machine.type), one_line(s.converter.type),
                       fmt::join(pairs, ", "));
  }
  const typename P::Settings settings = resolve<P>(s);
  for (const ControllerField<typename P::Settings>& f : P::fields())
    if (f.read && s.controller.has(f.setting.key) && !f.read(s, settings))
      return fmt::format("controller.{} is read {} only", f.setting.key, f.setting.condition);
  return P::check(settings, s);
}

template <class P>
nlohmann::json settings_json(const Scenario& s) {
  const typename P::Settings settings = resolve<P>(s);
  nlohmann::json j = {{"type", P::kType}};
  for (const ControllerField<typename P::Settings>& f : P::fields()) {
    if (!f.summary || (f.read && !f.read(s, settings))) continue;
    const SettingValue value = f.get(settings);
    if (is_boolean(f.setting)) {
      j[f.summary] = choice_of(value) == "true";
    } else if (f.setting.integer && f.setting.kind == SettingKind::kNumber) {
      j[f.summary] = static_cast<long long>(number_of(value));  // an integer stays one
    } else {
      std::visit([&](const auto& x) { j[f.summary] = x; }, value);
    }
  }
  P::json(settings, s, j);
  return j;
}

template <class P>
SettingValue value(const Scenario& s, const std::string& key) {
  const typename P::Settings settings = resolve<P>(s);
  for (const ControllerField<typename P::Settings>& f : P::fields())
    if (key == f.setting.key) return f.get(settings);
  return 0.0;
}

template <class P>
double period(const Scenario& s) {
  return P::period(resolve<P>(s));
}

template <class P>
SimulationResult simulate(const Scenario& s, TraceSink* sink) {
  const typename P::Settings settings = resolve<P>(s);
  return with_pair(
      s,
      [&]<class MP, class CP>() -> SimulationResult {
        if constexpr (P::template kRunsOn<MP, CP>) {
          const typename CP::Model converter = CP::model(CP::parameters(s));
          auto controller =
              P::template make<MP, CP>(s, settings, nominal_parameters<MP>(s), converter);
          ClosedLoop<typename MP::Model, typename CP::Model> loop(
              MP::model(plant_parameters<MP>(s)), converter, std::move(controller), s);
          return simulate_loop(loop, s, sink);
        } else {
          SimulationResult refused;
          refused.failed = true;
          refused.failure = check<P>(s);
          return refused;
        }
      },
      [&] {
        SimulationResult refused;
        refused.failed = true;
        refused.failure = "unknown machine or converter";
        return refused;
      });
}

// The entry of plug-in P, its settings table being `table` (its fields' Setting rows).
template <class P>
constexpr ControllerEntry controller_entry(std::span<const Setting> table) {
  return {P::kType,        P::kLabel,   P::kDescription, table,
          check<P>,        settings_json<P>, value<P>,   period<P>,
          runs_on<P>,      simulate<P>};
}

// The Setting rows of a plug-in's fields, for its entry.
template <class Settings, std::size_t N>
constexpr std::array<Setting, N> settings_of(const ControllerField<Settings> (&fields)[N]) {
  std::array<Setting, N> rows{};
  for (std::size_t i = 0; i < N; ++i) rows[i] = fields[i].setting;
  return rows;
}

}  // namespace enmpc::sim
