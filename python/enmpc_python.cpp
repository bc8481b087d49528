// The Python module `enmpc` (pybind11): enmpc.run() simulates a scenario and returns, for each
// of its controllers, a list entry with the summary (the summary.json of `enmpc run`, as a dict)
// and the trace (NumPy arrays), with no file written; enmpc.Controller wraps the C interface
// (include/enmpc/enmpc.h) for closed loops written in Python; enmpc.Plant gives such loops the
// scenario's own closed loop. Bad input raises ValueError with the one-line message the CLI prints.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "enmpc/enmpc.h"
#include "enmpc/inverter/switch_state.hpp"
#include "motor_params.hpp"
#include "sim/column_trace.hpp"
#include "sim/external_loop.hpp"
#include "sim/metrics.hpp"
#include "sim/one_line.hpp"
#include "sim/overrides.hpp"
#include "sim/plugin_registry.hpp"
#include "sim/scenario_file.hpp"
#include "sim/settings.hpp"
#include "sim/simulation.hpp"
#include "sim/writers.hpp"

namespace py = pybind11;
using namespace enmpc;

namespace {

[[noreturn]] void fail(const std::string& message) {
  throw py::value_error(sim::one_line(message));
}

// Nesting deeper than any scenario file has (a table in a list in a table...): a cyclic or
// absurdly deep dict is refused before it can exhaust the stack.
constexpr int kMaxDictDepth = 16;

// A Python value as TOML (dicts become tables; lists arrays).
void put(toml::table& table, const std::string& key, const py::handle& value, int depth);

void check_depth(int depth) {
  if (depth > kMaxDictDepth)
    fail(fmt::format("scenario dict: nested more than {} levels deep (or it contains itself)",
                     kMaxDictDepth));
}

toml::array to_array(const py::handle& list, int depth) {
  check_depth(depth);
  toml::array array;
  for (const py::handle item : list) {
    if (py::isinstance<py::bool_>(item))
      array.push_back(item.cast<bool>());
    else if (py::isinstance<py::int_>(item))
      array.push_back(item.cast<long long>());
    else if (py::isinstance<py::float_>(item))
      array.push_back(item.cast<double>());
    else if (py::isinstance<py::str>(item))
      array.push_back(item.cast<std::string>());
    else if (py::isinstance<py::dict>(item)) {
      toml::table t;
      for (const auto& kv : item.cast<py::dict>()) put(t, py::str(kv.first), kv.second, depth + 1);
      array.push_back(std::move(t));
    } else if (py::isinstance<py::list>(item) || py::isinstance<py::tuple>(item)) {
      array.push_back(to_array(item, depth + 1));
    } else {
      fail(fmt::format("scenario dict: unsupported value {}", std::string(py::repr(item))));
    }
  }
  return array;
}

void put(toml::table& table, const std::string& key, const py::handle& value, int depth) {
  check_depth(depth);
  if (py::isinstance<py::bool_>(value))
    table.insert_or_assign(key, value.cast<bool>());
  else if (py::isinstance<py::int_>(value))
    table.insert_or_assign(key, value.cast<long long>());
  else if (py::isinstance<py::float_>(value))
    table.insert_or_assign(key, value.cast<double>());
  else if (py::isinstance<py::str>(value))
    table.insert_or_assign(key, value.cast<std::string>());
  else if (py::isinstance<py::dict>(value)) {
    toml::table t;
    for (const auto& kv : value.cast<py::dict>()) put(t, py::str(kv.first), kv.second, depth + 1);
    table.insert_or_assign(key, std::move(t));
  } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    table.insert_or_assign(key, to_array(value, depth + 1));
  } else {
    fail(fmt::format("scenario dict: {}: unsupported value {}", key, std::string(py::repr(value))));
  }
}

// A scenario from None (the paper's high-speed experiment), a path, TOML text or a dict.
sim::ScenarioFile scenario_from(const py::object& scenario) {
  sim::ScenarioFile file;
  std::string error;
  if (scenario.is_none()) {
    file.name = "run";
    file.title = "ENMPC, the paper's high-speed experiment unless flags say otherwise";
    file.runs.push_back(sim::Scenario{});
    file.runs.back().name = "run";
    return file;
  }
  if (py::isinstance<py::dict>(scenario)) {
    toml::table table;
    for (const auto& kv : scenario.cast<py::dict>()) put(table, py::str(kv.first), kv.second, 1);
    std::ostringstream text;
    text << table;
    if (!sim::parse_scenario(text.str(), "<dict>", file, error)) fail(error);
    return file;
  }
  const py::module_ os = py::module_::import("os");
  if (py::isinstance(scenario, os.attr("PathLike"))) {
    const std::string path = py::str(os.attr("fspath")(scenario));
    if (!sim::load_scenario_file(path, file, error)) fail(error);
    return file;
  }
  if (!py::isinstance<py::str>(scenario))
    fail("scenario must be None, a path, TOML text or a dict");
  const std::string text = scenario.cast<std::string>();
  // One line without '=' is a path; anything else is TOML.
  if (text.find('=') == std::string::npos && text.find('\n') == std::string::npos) {
    if (!sim::load_scenario_file(text, file, error)) fail(error);
  } else if (!sim::parse_scenario(text, "<string>", file, error)) {
    fail(error);
  }
  return file;
}

// "ramp_time" -> "--ramp-time".
std::string flag_of(const std::string& name) {
  std::string flag = "--" + name;
  for (char& c : flag)
    if (c == '_') c = '-';
  return flag;
}

// A keyword's value as the command line would give it: a number as its shortest exact text, a
// list of numbers separated by commas, a bool as true/false, a string as it is.
std::string text_of(const std::string& what, const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value))
    return fmt::format("{}", value.cast<double>());
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    std::string text;
    for (const py::handle item : value) {
      if (!(py::isinstance<py::int_>(item) || py::isinstance<py::float_>(item)) ||
          py::isinstance<py::bool_>(item))
        fail(fmt::format("{}: a list holds numbers only (got {})", what,
                         std::string(py::repr(item))));
      text += fmt::format("{}{}", text.empty() ? "" : ",", item.cast<double>());
    }
    return text;
  }
  fail(fmt::format("{}: unsupported value {}", what, std::string(py::repr(value))));
}

// Applies keyword overrides as the CLI applies its flags (the same checks and messages):
// `settings` is a dict of any keys of a scenario file ({"controller.node_budget": 4000}), the
// other keywords are `enmpc run` flags without the dashes.
void apply(sim::ScenarioFile& file, const py::kwargs& overrides) {
  // As the CLI: the machine and the converter first (they set the units and the experiment the
  // other keywords override), then the ENMPC objective (whose settings the others may give).
  std::vector<std::pair<std::string, py::handle>> ordered;
  for (const char* first : {"machine", "converter", "formulation"})
    if (overrides.contains(first)) ordered.emplace_back(first, overrides[first]);
  for (const auto& kv : overrides) {
    const std::string name = py::str(kv.first);
    if (name != "machine" && name != "converter" && name != "formulation")
      ordered.emplace_back(name, kv.second);
  }
  std::vector<std::pair<std::string, std::string>> keys;
  for (const auto& kv : ordered) {
    const std::string& name = kv.first;
    if (name == "settings") {
      if (!py::isinstance<py::dict>(kv.second))
        fail("settings must be a dict of scenario keys, e.g. {\"controller.node_budget\": 4000}");
      for (const auto& setting : kv.second.cast<py::dict>()) {
        const std::string key = py::str(setting.first);
        keys.emplace_back(key, text_of("settings." + key, setting.second));
      }
      continue;
    }
    const std::string flag = flag_of(name);
    if (sim::numbers_with_flag(flag).empty() && sim::choices_with_flag(flag).empty())
      fail(
          fmt::format("unknown override {}: use the name of an `enmpc run` flag without the "
                      "dashes, '-' written '_' (e.g. speed=0.1, nu=2), or settings={{KEY: "
                      "VALUE}} for any key of a scenario file",
                      name));
    if (!sim::numbers_with_flag(flag).empty() &&
        (py::isinstance<py::bool_>(kv.second) ||
         !(py::isinstance<py::int_>(kv.second) || py::isinstance<py::float_>(kv.second) ||
           py::isinstance<py::list>(kv.second) || py::isinstance<py::tuple>(kv.second))))
      fail(fmt::format("{} must be a number (got {})", flag, std::string(py::repr(kv.second))));
    if (std::string e = sim::apply_flag(file.runs, flag, text_of(flag, kv.second)); !e.empty())
      fail(e);
  }
  for (const auto& [key, text] : keys)
    if (std::string e = sim::apply_setting_text(file.runs, key, text, "settings." + key);
        !e.empty())
      fail(e);
  for (const sim::Scenario& run : file.runs)
    if (std::string e = sim::validate(run); !e.empty()) fail(e);
}

// The trace as NumPy arrays, one per column of sim::ColumnTraceSink, handed over without a copy.
py::dict arrays_of(sim::ColumnTraceSink& trace) {
  py::dict arrays;
  const std::vector<const char*> names = trace.names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto* column = new std::vector<double>(trace.take(i));
    py::capsule owner(column, [](void* p) { delete static_cast<std::vector<double>*>(p); });
    arrays[names[i]] =
        py::array_t<double>(static_cast<py::ssize_t>(column->size()), column->data(), owner);
  }
  return arrays;
}

// One entry per controller, in the scenario's order, also for one controller: one return type.
py::list run(const py::object& scenario, const py::kwargs& overrides) {
  sim::ScenarioFile file = scenario_from(scenario);
  apply(file, overrides);
  const py::module_ json = py::module_::import("json");
  py::list results;
  for (const sim::Scenario& s : file.runs) {
    sim::SimulationResult result;
    sim::ColumnTraceSink trace(1, sim::has_neutral_point(s));
    {
      py::gil_scoped_release release;
      result = sim::simulate(s, &trace);
    }
    const sim::Metrics metrics = sim::compute_metrics(s, result);
    py::dict out;
    out["label"] = s.label;
    out["summary"] = json.attr("loads")(sim::summary_json(s, result, metrics).dump());
    out["trace"] = arrays_of(trace);
    results.append(out);
  }
  return results;
}

// --- Controller: the C interface ---------------------------------------------------------

enmpc_real number(const py::dict& d, const char* key, enmpc_real fallback) {
  return d.contains(key) ? d[key].cast<enmpc_real>() : fallback;
}

class Controller {
 public:
  explicit Controller(const py::dict& given) : memory_(enmpc_memory_size()) {
    enmpc_init(memory_.data(), memory_.size(), &c_);
    enmpc_params p;
    enmpc_default_params(&p);
    static const char* const known[] = {"model",
                                        "vdc",
                                        "Ts",
                                        "control_horizon",
                                        "prediction_steps",
                                        "step_multiples",
                                        "Q",
                                        "Pi",
                                        "K",
                                        "P",
                                        "integral_limit",
                                        "flux_max",
                                        "current_max",
                                        "load_measured",
                                        "reference_preview",
                                        "computation_delay",
                                        "node_budget",
                                        "flux_source",
                                        "formulation",
                                        "flux_weight",
                                        "flux_reference",
                                        "load_observer_time",
                                        "offset_time",
                                        "current_weight"};
    for (const auto& kv : given) {
      const std::string key = py::str(kv.first);
      bool ok = false;
      for (const char* k : known) ok |= key == k;
      if (!ok) fail(fmt::format("params.{}: unknown parameter", key));
    }
    if (given.contains("model"))
      p.model = enmpc_python::motor_from(given["model"].cast<py::dict>(), p.model);
    p.vdc = number(given, "vdc", p.vdc);
    p.Ts = number(given, "Ts", p.Ts);
    if (given.contains("control_horizon")) p.control_horizon = given["control_horizon"].cast<int>();
    if (given.contains("formulation")) {
      const std::string f = py::str(given["formulation"]);
      if (f != "paper" && f != "tradeoff")
        fail(fmt::format("params.formulation: must be \"paper\" or \"tradeoff\" (got {})", f));
      p.formulation = f == "tradeoff" ? ENMPC_FORMULATION_TRADEOFF : ENMPC_FORMULATION_PAPER;
    }
    // The settings of the other objective are refused, as the settings table refuses them.
    const bool tradeoff = p.formulation == ENMPC_FORMULATION_TRADEOFF;
    const std::vector<const char*> other_objective =
        tradeoff ? std::vector<const char*>{"Pi", "K", "integral_limit"}
                 : std::vector<const char*>{"flux_weight", "flux_reference", "load_observer_time",
                                            "offset_time"};
    for (const char* key : other_objective)
      if (given.contains(key))
        fail(
            fmt::format("params.{}: a setting of the {} formulation (formulation = \"{}\"); this "
                        "controller's formulation is {}",
                        key, tradeoff ? "paper" : "tradeoff", tradeoff ? "paper" : "tradeoff",
                        tradeoff ? "tradeoff" : "paper"));
    // The default schedule of the horizon, formulation and Ts, unless one is given.
    enmpc_default_schedule(&p);
    if (given.contains("prediction_steps") &&
        (!given.contains("step_multiples") ||
         given["prediction_steps"].cast<std::size_t>() != py::len(given["step_multiples"])))
      fail("params.prediction_steps: it is the length of step_multiples; give step_multiples");
    if (given.contains("step_multiples")) {
      const auto steps = given["step_multiples"].cast<std::vector<int>>();
      if (steps.size() > ENMPC_MAX_PREDICTION_STEPS)
        fail("params.step_multiples: at most 16 prediction steps");
      p.prediction_steps = static_cast<int>(steps.size());
      for (std::size_t j = 0; j < ENMPC_MAX_PREDICTION_STEPS; ++j)
        p.step_multiples[j] =
            j < steps.size() ? static_cast<uint8_t>(std::clamp(steps[j], 0, 255)) : 0;
    }
    p.Q = number(given, "Q", p.Q);
    p.Pi = number(given, "Pi", p.Pi);
    p.K = number(given, "K", p.K);
    if (given.contains("P")) {
      const py::object P = given["P"];
      if (py::isinstance<py::float_>(P) || py::isinstance<py::int_>(P)) {
        for (auto& x : p.P) x = P.cast<double>();
      } else {
        const auto list = P.cast<std::vector<double>>();
        for (std::size_t j = 0; j < list.size() && j < ENMPC_MAX_CONTROL_HORIZON; ++j)
          p.P[j] = list[j];
      }
    }
    p.integral_limit = number(given, "integral_limit", p.integral_limit);
    p.flux_max = number(given, "flux_max", p.flux_max);
    p.current_max = number(given, "current_max", p.current_max);
    if (given.contains("load_measured")) p.load_measured = given["load_measured"].cast<bool>();
    if (given.contains("reference_preview"))
      p.reference_preview = given["reference_preview"].cast<bool>();
    if (given.contains("computation_delay"))
      p.computation_delay = given["computation_delay"].cast<int>();
    if (given.contains("node_budget")) p.node_budget = given["node_budget"].cast<uint32_t>();
    if (given.contains("flux_source")) {
      const std::string s = py::str(given["flux_source"]);
      if (s != "estimated" && s != "given")
        fail(fmt::format("params.flux_source: must be \"estimated\" or \"given\" (got {})", s));
      p.flux_source = s == "given" ? ENMPC_FLUX_GIVEN : ENMPC_FLUX_ESTIMATED;
    }
    p.flux_weight = number(given, "flux_weight", p.flux_weight);
    p.flux_reference = number(given, "flux_reference", p.flux_reference);
    p.load_observer_time = number(given, "load_observer_time", p.load_observer_time);
    p.offset_time = number(given, "offset_time", p.offset_time);
    p.current_weight = number(given, "current_weight", p.current_weight);
    if (enmpc_configure(c_, &p) != ENMPC_OK) fail(enmpc_message(c_));
    params_ = p;
  }

  std::vector<int> reference_times() const {
    std::vector<int> times;
    for (int i = 0; i < enmpc_reference_count(c_); ++i)
      times.push_back(enmpc_reference_time(c_, i));
    return times;
  }

  py::dict step(double i_alpha, double i_beta, double v, const py::object& w, double lambda_alpha,
                double lambda_beta, double load_force) {
    enmpc_measurements m{i_alpha, i_beta, v, lambda_alpha, lambda_beta, load_force, {}};
    const int count = enmpc_reference_count(c_);
    if (py::isinstance<py::float_>(w) || py::isinstance<py::int_>(w)) {
      for (int i = 0; i < count; ++i) m.w[i] = w.cast<double>();
    } else {
      const auto list = w.cast<std::vector<double>>();
      if (static_cast<int>(list.size()) != count)
        fail(fmt::format("w: give one speed or {} speeds, at k + reference_times periods (got {})",
                         count, list.size()));
      for (int i = 0; i < count; ++i) m.w[i] = list[i];
    }
    enmpc_decision d;
    enmpc_step(c_, &m, &d);
    py::dict out;
    out["switch_state"] = int(d.switch_state);
    out["legs"] = py::make_tuple(int(d.legs[0]), int(d.legs[1]), int(d.legs[2]));
    out["cost"] = double(d.cost);
    out["nodes"] = d.nodes;
    out["limits_hit"] = bool(d.limits_hit);
    out["budget_exhausted"] = bool(d.budget_exhausted);
    out["fault"] = bool(d.fault);
    return out;
  }

  void reset(int previous, double integral_error) {
    if (previous < 0 || previous > 7) fail("previous: a switch state index 0..7");
    if (enmpc_reset(c_, static_cast<uint8_t>(previous), integral_error) != ENMPC_OK)
      fail(enmpc_message(c_));
  }

  double Ts() const { return params_.Ts; }
  int control_horizon() const { return params_.control_horizon; }

 private:
  std::vector<unsigned char> memory_;  // caller-provided memory of the C interface
  enmpc_controller* c_ = nullptr;
  enmpc_params params_{};
};

// --- Plant: the scenario's closed loop, driven from Python ----------------------------

class PlantLoop {
 public:
  explicit PlantLoop(const py::object& scenario, const py::kwargs& overrides) {
    sim::ScenarioFile file = scenario_from(scenario);
    apply(file, overrides);
    if (file.runs.size() != 1)
      fail(
          fmt::format("Plant takes a scenario with one controller (its period is the loop's); "
                      "this one has {}",
                      file.runs.size()));
    scenario_ = file.runs.front();
    loop_ = sim::make_external_loop(scenario_);
  }
  py::dict state() const {
    py::dict d;
    for (const auto& [name, value] : loop_->state()) d[py::str(name)] = value;
    return d;
  }
  // Holds switch state u over one period as the simulator does, under the scenario's load;
  // False once the plant became non-finite or diverged.
  bool advance(int u) {
    if (u < 0 || u >= loop_->switch_states())
      fail(fmt::format("switch_state: an index 0..{} of the converter's switch states",
                       loop_->switch_states() - 1));
    return loop_->advance(u).empty();
  }
  double reference(double t) const { return scenario_.reference(t); }
  double load(double t) const { return scenario_.load(t); }
  double time() const { return loop_->time(); }
  double Ts() const { return loop_->period(); }
  long steps() const { return sim::step_count(scenario_); }

 private:
  sim::Scenario scenario_;
  std::unique_ptr<sim::ExternalLoop> loop_;
};

}  // namespace

// python/fcs_mpc_python.cpp
void bind_fcs_mpc(py::module_& m);

PYBIND11_MODULE(enmpc, m) {
  // pybind11 looks NumPy's C API up once, in a function-local static whose initializer imports
  // numpy.core.multiarray (npy_api::get, pybind11/numpy.h). Reached first by two threads of
  // run(), the import gives up the GIL inside the static's guard while the other thread, holding
  // the GIL, waits on the guard: a deadlock. Module import is single-threaded: look it up here.
  // (Without NumPy the module still imports; run() raises then.)
  try {
    py::detail::npy_api::get();
  } catch (const py::error_already_set&) {
  }
  m.doc() =
      "Speed control of linear induction motors by enumerative nonlinear MPC (Thomas & Hansson).\n"
      "run() simulates a scenario; Controller, FcsMpc and Plant build closed loops in Python.";
  // The version of CMakeLists.txt's project(), the number `enmpc --version` prints.
  m.attr("__version__") = ENMPC_VERSION;
  m.def("run", &run, py::arg("scenario") = py::none(),
        R"(Simulate a scenario as `enmpc run` does, without writing files.

scenario: None (the paper's 2 m/s experiment), a path to a scenario file, TOML text, or a
dict with the keys of a scenario file. Keyword overrides are `enmpc run` flags without the
dashes ('-' written '_'), and settings={KEY: VALUE} sets any key of a scenario file:
run(None, speed=0.1, nu=2, precision="float", settings={"controller.node_budget": 4000}).

Returns a list with one {"label", "summary", "trace"} per controller of the scenario, in its
order (one entry for one controller: enmpc.run()[0]). summary is the dict of summary.json,
trace a dict of NumPy arrays (t, w, v, i_alpha, i_beta, lambda_alpha, lambda_beta,
lambda_alpha_est, lambda_beta_est, u1, u2, u3, F_e, F_L, transitions; v_np with a neutral
point), one entry per control step, named as trace.csv's columns. Raises ValueError with the
CLI's message.)");

  py::class_<Controller>(m, "Controller", R"(ENMPC through the C interface (include/enmpc/enmpc.h).

params: a dict of enmpc_params fields; missing ones take the paper's values (Section IV-A,
Table 2): model (dict of Rs, Rr, Ls, Lr, Lm, h, M, D, np), vdc, Ts, control_horizon,
step_multiples (default: the schedule of the horizon, formulation and Ts), Q, P, flux_max,
current_max, load_measured,
reference_preview, computation_delay, node_budget (0 = exact), flux_source ("estimated":
built-in eq 15 estimator, or "given"), formulation ("paper": objective 13, or "tradeoff"),
Pi, K, integral_limit (with "paper" only), flux_weight, flux_reference, load_observer_time,
offset_time (with "tradeoff" only: the other formulation's keys are refused), current_weight
(Q_i, both). Raises ValueError naming
the bad field.)")
      .def(py::init<const py::dict&>(), py::arg("params") = py::dict())
      .def("step", &Controller::step, py::arg("i_alpha"), py::arg("i_beta"), py::arg("v"),
           py::arg("w"), py::arg("lambda_alpha") = 0.0, py::arg("lambda_beta") = 0.0,
           py::arg("load_force") = 0.0,
           R"(One sampling instant: measured currents [A] and speed [m/s], reference w [m/s] (one
value, or one per entry of reference_times), flux [Wb] if flux_source is "given", load [N] if
load_measured. Returns a dict: switch_state (index into U, eq 10), legs, cost, nodes,
limits_hit, budget_exhausted, fault. A non-finite current or one beyond 10 x current_max is a
sensor fault for that step (fault = True); the estimator skips it and bridges the gap.)")
      .def("reset", &Controller::reset, py::arg("previous") = 6, py::arg("integral_error") = 0.0,
           "Restart from switch state `previous` (0..7) and integrated error E (finite); "
           "ValueError otherwise.")
      .def_property_readonly("reference_times", &Controller::reference_times,
                             "Periods after k at which step() wants the reference w.")
      .def_property_readonly("Ts", &Controller::Ts, "Sampling period [s].")
      .def_property_readonly("control_horizon", &Controller::control_horizon, "Nu.");

  bind_fcs_mpc(m);

  py::class_<PlantLoop>(m, "Plant", R"(A scenario's closed loop (the one `enmpc run` steps: its
machine, converter, sub-steps, reference, load and limits) for a controller written in Python;
the same arguments as run(), one controller (its period is the loop's).)")
      .def(py::init<const py::object&, const py::kwargs&>(), py::arg("scenario") = py::none())
      .def_property_readonly("state", &PlantLoop::state,
                             "True plant state by name, in the machine's units: the LIM's "
                             "i_alpha, i_beta [A], lambda_alpha, lambda_beta [Wb] (secondary "
                             "flux), v [m/s]; the induction machine's i_alpha, i_beta, "
                             "lambda_alpha, lambda_beta (rotor flux), omega_m [rad/s]; the "
                             "PMSM's i_d, i_q [A], omega_m [rad/s], theta_e [rad]; the NPC's "
                             "v_np [V].")
      .def("advance", &PlantLoop::advance, py::arg("switch_state"),
           "Hold a switch state (an index of the converter's states) over one period under the "
           "scenario's load; False once the plant became non-finite or diverged.")
      .def("reference", &PlantLoop::reference, py::arg("t"), "Speed reference w(t).")
      .def("load", &PlantLoop::load, py::arg("t"), "Load F_L(t) [N] or torque [N m].")
      .def_property_readonly("time", &PlantLoop::time, "Start of the next period [s].")
      .def_property_readonly("Ts", &PlantLoop::Ts, "Control period [s].")
      .def_property_readonly("steps", &PlantLoop::steps, "Control periods in the scenario.");
}
