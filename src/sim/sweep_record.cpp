#include "sweep_record.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "program_version.hpp"
#include "run_writer.hpp"
#include "sweep_folder.hpp"
#include "writers.hpp"

namespace enmpc::sim {
namespace {

using nlohmann::json;

// Fields of summary.json that are timings, kept apart from the deterministic columns.
bool is_timing(const std::string& name) {
  return name.starts_with("controller_ns");
}

// Nested objects become dotted names; lists stay JSON text.
void flatten(const json& j, const std::string& prefix,
             std::vector<std::pair<std::string, json>>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      flatten(*it, name, out);
    } else {
      out.emplace_back(name, *it);
    }
  }
}

Cell cell_of(const json& v) {
  if (v.is_number_integer()) return static_cast<std::int64_t>(v.get<std::int64_t>());
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (!std::isfinite(x)) return std::monostate{};
    return x;
  }
  if (v.is_boolean()) return std::string(v.get<bool>() ? "true" : "false");
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return std::monostate{};
  return v.dump();
}

std::set<std::string> setting_keys() {
  std::set<std::string> keys;
  const json settings = scenario_json(Scenario{});
  for (auto it = settings.begin(); it != settings.end(); ++it) keys.insert(it.key());
  return keys;
}

// summary.json's fields that are neither settings nor status: the metrics, in its order.
std::vector<std::pair<std::string, json>> metric_fields(const json& summary) {
  static const std::set<std::string> settings = setting_keys();
  json metrics = json::object();
  for (auto it = summary.begin(); it != summary.end(); ++it)
    if (!settings.contains(it.key()) && it.key() != "status" && it.key() != "failure")
      metrics[it.key()] = *it;
  std::vector<std::pair<std::string, json>> fields;
  flatten(metrics, "", fields);
  return fields;
}

}  // namespace

int SweepColumns::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i].name == name) return static_cast<int>(i);
  return -1;
}

SweepColumns sweep_columns(const SweepSpec& spec) {
  SweepColumns c;
  const auto add = [&](const std::string& name, ColumnRole role) {
    if (c.index_of(name) < 0) c.columns.push_back({name, role});
  };
  add("id", ColumnRole::kId);
  add("sample", ColumnRole::kSample);
  for (const SweepAxis& axis : spec.axes) add("axis." + axis.key, ColumnRole::kAxis);
  if (spec.montecarlo)
    for (const std::string& p : spec.montecarlo->parameters) add("mc." + p, ColumnRole::kFactor);
  for (const SweepFamily& family : spec.families) {
    std::vector<std::pair<std::string, json>> inputs;
    flatten(scenario_json(family.base), "", inputs);
    for (const auto& [name, value] : inputs) add(name, ColumnRole::kInput);
  }
  add("status", ColumnRole::kStatus);
  add("failure", ColumnRole::kStatus);
  const Scenario& any = spec.families.front().base;
  std::vector<std::string> timings;
  for (const auto& [name, value] : metric_fields(summary_json(any, SimulationResult{}, Metrics{})))
    if (value.is_number() || value.is_null()) {
      if (is_timing(name)) {
        timings.push_back(name);
      } else {
        add(name, ColumnRole::kMetric);
      }
    }
  add("wall_s", ColumnRole::kTiming);
  for (const std::string& t : timings) add(t, ColumnRole::kTiming);
  return c;
}

PointRecord point_record(const SweepSpec& spec, const SweepColumns& columns,
                         const SweepPoint& point, const SimulationResult& result,
                         const Metrics& metrics, double wall_s) {
  PointRecord record;
  record.id = point.id;
  record.cells.assign(columns.columns.size(), std::monostate{});
  const auto put = [&](const std::string& name, Cell value) {
    if (const int i = columns.index_of(name); i >= 0) record.cells[i] = std::move(value);
  };
  put("id", static_cast<std::int64_t>(point.id));
  put("sample", static_cast<std::int64_t>(point.sample));
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    const AxisValue& v = point.axis_values[a];
    if (const double* x = std::get_if<double>(&v)) put("axis." + spec.axes[a].key, *x);
    if (const std::string* s = std::get_if<std::string>(&v)) put("axis." + spec.axes[a].key, *s);
  }
  for (std::size_t p = 0; p < point.factors.size(); ++p)
    put("mc." + spec.montecarlo->parameters[p], point.factors[p]);
  std::vector<std::pair<std::string, json>> inputs;
  flatten(scenario_json(point.scenario), "", inputs);
  for (const auto& [name, value] : inputs) put(name, cell_of(value));
  if (!point.invalid.empty()) {
    put("status", std::string("invalid"));
    put("failure", point.invalid);
    return record;
  }
  put("status", std::string(result.failed ? "failed" : "ok"));
  if (result.failed) put("failure", result.failure);
  for (const auto& [name, value] : metric_fields(summary_json(point.scenario, result, metrics)))
    put(name, cell_of(value));
  put("wall_s", wall_s);
  return record;
}

PointRecord run_point(const SweepSpec& spec, const SweepColumns& columns, long id,
                      const std::string& points_dir, std::string& write_error) {
  const SweepPoint point = sweep_point(spec, id);
  if (!point.invalid.empty()) return point_record(spec, columns, point, {}, {}, 0.0);
  const auto started = std::chrono::steady_clock::now();
  SimulationResult result;
  Metrics metrics;
  if (points_dir.empty()) {
    // No sink: nothing of the trace is kept or written.
    result = simulate(point.scenario);
    metrics = compute_metrics(point.scenario, result);
  } else {
    // The trace streams into a fresh folder of this process's own, renamed into points/.
    std::filesystem::path staging;
    write_error = stage_point(points_dir, id, staging);
    if (write_error.empty()) {
      RunRecord run = simulate_into(point.scenario, staging);
      write_error = run.error;
      result = std::move(run.result);
      metrics = run.metrics;
      if (write_error.empty()) {
        write_error = publish_point(staging, points_dir, id);
      } else {
        std::error_code ignored;
        std::filesystem::remove_all(staging, ignored);
      }
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (!write_error.empty()) {
    // Not a result: the simulation may have stopped at the first row it could not write.
    SimulationResult failed;
    failed.failed = true;
    failed.failure = kOutputsNotWritten + write_error;
    PointRecord record = point_record(spec, columns, point, failed, {}, wall_s);
    for (std::size_t i = 0; i < columns.columns.size(); ++i)
      if (columns.columns[i].role == ColumnRole::kMetric) record.cells[i] = std::monostate{};
    return record;
  }
  return point_record(spec, columns, point, result, metrics, wall_s);
}

std::string sweep_hash(const SweepSpec& spec, const SweepColumns& columns) {
  json canonical;
  canonical["mode"] = static_cast<int>(spec.mode);
  canonical["samples"] = spec.samples;
  canonical["seed"] = spec.seed;
  canonical["points"] = spec.points;
  for (const SweepFamily& f : spec.families) canonical["families"].push_back(scenario_json(f.base));
  for (const SweepAxis& a : spec.axes)
    canonical["axes"].push_back({{"key", a.key},
                                 {"controller", a.controller},
                                 {"values", a.values},
                                 {"choices", a.choices},
                                 {"low", a.low},
                                 {"high", a.high},
                                 {"log", a.log}});
  if (spec.montecarlo)
    canonical["montecarlo"] = {{"samples", spec.montecarlo->samples},
                               {"seed", spec.montecarlo->seed},
                               {"normal", spec.montecarlo->distribution == Distribution::kNormal},
                               {"spread", spec.montecarlo->spread},
                               {"parameters", spec.montecarlo->parameters}};
  for (const SweepColumn& c : columns.columns) canonical["columns"].push_back(c.name);
  // Rows of two builds are never mixed in one store.
  canonical["program"] = program_version();
  // FNV-1a, 64 bits: a fingerprint to tell specs apart, not a defence against forgery.
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char ch : canonical.dump()) h = (h ^ ch) * 0x100000001b3ULL;
  return fmt::format("{:016x}", h);
}

std::vector<std::uint8_t> encode_record(const PointRecord& record) {
  json j = json::array();
  j.push_back(record.id);
  for (const Cell& c : record.cells) {
    if (const auto* i = std::get_if<std::int64_t>(&c)) {
      j.push_back({{"i", *i}});
    } else if (const auto* d = std::get_if<double>(&c)) {
      j.push_back(*d);
    } else if (const auto* s = std::get_if<std::string>(&c)) {
      j.push_back(*s);
    } else {
      j.push_back(nullptr);
    }
  }
  return json::to_cbor(j);
}

bool decode_record(const std::vector<std::uint8_t>& bytes, PointRecord& record) {
  const json j = json::from_cbor(bytes, true, false);
  if (!j.is_array() || j.empty() || !j[0].is_number_integer()) return false;
  record.id = j[0].get<long>();
  record.cells.clear();
  for (std::size_t k = 1; k < j.size(); ++k) {
    const json& v = j[k];
    if (v.is_object()) {
      record.cells.push_back(v["i"].get<std::int64_t>());
    } else if (v.is_number()) {
      record.cells.push_back(v.get<double>());
    } else if (v.is_string()) {
      record.cells.push_back(v.get<std::string>());
    } else {
      record.cells.push_back(std::monostate{});
    }
  }
  return true;
}

}  // namespace enmpc::sim
