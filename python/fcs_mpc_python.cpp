// enmpc.FcsMpc: the long-horizon current FCS-MPC through its C interface
// (include/enmpc/fcs_mpc.h), for closed loops written in Python (docs/fcs_mpc.md).

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include <fmt/format.h>

#include "enmpc/fcs_mpc.h"
#include "motor_params.hpp"

namespace py = pybind11;

namespace {

[[noreturn]] void refuse(const std::string& message) {
  throw py::value_error(message);
}

using enmpc_python::dict_number;
double number(const py::dict& d, const char* key, double fallback) {
  return dict_number(d, key, fallback);
}
int integer(const py::dict& d, const char* key, int fallback) {
  return d.contains(key) ? d[key].cast<int>() : fallback;
}

class FcsMpcController {
 public:
  explicit FcsMpcController(const py::dict& given) : memory_(enmpc_fcs_mpc_memory_size()) {
    enmpc_fcs_mpc_init(memory_.data(), memory_.size(), &c_);
    enmpc_fcs_mpc_params p;
    enmpc_fcs_mpc_default_params(&p);
    static const char* const known[] = {"model",
                                        "vdc",
                                        "Ts",
                                        "horizon",
                                        "long_steps",
                                        "long_step_periods",
                                        "switching_weight",
                                        "prediction_substeps",
                                        "flux_reference",
                                        "speed_kp",
                                        "speed_ki",
                                        "force_max",
                                        "current_max",
                                        "node_budget",
                                        "computation_delay",
                                        "flux_source"};
    for (const auto& kv : given) {
      const std::string key = py::str(kv.first);
      bool ok = false;
      for (const char* k : known) ok |= key == k;
      if (!ok) refuse(fmt::format("params.{}: unknown parameter", key));
    }
    if (given.contains("model"))
      p.model = enmpc_python::motor_from(given["model"].cast<py::dict>(), p.model);
    p.vdc = number(given, "vdc", p.vdc);
    p.Ts = number(given, "Ts", p.Ts);
    p.horizon = integer(given, "horizon", p.horizon);
    p.long_steps = integer(given, "long_steps", p.long_steps);
    p.long_step_periods = integer(given, "long_step_periods", p.long_step_periods);
    p.switching_weight = number(given, "switching_weight", p.switching_weight);
    p.prediction_substeps = integer(given, "prediction_substeps", p.prediction_substeps);
    p.flux_reference = number(given, "flux_reference", p.flux_reference);
    p.speed_kp = number(given, "speed_kp", p.speed_kp);
    p.speed_ki = number(given, "speed_ki", p.speed_ki);
    p.force_max = number(given, "force_max", p.force_max);
    p.current_max = number(given, "current_max", p.current_max);
    if (given.contains("node_budget")) {
      const long budget = given["node_budget"].cast<long>();
      if (budget < 0) refuse("params.node_budget: must be >= 0 (0 = exact)");
      p.node_budget = static_cast<uint32_t>(budget);
    }
    p.computation_delay = integer(given, "computation_delay", p.computation_delay);
    if (given.contains("flux_source")) {
      const std::string f = py::str(given["flux_source"]);
      if (f != "estimated" && f != "given")
        refuse(fmt::format("params.flux_source: must be \"estimated\" or \"given\" (got {})", f));
      p.flux_source = f == "given" ? ENMPC_FLUX_GIVEN : ENMPC_FLUX_ESTIMATED;
    }
    if (enmpc_fcs_mpc_configure(c_, &p) != ENMPC_OK) refuse(enmpc_fcs_mpc_message(c_));
    Ts_ = p.Ts;
    horizon_ = p.horizon;
  }

  py::dict step(double i_alpha, double i_beta, double v, double w, double lambda_alpha,
                double lambda_beta) {
    const enmpc_fcs_mpc_measurements m{i_alpha, i_beta, v, lambda_alpha, lambda_beta, w};
    enmpc_fcs_mpc_decision d{};
    enmpc_fcs_mpc_step(c_, &m, &d);
    py::dict out;
    out["switch_state"] = int(d.switch_state);
    out["legs"] = py::make_tuple(int(d.legs[0]), int(d.legs[1]), int(d.legs[2]));
    out["cost"] = double(d.cost);
    out["nodes"] = d.nodes;
    out["force_reference"] = double(d.force_reference);
    out["id_reference"] = double(d.id_reference);
    out["iq_reference"] = double(d.iq_reference);
    out["budget_exhausted"] = d.budget_exhausted != 0;
    out["fault"] = d.fault != 0;
    return out;
  }
  void reset() { enmpc_fcs_mpc_reset(c_); }
  double Ts() const { return Ts_; }
  int horizon() const { return horizon_; }

 private:
  std::vector<unsigned char> memory_;
  enmpc_fcs_mpc* c_ = nullptr;
  double Ts_ = 0;
  int horizon_ = 0;
};

}  // namespace

void bind_fcs_mpc(py::module_& m) {
  py::class_<FcsMpcController>(m, "FcsMpc",
                               R"(The long-horizon current FCS-MPC through its C interface
(include/enmpc/fcs_mpc.h, docs/fcs_mpc.md). params: a dict of enmpc_fcs_mpc_params fields;
missing ones take the defaults (Table 2's LIM, Vdc 400 V, Ts 25 us, N 5): model (dict of Rs, Rr,
Ls, Lr, Lm, h, M, D, np), vdc, Ts, horizon, long_steps, long_step_periods, switching_weight
(lambda_u [A^2]), prediction_substeps, flux_reference, speed_kp, speed_ki, force_max,
current_max, node_budget (0 = exact), computation_delay, flux_source ("estimated": built-in
eq 15 estimator, or "given"). Raises ValueError naming the bad field.)")
      .def(py::init<const py::dict&>(), py::arg("params") = py::dict())
      .def("step", &FcsMpcController::step, py::arg("i_alpha"), py::arg("i_beta"), py::arg("v"),
           py::arg("w"), py::arg("lambda_alpha") = 0.0, py::arg("lambda_beta") = 0.0,
           R"(One sampling instant: measured currents [A], speed [m/s], reference w(k) [m/s], flux
[Wb] if flux_source is "given". Returns a dict: switch_state (index into U, eq 10), legs, cost
[A^2], nodes, force_reference [N], id_reference, iq_reference [A], budget_exhausted, fault.)")
      .def("reset", &FcsMpcController::reset,
           "Back to a start: integrators empty, the inverter at 000, the estimator at zero flux.")
      .def_property_readonly("Ts", &FcsMpcController::Ts, "Sampling period [s].")
      .def_property_readonly("horizon", &FcsMpcController::horizon, "N.");
}
