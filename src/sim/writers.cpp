#include "writers.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <system_error>

#include <fmt/format.h>

#include "lmpc_settings.hpp"
#include "plugin_registry.hpp"

namespace enmpc::sim {

nlohmann::json parameters_json(const LimParameters<double>& p) {
  return {{"Rs", p.Rs}, {"Rr", p.Rr},         {"Ls", p.Ls},   {"Lr", p.Lr},
          {"Lm", p.Lm}, {"h", p.h},           {"M", p.M},     {"D", p.D},
          {"np", p.np}, {"sigma", p.sigma()}, {"Tr", p.Tr()}, {"kf", p.kf()}};
}

namespace {

nlohmann::json breakpoints_json(const std::vector<Breakpoint>& points) {
  nlohmann::json list = nlohmann::json::array();
  for (const Breakpoint& b : points) list.push_back({b.t, b.value});
  return list;
}

const char* force_limit_name(DtcForceLimit limit) {
  return limit == DtcForceLimit::kReference ? "reference" : "mean";
}

}  // namespace

nlohmann::json controller_json(const Scenario& s) {
  switch (s.controller_kind) {
    case ControllerKind::kDtc:
      return {{"type", "dtc"},
              {"Ts", s.dtc.Ts},
              {"flux_reference", s.dtc.flux_reference},
              {"flux_band", s.dtc.flux_band},
              {"force_band", s.dtc.force_band},
              {"speed_kp", s.dtc.speed_kp},
              {"speed_ki", s.dtc.speed_ki},
              {"force_max", s.dtc.force_max},
              {"force_limit", force_limit_name(s.dtc.force_limit)},
              {"model", parameters_json(s.dtc.model)}};
    case ControllerKind::kFoc:
      return {{"type", "foc"},
              {"carrier_frequency", s.foc.carrier_frequency},
              {"rotor_flux_reference", s.foc.rotor_flux_reference},
              {"speed_kp", s.foc.speed_kp},
              {"speed_ki", s.foc.speed_ki},
              {"force_max", s.foc.force_max},
              {"current_kp", s.foc.current_kp},
              {"current_ki", s.foc.current_ki},
              {"current_limit", s.foc.current_max},
              {"decoupling", s.foc.decoupling},
              {"model", parameters_json(s.foc.model)}};
    case ControllerKind::kLmpc:
      return lmpc_json(s.lmpc);
    case ControllerKind::kEnmpc:
      break;
  }
  const EnmpcParams<double>& c = s.controller;
  nlohmann::json steps = nlohmann::json::array();
  for (int j = 0; j < c.prediction_steps; ++j) steps.push_back(c.step_multiples[j]);
  nlohmann::json weights = nlohmann::json::array();
  for (int j = 0; j < c.control_horizon; ++j) weights.push_back(c.P[j]);
  // The settings of both objectives, then those of the objective the run uses.
  nlohmann::json j = {
      {"type", "enmpc"},
      {"Ts", c.Ts},
      {"Nu", c.control_horizon},
      {"prediction_step_periods", steps},
      {"prediction_interval_periods", c.horizon_periods()},
      {"Q", c.Q},
      {"P", weights},
      {"load_knowledge", c.load_knowledge == LoadKnowledge::kMeasured ? "measured" : "none"},
      {"reference_preview", c.reference_preview},
      {"computation_delay_periods", c.computation_delay},
      {"node_budget", c.node_budget ? static_cast<double>(*c.node_budget) : 0.0},
      {"formulation", c.tradeoff() ? "tradeoff" : "paper"},
      {"current_weight", s.current_weight},
      {"flux_source", s.flux_source == FluxSource::kTrue ? "true" : "estimated"},
      {"model", parameters_json(s.controller_model)}};
  if (const PaperObjective<double>* o = c.paper_objective()) {
    j["Pi"] = o->Pi;
    j["K"] = o->K;
    j["integral_limit"] = o->integral_limit;
  }
  if (const TradeoffObjective<double>* o = c.tradeoff_objective()) {
    j["flux_weight"] = o->flux_weight;
    j["flux_reference"] = o->flux_reference;
    j["load_observer_time"] = o->load_observer_time;
    j["offset_time"] = o->offset_time;
  }
  return j;
}

nlohmann::json scenario_json(const Scenario& s) {
  nlohmann::json controller = controller_json(s);
  controller["flux_estimator"] = flux_estimator_name(s.flux_estimator);
  controller["flux_crossover"] = s.flux_crossover;
  // Written for float runs only, so the summaries of double runs stay what they were.
  if (s.controller_kind == ControllerKind::kEnmpc &&
      s.controller_precision == ControllerPrecision::kFloat)
    controller["precision"] = "float";
  return {
      {"name", s.name},
      {"label", s.label},
      {"plant", parameters_json(s.plant)},
      {"vdc", s.vdc},
      {"machine", machine_json(s)},
      {"converter", converter_json(s)},
      {"limits", {{"flux_max", s.controller.flux_max}, {"current_max", s.controller.current_max}}},
      {"controller", controller},
      {"reference_breakpoints", breakpoints_json(s.reference.points())},
      {"load", {{"initial", s.load.initial()}, {"steps", breakpoints_json(s.load.steps())}}},
      {"duration", s.duration},
      {"plant_substeps", s.plant_substeps},
      {"settle_band", s.settle_band},
      {"settle_window", s.settle_window},
  };
}

nlohmann::json summary_json(const Scenario& scenario, const SimulationResult& result,
                            const Metrics& m) {
  nlohmann::json j = scenario_json(scenario);
  j["status"] = result.failed ? "failed" : "ok";
  j["tracking"] = m.tracking;
  if (result.failed) j["failure"] = result.failure;
  j["simulated_time"] = m.simulated_time;
  j["transitions_per_s"] = m.transitions_per_s;
  j["state_changes_per_s"] = m.state_changes_per_s;
  j["device_switching_hz"] = m.device_switching_hz;
  j["rms_speed_error"] = m.rms_speed_error;
  j["max_speed_error"] = m.max_speed_error;
  j["error_evaluation_start"] = m.evaluation_start;
  j["settling_time_start"] = m.settling_time_start;
  j["settling_time_load"] = m.settling_time_load;
  j["ripple_rms"] = m.ripple_rms;
  j["load_dip"] = m.load_dip;
  j["load_recovery_time"] = m.load_recovery_time;
  // NaN when the window holds no period: nlohmann::json writes it as null.
  j["rms_speed_error_continuous"] = m.rms_speed_error_continuous;
  j["ripple_rms_continuous"] = m.ripple_rms_continuous;
  j["load_dip_continuous"] = m.load_dip_continuous;
  j["rms_current"] = m.rms_current;
  j["max_flux"] = m.max_flux;
  j["max_current"] = m.max_current;
  j["max_flux_estimate_error"] = m.max_flux_estimate_error;
  j["constraint_violations"] = m.constraint_violations;
  j["infeasible_steps"] = m.infeasible_steps;
  j["fault_steps"] = m.fault_steps;
  j["budget_exhausted_steps"] = m.budget_exhausted_steps;
  j["solver_failures"] = m.solver_failures;
  j["nodes_per_step"] = m.nodes_per_step;
  // The only field that differs between identical runs: the wall time of controller steps.
  j["controller_ns"] = {{"mean", m.controller_ns.mean_ns},
                        {"p50", m.controller_ns.p50_ns},
                        {"p99", m.controller_ns.p99_ns},
                        {"max", m.controller_ns.max_ns}};
  return j;
}

std::string write_summary(const std::filesystem::path& dir, const Scenario& run,
                          const SimulationResult& result, const Metrics& metrics) {
  return write_file_atomically(dir / "summary.json",
                               summary_json(run, result, metrics).dump(2) + "\n");
}

std::string folder_name(const std::string& label) {
  std::string name;
  for (char c : label) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      name += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (!name.empty() && name.back() != '-') {
      name += '-';
    }
  }
  while (!name.empty() && name.back() == '-') name.pop_back();
  return name.empty() ? "run" : name;
}

std::string write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::path temporary = path;
  temporary += ".partial";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) return fmt::format("cannot write {}", temporary.string());
    out << text;
    out.flush();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      return fmt::format("cannot write {}", temporary.string());
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error)
    return fmt::format("cannot rename {} to {}: {}", temporary.string(), path.string(),
                       error.message());
  return {};
}

}  // namespace enmpc::sim
