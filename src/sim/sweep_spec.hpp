#pragma once
// A sweep spec (TOML, sweeps/*.toml, docs/SWEEPS.md): a base scenario and axes over its
// settings, expanded into numbered points. Point `id` is a pure function of the spec and id,
// so points can be run in any order, on any thread or machine, and resumed.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "scenario.hpp"
#include "settings.hpp"

namespace enmpc::sim {

enum class SweepMode { kGrid, kZip, kRandom, kLhs };
enum class Distribution { kUniform, kNormal };

// More points than this need --yes.
inline constexpr long kLargeSweep = 1'000'000;
// No sweep has more points than this, --yes or not.
inline constexpr long kMaxSweep = kLargeSweep * 1000;
// A spec file is at most this long (as a scenario file): its text is kept in the store.
inline constexpr std::size_t kMaxSweepSpecBytes = 1 << 20;

// One axis: a setting of settings.hpp and the values it takes.
struct SweepAxis {
  std::string key;         // settings key, e.g. "controller.pj"
  std::string controller;  // label of the one controller it applies to; "" = all that accept it
  const NumberSetting* number = nullptr;  // exactly one of number / choice
  const ChoiceSetting* choice = nullptr;
  std::vector<double> values;        // number axis, grid or zip
  std::vector<std::string> choices;  // choice axis, grid or zip
  double low = 0, high = 0;          // random / lhs
  bool log = false;                  // random / lhs: uniform in log(value)
  int line = 0;                      // in the spec file, for messages
};

// Monte-Carlo perturbation of the plant: each listed parameter p becomes p * f with
// f = 1 + spread * (2u - 1), u uniform in [0, 1), or f = 1 + spread * z, z standard normal.
struct MonteCarlo {
  long samples = 0;
  std::uint64_t seed = 1;
  Distribution distribution = Distribution::kUniform;
  double spread = 0.2;                  // relative [-]
  std::vector<std::string> parameters;  // plant parameter names: Rs Rr Ls Lr Lm h M D
};

// One controller of the base scenario and its points.
struct SweepFamily {
  Scenario base;
  std::vector<int> axes;  // indices into SweepSpec::axes that apply to it, in file order
  long designs = 1;       // points before Monte-Carlo
  long first_id = 0;
  // random / lhs: designs x axes values, drawn at expansion.
  std::vector<std::vector<double>> drawn;
};

struct SweepSpec {
  std::string name, title, source;
  std::string text;  // the spec file as it was read and parsed
  SweepMode mode = SweepMode::kGrid;
  long samples = 0;  // random / lhs: points per controller
  std::uint64_t seed = 1;
  std::vector<SweepAxis> axes;
  std::optional<MonteCarlo> montecarlo;
  std::vector<SweepFamily> families;
  long points = 0;

  long samples_per_design() const { return montecarlo ? montecarlo->samples : 1; }
};

using AxisValue = std::variant<std::monostate, double, std::string>;

struct SweepPoint {
  long id = 0;
  int family = 0;
  long design = 0;
  long sample = 0;                     // Monte-Carlo sample, 0 without Monte-Carlo
  Scenario scenario;                   // fully resolved
  std::vector<AxisValue> axis_values;  // per SweepSpec::axes; monostate where not applied
  std::vector<double> factors;         // per MonteCarlo::parameters; empty without
  std::string invalid;                 // a Monte-Carlo draw gave an impossible plant: why
};

// Parses and expands a spec. On failure returns false with one line "FILE:LINE: KEY: what".
// A base scenario path is relative to the spec's folder. A spec of more than `max_points`
// points is refused before any random or Latin-hypercube sample is drawn (the message asks
// for --yes up to kMaxSweep). load_sweep_spec reads only a regular file of at most
// kMaxSweepSpecBytes.
bool parse_sweep_spec(const std::string& text, const std::string& source, SweepSpec& spec,
                      std::string& error, long max_points = kLargeSweep);
bool load_sweep_spec(const std::filesystem::path& path, SweepSpec& spec, std::string& error,
                     long max_points = kLargeSweep);

// Point `id` in [0, spec.points).
SweepPoint sweep_point(const SweepSpec& spec, long id);

// Checks every point with the rules of `enmpc run` (an axis value that makes a scenario
// impossible is refused); "" if all can run. Monte-Carlo draws that give an impossible plant
// are not refused: such a point is recorded with status "invalid" (so only each design's first
// sample is checked). `progress(checked, to_check)`, if given, is called every few thousand
// points and once at the end.
std::string check_points(const SweepSpec& spec,
                         const std::function<void(long checked, long to_check)>& progress = {});

// Names of the plant parameters a Monte-Carlo sweep may perturb (Table 2).
std::vector<std::string> perturbable_parameters(const Scenario& run);

}  // namespace enmpc::sim
