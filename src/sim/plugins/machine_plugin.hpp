#pragma once
// What a machine plug-in provides (one header per machine in this folder, one line in
// machine_list.hpp): its model type, its keys bound to its parameters, its units and its own
// experiment. The plug-in resolves two parameter sets from a run: the nominal machine of the
// [machine] table, which every controller knows, and the simulated plant, which is the
// nominal machine with the [plant] table's deviations (its own keys, and rs_scale).

#include <concepts>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "enmpc/model/lim_parameters.hpp"
#include "enmpc/model/machine.hpp"
#include "plugin_fields.hpp"
#include "sim/scenario.hpp"

namespace enmpc::sim {

// The units of a machine's speed and load, the range a reference or load may take, and the
// words a report uses for them.
struct MachineUnits {
  const char* speed;  // "m/s" or "rad/s"
  double speed_max;
  const char* load;  // "N" or "N m"
  double load_max;
  const char* load_name;  // "force" or "torque": the thrust / torque and the load
  const char* position;   // "m" or "rad"
};
inline constexpr MachineUnits kLinearUnits{"m/s", 10, "N", 5000, "force", "m"};
inline constexpr MachineUnits kRotaryUnits{"rad/s", 1e4, "N m", 1e5, "torque", "rad"};

// The [plant] key every machine with a primary resistance has beside its own keys.
inline constexpr Setting kRsScale = number_setting(
    "rs_scale", nullptr, 0, 10, true, false, "-",
    "Plant Rs = scale x the machine's Rs; the controllers keep the machine's (nominal) Rs");

template <class P>
concept MachinePlugin = requires(const Scenario& s, const typename P::Parameters& p, Scenario& m) {
  { P::kType } -> std::convertible_to<const char*>;
  { P::kDescription } -> std::convertible_to<const char*>;
  { P::kUnits } -> std::convertible_to<MachineUnits>;
  // What the flux the controllers limit and the reports show is called: "secondary flux",
  // "rotor flux", "stator flux".
  { P::kFluxName } -> std::convertible_to<const char*>;
  typename P::Parameters;
  requires Machine<typename P::Model>;
  requires std::size(P::kStateNames)
  == P::Model::State::kSize;
  // Keys of [machine] and [plant] (with kRsScale besides) and of the choices among them.
  { P::settings() } -> std::convertible_to<std::span<const Setting>>;
  // The parameters before any key of the run (a choice among the keys may pick them).
  { P::defaults(s.machine) } -> std::same_as<typename P::Parameters>;
  // `table`'s keys (the machine's or the plant's) applied over p.
  { P::apply(s.machine, p) } -> std::same_as<typename P::Parameters>;
  { P::scale_rs(p, 1.0) } -> std::same_as<typename P::Parameters>;
  { P::model(p) } -> std::same_as<typename P::Model>;
  { P::check(p) } -> std::same_as<std::string>;  // "" or what is not physical
  // Rated current, phase rms [A] (docs/metrics.md, current_tdd), with its source.
  { P::rated_current(p) } -> std::same_as<double>;
  { P::harmonic_inductance(p) } -> std::same_as<double>;
  { P::parameters_json(s.machine, p) } -> std::same_as<nlohmann::json>;
  // The machine's own experiment (reference, load, limits), applied when a run selects it.
  P::experiment(m);
};

// The nominal machine: the plug-in's defaults with the [machine] keys.
template <MachinePlugin P>
typename P::Parameters nominal_parameters(const Scenario& s) {
  return P::apply(s.machine, P::defaults(s.machine));
}

// The simulated plant: the nominal machine with the [plant] keys, Rs scaled by rs_scale.
template <MachinePlugin P>
typename P::Parameters plant_parameters(const Scenario& s) {
  typename P::Parameters p = P::apply(s.plant, nominal_parameters<P>(s));
  if (const std::optional<double> scale = s.plant.number(kRsScale.key)) p = P::scale_rs(p, *scale);
  return p;
}

// A machine whose state is the LIM's (i_s, lambda_r, v): the LIM's controllers run on it with
// the LIM model it gives them (its nominal parameters read as a LIM).
template <class P>
concept LimStructuredPlugin = MachinePlugin<P> && requires(const typename P::Parameters& p) {
  { P::lim_model(p) } -> std::same_as<LimParameters<double>>;
};

}  // namespace enmpc::sim
