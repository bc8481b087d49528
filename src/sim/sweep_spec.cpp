#include "sweep_spec.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "bounded_file.hpp"
#include "one_line.hpp"
#include "overrides.hpp"
#include "plugin_registry.hpp"
#include "scenario_file.hpp"
#include "scenario_table.hpp"
#include "suggest.hpp"
#include "sweep_random.hpp"

namespace enmpc::sim {
namespace {

struct Problem {
  std::string message;
};

[[noreturn]] void fail(const std::string& source, const toml::node& node, const std::string& key,
                       const std::string& what) {
  throw Problem{
      one_line(fmt::format("{}:{}: {}: {}", source, node.source().begin.line, key, what))};
}

double number_of(const std::string& source, const toml::node& node, const std::string& key) {
  if (auto i = node.value_exact<int64_t>()) return static_cast<double>(*i);
  if (auto d = node.value_exact<double>()) return *d;
  fail(source, node, key, "must be a number");
}

long count_of(const std::string& source, const toml::node& node, const std::string& key, long low,
              long high) {
  auto i = node.value_exact<int64_t>();
  if (!i || *i < low || *i > high)
    fail(source, node, key, fmt::format("must be an integer in {}..{}", low, high));
  return static_cast<long>(*i);
}

std::string string_of(const std::string& source, const toml::node& node, const std::string& key) {
  auto s = node.value_exact<std::string>();
  if (!s) fail(source, node, key, "must be a string");
  return *s;
}

// The n values of linspace / logspace; the ends are exact.
std::vector<double> spaced(double a, double b, long n, bool log) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    const double f = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
    v[i] =
        log ? std::pow(10.0, std::log10(a) + f * (std::log10(b) - std::log10(a))) : a + f * (b - a);
  }
  v.front() = a;
  if (n > 1) v.back() = b;
  return v;
}

SweepAxis parse_axis(const std::string& source, const toml::table& table, int index,
                     SweepMode mode) {
  const std::string context = fmt::format("axis[{}]", index);
  SweepAxis axis;
  axis.line = static_cast<int>(table.source().begin.line);
  const toml::node* key = table.get("key");
  if (!key) fail(source, table, context + ".key", "missing: name a scenario or controller key");
  axis.key = string_of(source, *key, context + ".key");
  if (!known_key(axis.key))
    fail(source, *key, context + ".key",
         fmt::format("unknown key '{}'{} (keys of docs/scenarios.md)", one_line(axis.key),
                     did_you_mean(axis.key, every_key())));
  const bool random = mode == SweepMode::kRandom || mode == SweepMode::kLhs;
  int forms = 0;
  for (auto&& [name, node] : table) {
    const std::string k(name.str());
    const std::string where = context + "." + k;
    if (k == "key") continue;
    if (k == "controller") {
      axis.controller = string_of(source, node, where);
    } else if (k == "values") {
      ++forms;
      const toml::array* list = node.as_array();
      if (!list || list->empty()) fail(source, node, where, "must be a non-empty list");
      for (const toml::node& item : *list) {
        if (item.is_string() || item.is_boolean()) {
          if (!axis.values.empty()) fail(source, item, where, "mixes numbers and strings");
          axis.choices.push_back(item.is_boolean() ? (*item.value<bool>() ? "true" : "false")
                                                   : *item.value<std::string>());
        } else {
          if (!axis.choices.empty()) fail(source, item, where, "mixes numbers and strings");
          axis.values.push_back(number_of(source, item, where));
        }
      }
    } else if (k == "linspace" || k == "logspace") {
      ++forms;
      if (random) fail(source, node, where, "random and lhs sweeps draw from `range` or `values`");
      const toml::array* list = node.as_array();
      if (!list || list->size() != 3) fail(source, node, where, "must be [first, last, count]");
      const double a = number_of(source, *list->get(0), where);
      const double b = number_of(source, *list->get(1), where);
      const long n = count_of(source, *list->get(2), where + " count", 1, kLargeSweep);
      if (!std::isfinite(a) || !std::isfinite(b)) fail(source, node, where, "ends must be finite");
      if (k == "logspace" && !(a > 0 && b > 0))
        fail(source, node, where, "ends must be > 0 (the values themselves, not exponents)");
      axis.values = spaced(a, b, n, k == "logspace");
    } else if (k == "range") {
      ++forms;
      if (!random) fail(source, node, where, "only random and lhs sweeps take a range");
      const toml::array* list = node.as_array();
      if (!list || list->size() != 2) fail(source, node, where, "must be [low, high]");
      axis.low = number_of(source, *list->get(0), where);
      axis.high = number_of(source, *list->get(1), where);
      if (!std::isfinite(axis.low) || !std::isfinite(axis.high) || !(axis.low <= axis.high))
        fail(source, node, where, "must be finite with low <= high");
    } else if (k == "log") {
      auto b = node.value_exact<bool>();
      if (!b) fail(source, node, where, "must be true or false");
      axis.log = *b;
    } else {
      fail(source, node, where,
           "unknown key (allowed: key, controller, values, linspace, logspace, range, log)");
    }
  }
  if (forms != 1)
    fail(source, table, context,
         random ? "give exactly one of `values` or `range`"
                : "give exactly one of `values`, `linspace` or `logspace`");
  if (axis.log && (!table.get("range") || !(axis.low > 0)))
    fail(source, table, context + ".log", "needs a range with low > 0");
  return axis;
}

MonteCarlo parse_montecarlo(const std::string& source, const toml::table& table) {
  MonteCarlo mc;
  mc.parameters.clear();
  bool has_samples = false;
  for (auto&& [name, node] : table) {
    const std::string k(name.str());
    const std::string where = "montecarlo." + k;
    if (k == "samples") {
      mc.samples = count_of(source, node, where, 1, kMaxSweep);
      has_samples = true;
    } else if (k == "seed") {
      mc.seed = static_cast<std::uint64_t>(count_of(source, node, where, 0, INT64_MAX));
    } else if (k == "distribution") {
      const std::string d = string_of(source, node, where);
      if (d != "uniform" && d != "normal")
        fail(source, node, where, fmt::format("must be uniform or normal (got {})", d));
      mc.distribution = d == "normal" ? Distribution::kNormal : Distribution::kUniform;
    } else if (k == "spread") {
      mc.spread = number_of(source, node, where);
      if (!(mc.spread > 0 && mc.spread < 1))
        fail(source, node, where, fmt::format("must be in (0, 1) (got {})", mc.spread));
    } else if (k == "parameters") {
      const toml::array* list = node.as_array();
      if (!list || list->empty()) fail(source, node, where, "must be a non-empty list");
      for (const toml::node& item : *list) {
        const std::string p = string_of(source, item, where);
        if (std::find(mc.parameters.begin(), mc.parameters.end(), p) != mc.parameters.end())
          fail(source, item, where, fmt::format("'{}' is listed twice", p));
        mc.parameters.push_back(p);
      }
    } else {
      fail(source, node, where,
           "unknown key (allowed: samples, seed, distribution, spread, parameters)");
    }
  }
  if (!has_samples) fail(source, table, "montecarlo.samples", "missing: how many plants to draw");
  return mc;
}

// Checks the axis values against the setting's range for this controller.
void check_axis_for(const std::string& source, const toml::table& table, int index,
                    const SweepAxis& axis, const Scenario& run) {
  const std::string context = fmt::format("axis[{}]", index);
  if (!axis.choices.empty()) {
    const ChoiceSetting* s = find_choice(axis.key, run);
    if (!s)
      fail(source, table, context + ".values",
           fmt::format("{} takes numbers, not strings", axis.key));
    for (const std::string& c : axis.choices)
      if (std::string e = check_choice(*s, c); !e.empty())
        fail(source, table, context + ".values", fmt::format("{} {}", axis.key, e));
    return;
  }
  const NumberSetting* s = find_number(axis.key, run);
  if (!s)
    fail(source, table, context + ".values",
         fmt::format("{} takes strings, not numbers", axis.key));
  std::vector<double> ends = axis.values;
  if (axis.values.empty()) ends = {axis.low, axis.high};
  for (double v : ends)
    if (std::string e = check_number(*s, v); !e.empty())
      fail(source, table, context, fmt::format("{} {}", axis.key, e));
}

long checked_product(long a, long b) {
  constexpr long kCap = kMaxSweep;
  if (a > kCap / std::max(1L, b)) return kCap + 1;
  return a * b;
}

void draw_designs(SweepSpec& spec, SweepFamily& family, int family_index) {
  const std::size_t n = static_cast<std::size_t>(spec.samples);
  const std::size_t dims = family.axes.size();
  family.designs = spec.samples;
  family.drawn.assign(n, std::vector<double>(dims));
  SweepRandom random(stream_seed(spec.seed, static_cast<std::uint64_t>(family_index)));
  for (std::size_t a = 0; a < dims; ++a) {
    // Latin hypercube (McKay, Beckman & Conover 1979): one sample in each of n equal strata
    // of every axis, strata paired at random by a Fisher-Yates permutation.
    std::vector<std::size_t> stratum(n);
    std::iota(stratum.begin(), stratum.end(), 0);
    if (spec.mode == SweepMode::kLhs)
      for (std::size_t i = n; i > 1; --i) std::swap(stratum[i - 1], stratum[random.below(i)]);
    for (std::size_t d = 0; d < n; ++d) {
      const double u = random.uniform();
      family.drawn[d][a] = spec.mode == SweepMode::kLhs
                               ? (static_cast<double>(stratum[d]) + u) / static_cast<double>(n)
                               : u;
    }
  }
}

std::string too_many_points(const std::string& source, long points, long max_points) {
  const std::string count =
      points > kMaxSweep ? fmt::format("over {}", kMaxSweep) : fmt::format("{}", points);
  if (points <= kMaxSweep)
    return fmt::format("{}: the sweep has {} points, more than {}: pass --yes to run it", source,
                       count, max_points);
  return fmt::format("{}: the sweep has {} points; a sweep may have at most {}", source, count,
                     kMaxSweep);
}

void parse(const toml::table& root, const std::string& source, SweepSpec& spec, long max_points) {
  spec = {};
  spec.source = source;
  spec.name = std::filesystem::path(source).stem().string();
  const toml::node* scenario_path = nullptr;
  const toml::table* base = nullptr;
  const toml::array* axes = nullptr;
  const toml::table* montecarlo = nullptr;
  bool has_samples = false;
  for (auto&& [name, node] : root) {
    const std::string k(name.str());
    if (k == "name") {
      spec.name = string_of(source, node, k);
    } else if (k == "title") {
      spec.title = string_of(source, node, k);
    } else if (k == "scenario") {
      string_of(source, node, k);
      scenario_path = &node;
    } else if (k == "base") {
      base = node.as_table();
      if (!base) fail(source, node, k, "must be a table holding a scenario (docs/scenarios.md)");
    } else if (k == "mode") {
      const std::string m = string_of(source, node, k);
      if (m == "grid") {
        spec.mode = SweepMode::kGrid;
      } else if (m == "zip") {
        spec.mode = SweepMode::kZip;
      } else if (m == "random") {
        spec.mode = SweepMode::kRandom;
      } else if (m == "lhs") {
        spec.mode = SweepMode::kLhs;
      } else {
        fail(source, node, k, fmt::format("must be grid, zip, random or lhs (got {})", m));
      }
    } else if (k == "samples") {
      spec.samples = count_of(source, node, k, 1, kMaxSweep);
      has_samples = true;
    } else if (k == "seed") {
      spec.seed = static_cast<std::uint64_t>(count_of(source, node, k, 0, INT64_MAX));
    } else if (k == "axis") {
      axes = node.as_array();
      if (!axes || !axes->is_array_of_tables()) fail(source, node, k, "must be [[axis]] tables");
    } else if (k == "montecarlo") {
      montecarlo = node.as_table();
      if (!montecarlo) fail(source, node, k, "must be a table");
    } else {
      fail(source, node, k,
           "unknown key (allowed: name, title, scenario, [base], mode, samples, seed, [[axis]], "
           "[montecarlo])");
    }
  }
  const bool random = spec.mode == SweepMode::kRandom || spec.mode == SweepMode::kLhs;
  if (random && !has_samples)
    fail(source, root, "samples", "missing: random and lhs sweeps draw this many points");
  if (!random && has_samples)
    fail(source, *root.get("samples"), "samples", "only random and lhs sweeps take samples");
  if (!!scenario_path == !!base)
    fail(source, root, "scenario",
         "give either scenario = \"PATH\" or an inline [base] scenario, not both or neither");

  ScenarioFile file;
  std::string error;
  if (scenario_path) {
    std::filesystem::path path(*scenario_path->value<std::string>());
    if (path.is_relative()) path = std::filesystem::path(source).parent_path() / path;
    if (!load_scenario_file(path, file, error)) throw Problem{error};
  } else if (!parse_scenario_table(*base, source, file, error)) {
    throw Problem{error};
  }
  if (spec.title.empty()) spec.title = file.title.empty() ? spec.name : file.title;

  if (axes)
    for (std::size_t i = 0; i < axes->size(); ++i)
      spec.axes.push_back(
          parse_axis(source, *axes->get(i)->as_table(), static_cast<int>(i), spec.mode));
  if (montecarlo) spec.montecarlo = parse_montecarlo(source, *montecarlo);

  for (const Scenario& run : file.runs) spec.families.push_back({run, {}, 1, 0, {}});
  if (spec.montecarlo) {
    // The parameters of the base scenario's machine (every family has it) that are numbers.
    MonteCarlo& mc = *spec.montecarlo;
    const std::vector<std::string> allowed = perturbable_parameters(file.runs.front());
    if (mc.parameters.empty()) mc.parameters = allowed;
    for (const std::string& p : mc.parameters)
      if (std::find(allowed.begin(), allowed.end(), p) == allowed.end())
        fail(source, *montecarlo, "montecarlo.parameters",
             fmt::format("'{}' is not a parameter of machine {} (allowed: {})", one_line(p),
                         file.runs.front().machine.type, fmt::join(allowed, " ")));
  }
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    const SweepAxis& axis = spec.axes[i];
    const toml::table& table = *axes->get(i)->as_table();
    const std::string context = fmt::format("axis[{}]", i);
    bool used = false, label_found = axis.controller.empty();
    for (SweepFamily& family : spec.families) {
      if (!axis.controller.empty()) {
        if (family.base.label != axis.controller) continue;
        label_found = true;
        if (!find_number(axis.key, family.base) && !find_choice(axis.key, family.base))
          fail(source, table, context + ".key",
               fmt::format("{} is not a key of controller '{}' (type {})", axis.key,
                           family.base.label, family.base.controller.type));
      } else if (!find_number(axis.key, family.base) && !find_choice(axis.key, family.base)) {
        continue;
      }
      for (int j : family.axes)
        if (spec.axes[j].key == axis.key)
          fail(source, table, context + ".key",
               fmt::format("{} is already swept for controller '{}' by axis[{}]", axis.key,
                           family.base.label, j));
      check_axis_for(source, table, static_cast<int>(i), axis, family.base);
      family.axes.push_back(static_cast<int>(i));
      used = true;
    }
    if (!label_found) {
      std::string labels;
      for (const SweepFamily& f : spec.families)
        labels += (labels.empty() ? "" : ", ") + f.base.label;
      fail(source, table, context + ".controller",
           fmt::format("no controller is labelled '{}' (labels: {})", one_line(axis.controller),
                       labels));
    }
    if (!used)
      fail(source, table, context + ".key",
           fmt::format("{} applies to no controller of the base scenario", axis.key));
  }

  long total = 0;
  for (std::size_t f = 0; f < spec.families.size(); ++f) {
    SweepFamily& family = spec.families[f];
    if (random && !family.axes.empty()) {
      family.designs = spec.samples;  // drawn below, once the size is known to be allowed
    } else if (spec.mode == SweepMode::kZip && !family.axes.empty()) {
      const auto size = [&](int a) {
        const SweepAxis& x = spec.axes[a];
        return static_cast<long>(x.values.empty() ? x.choices.size() : x.values.size());
      };
      family.designs = size(family.axes[0]);
      for (int a : family.axes)
        if (size(a) != family.designs)
          fail(source, *axes->get(a), fmt::format("axis[{}]", a),
               fmt::format("zip needs axes of equal length for controller '{}' ({} values, "
                           "axis[{}] has {})",
                           family.base.label, size(a), family.axes[0], family.designs));
    } else if (!random) {
      for (int a : family.axes) {
        const SweepAxis& x = spec.axes[a];
        family.designs = checked_product(
            family.designs,
            static_cast<long>(x.values.empty() ? x.choices.size() : x.values.size()));
      }
    }
    family.first_id = total;
    total =
        std::min(kMaxSweep + 1, total + checked_product(family.designs, spec.samples_per_design()));
  }
  spec.points = total;
  if (spec.points > max_points) throw Problem{too_many_points(source, spec.points, max_points)};
  for (std::size_t f = 0; f < spec.families.size(); ++f)
    if (random && !spec.families[f].axes.empty())
      draw_designs(spec, spec.families[f], static_cast<int>(f));
}

AxisValue axis_value(const SweepSpec& spec, const SweepFamily& family, std::size_t slot,
                     long design) {
  const SweepAxis& axis = spec.axes[family.axes[slot]];
  const std::size_t n = axis.values.empty() ? axis.choices.size() : axis.values.size();
  std::size_t index = 0;
  if (!family.drawn.empty()) {
    const double u = family.drawn[design][slot];
    if (n == 0) {
      const NumberSetting* s = find_number(axis.key, family.base);
      if (s->integer) {
        const double v = std::floor(axis.low + u * (axis.high - axis.low + 1));
        return std::min(v, axis.high);
      }
      if (axis.log)
        return std::exp(std::log(axis.low) + u * (std::log(axis.high) - std::log(axis.low)));
      return axis.low + u * (axis.high - axis.low);
    }
    index = std::min(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)));
  } else if (spec.mode == SweepMode::kZip) {
    index = static_cast<std::size_t>(design);
  } else {
    // Grid: mixed radix, the last axis fastest.
    long rest = design;
    for (std::size_t s = family.axes.size(); s-- > slot + 1;) {
      const SweepAxis& x = spec.axes[family.axes[s]];
      rest /= static_cast<long>(x.values.empty() ? x.choices.size() : x.values.size());
    }
    index = static_cast<std::size_t>(rest % static_cast<long>(n));
  }
  if (axis.values.empty()) return axis.choices[index];
  return axis.values[index];
}

// "" or why point `id` cannot run (its scenario fails validate()).
std::string check_point(const SweepSpec& spec, long id) {
  SweepPoint point = sweep_point(spec, id);
  if (spec.montecarlo) {
    // Only the axes are the user's choice; an impossible draw is recorded, not refused.
    point.scenario.plant = spec.families[point.family].base.plant;
    for (std::size_t slot = 0; slot < spec.families[point.family].axes.size(); ++slot) {
      const int a = spec.families[point.family].axes[slot];
      if (const double* x = std::get_if<double>(&point.axis_values[a]))
        if (std::string(spec.axes[a].key).starts_with("plant."))
          find_number(spec.axes[a].key, point.scenario)->set(point.scenario, *x);
    }
  }
  const std::string e = validate(point.scenario);
  if (e.empty()) return {};
  std::string values;
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    const AxisValue& v = point.axis_values[a];
    if (std::holds_alternative<std::monostate>(v)) continue;
    values += fmt::format("{}{} = {}", values.empty() ? "" : ", ", spec.axes[a].key,
                          std::holds_alternative<double>(v) ? fmt::format("{}", std::get<double>(v))
                                                            : std::get<std::string>(v));
  }
  return one_line(fmt::format("{}: point {} ({}, {}): {}", spec.source, id,
                              spec.families[point.family].base.label,
                              values.empty() ? "base" : values, e));
}

}  // namespace

std::vector<std::string> perturbable_parameters(const Scenario& run) {
  std::vector<std::string> names;
  if (const MachineEntry* machine = find_machine(run.machine.type))
    for (const Setting& s : machine->settings)
      if (s.kind == SettingKind::kNumber && !s.integer) names.emplace_back(s.key);
  return names;
}

bool parse_sweep_spec(const std::string& text, const std::string& source, SweepSpec& spec,
                      std::string& error, long max_points) {
  toml::table root;
  if (!parse_toml(text, source, root, error)) return false;
  try {
    parse(root, source, spec, max_points);
  } catch (const Problem& p) {
    error = p.message;
    return false;
  }
  spec.text = text;
  return true;
}

bool load_sweep_spec(const std::filesystem::path& path, SweepSpec& spec, std::string& error,
                     long max_points) {
  std::string text;
  if (!read_bounded_file(path, "sweep spec", kMaxSweepSpecBytes, text, error)) return false;
  return parse_sweep_spec(text, path.string(), spec, error, max_points);
}

SweepPoint sweep_point(const SweepSpec& spec, long id) {
  SweepPoint point;
  point.id = id;
  std::size_t f = 0;
  while (f + 1 < spec.families.size() && spec.families[f + 1].first_id <= id) ++f;
  const SweepFamily& family = spec.families[f];
  const long local = id - family.first_id;
  point.family = static_cast<int>(f);
  point.design = local / spec.samples_per_design();
  point.sample = local % spec.samples_per_design();
  point.scenario = family.base;
  point.axis_values.assign(spec.axes.size(), std::monostate{});
  for (std::size_t slot = 0; slot < family.axes.size(); ++slot) {
    const AxisValue value = axis_value(spec, family, slot, point.design);
    const std::string& key = spec.axes[family.axes[slot]].key;
    if (const double* x = std::get_if<double>(&value)) {
      find_number(key, point.scenario)->set(point.scenario, *x);
    } else {
      find_choice(key, point.scenario)->set(point.scenario, std::get<std::string>(value));
    }
    point.axis_values[family.axes[slot]] = value;
  }
  if (spec.montecarlo) {
    const MonteCarlo& mc = *spec.montecarlo;
    // The stream depends on the sample only: every design and controller meets the same
    // perturbed plants (common random numbers), so their differences are not sampling noise.
    SweepRandom random(stream_seed(mc.seed, static_cast<std::uint64_t>(point.sample)));
    for (const std::string& name : mc.parameters) {
      const double factor = mc.distribution == Distribution::kNormal
                                ? 1.0 + mc.spread * random.normal()
                                : 1.0 + mc.spread * (2.0 * random.uniform() - 1.0);
      point.factors.push_back(factor);
      // The plant's value of the parameter (nominal, or as [plant] or an axis set it).
      point.scenario.plant.set(name, plant_json(point.scenario)[name].get<double>() * factor);
    }
    point.invalid = validate(point.scenario);
  }
  return point;
}

std::string check_points(const SweepSpec& spec,
                         const std::function<void(long checked, long to_check)>& progress) {
  // With Monte-Carlo only each design's first sample is checked: the draws are not the user's.
  const long per_design = spec.montecarlo ? spec.samples_per_design() : 1;
  long to_check = 0;
  for (const SweepFamily& family : spec.families)
    to_check += spec.montecarlo ? family.designs : family.designs * spec.samples_per_design();
  long checked = 0;
  for (const SweepFamily& family : spec.families) {
    const long count = spec.montecarlo ? family.designs : family.designs * per_design;
    for (long k = 0; k < count; ++k, ++checked) {
      if (progress && checked % 4096 == 0) progress(checked, to_check);
      const long id = family.first_id + k * per_design;
      if (std::string e = check_point(spec, id); !e.empty()) return e;
    }
  }
  if (progress) progress(checked, to_check);
  return {};
}

}  // namespace enmpc::sim
