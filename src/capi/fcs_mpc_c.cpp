// The C interface of include/enmpc/fcs_mpc.h: a thin adapter of enmpc_fcs_mpc_params onto
// FcsMpcParams and of one step onto FcsMpc::step with the voltage-model flux estimator (eq 15),
// laid out in the caller's memory. No heap, no exceptions, no I/O.

#include "enmpc/fcs_mpc.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "enmpc/control/fcs_mpc.hpp"
#include "enmpc/inverter/switching_pattern.hpp"
#include "message.hpp"
#include "placement.hpp"
#include "sampled_flux_estimator.hpp"

namespace {

using Real = enmpc_real;
constexpr std::uint32_t kLiveTag = 0x46435350u;  // "FCSP": set by enmpc_fcs_mpc_init

}  // namespace

struct enmpc_fcs_mpc {
  std::uint32_t tag = kLiveTag;
  bool configured = false;
  enmpc_flux_source flux_source = ENMPC_FLUX_ESTIMATED;
  enmpc::SwitchIndex held = enmpc::kZeroLow;  // the state the inverter holds since the last step
  enmpc::FcsMpc<Real> controller{};
  enmpc::capi::SampledFluxEstimator<Real> estimator{};
  char message[160] = "not configured";
};

namespace {

using enmpc::capi::copy_message;

// The enmpc_fcs_mpc_params field an FcsMpcParams error is about.
const char* field_of(enmpc::Error error) {
  using E = enmpc::Error;
  switch (error) {
    case E::kFcsMpcModel:
      return "params.model";
    case E::kFcsMpcNonPositiveVdc:
      return "params.vdc";
    case E::kFcsMpcPeriodRange:
      return "params.Ts";
    case E::kFcsMpcHorizonRange:
      return "params.horizon";
    case E::kFcsMpcScheduleRange:
      return "params.long_steps/long_step_periods";
    case E::kFcsMpcNonPositiveWeight:
      return "params.switching_weight";
    case E::kFcsMpcSubstepRange:
      return "params.prediction_substeps";
    case E::kFcsMpcNonPositiveFlux:
    case E::kFcsMpcFluxNeedsTooMuchCurrent:
      return "params.flux_reference";
    case E::kFcsMpcNegativeGain:
      return "params.speed_kp/speed_ki";
    case E::kFcsMpcNonPositiveLimit:
      return "params.force_max/current_max";
    case E::kFcsMpcDelayRange:
      return "params.computation_delay";
    default:
      return "params";
  }
}

enmpc::FcsMpcParams<Real> to_core(const enmpc_fcs_mpc_params& c) {
  enmpc::FcsMpcParams<Real> p;
  p.model = {c.model.Rs, c.model.Rr, c.model.Ls, c.model.Lr, c.model.Lm,
             c.model.h,  c.model.M,  c.model.D,  c.model.np};
  p.vdc = c.vdc;
  p.sampling_period = c.Ts;
  p.horizon = c.horizon;
  p.long_steps = c.long_steps;
  p.long_step_periods = c.long_step_periods;
  p.switching_weight = c.switching_weight;
  p.prediction_substeps = c.prediction_substeps;
  p.rotor_flux_reference = c.flux_reference;
  p.speed_kp = c.speed_kp;
  p.speed_ki = c.speed_ki;
  p.force_max = c.force_max;
  p.current_max = c.current_max;
  p.node_budget = static_cast<long>(c.node_budget);
  p.computation_delay = c.computation_delay;
  return p;
}

bool live(const enmpc_fcs_mpc* c) {
  return c != nullptr && c->tag == kLiveTag;
}

void safe_decision(enmpc_fcs_mpc_decision* d) {
  *d = enmpc_fcs_mpc_decision{};
  d->switch_state = enmpc::kZeroLow;
  d->fault = 1;
}

}  // namespace

extern "C" {

size_t enmpc_fcs_mpc_memory_size(void) {
  return enmpc::capi::placement_size<enmpc_fcs_mpc>();
}

void enmpc_fcs_mpc_default_params(enmpc_fcs_mpc_params* params) {
  if (params == nullptr) return;
  const enmpc::FcsMpcParams<Real> p;
  const enmpc::LimParameters<Real>& m = p.model;
  *params = enmpc_fcs_mpc_params{};
  params->model = {m.Rs, m.Rr, m.Ls, m.Lr, m.Lm, m.h, m.M, m.D, m.np};
  params->vdc = p.vdc;
  params->Ts = p.sampling_period;
  params->horizon = p.horizon;
  params->long_steps = p.long_steps;
  params->long_step_periods = p.long_step_periods;
  params->switching_weight = p.switching_weight;
  params->prediction_substeps = p.prediction_substeps;
  params->flux_reference = p.rotor_flux_reference;
  params->speed_kp = p.speed_kp;
  params->speed_ki = p.speed_ki;
  params->force_max = p.force_max;
  params->current_max = p.current_max;
  params->node_budget = static_cast<uint32_t>(p.node_budget);
  params->computation_delay = p.computation_delay;
  params->flux_source = ENMPC_FLUX_ESTIMATED;
}

enmpc_status enmpc_fcs_mpc_init(void* memory, size_t size, enmpc_fcs_mpc** controller) {
  if (memory == nullptr || controller == nullptr) return ENMPC_ERROR_NULL;
  if (size < enmpc_fcs_mpc_memory_size()) return ENMPC_ERROR_MEMORY_SIZE;
  *controller = enmpc::capi::place<enmpc_fcs_mpc>(memory);  // the caller's buffer
  return ENMPC_OK;
}

enmpc_status enmpc_fcs_mpc_configure(enmpc_fcs_mpc* c, const enmpc_fcs_mpc_params* params) {
  if (!live(c) || params == nullptr) return ENMPC_ERROR_NULL;
  c->configured = false;
  const auto fail = [c](const char* field, const char* what) {
    copy_message(c->message, sizeof c->message, field, what);
    return ENMPC_ERROR_PARAMS;
  };
  if (params->flux_source != ENMPC_FLUX_ESTIMATED && params->flux_source != ENMPC_FLUX_GIVEN)
    return fail("params.flux_source", "must be 0 (estimated) or 1 (given)");
  const enmpc::FcsMpcParams<Real> core = to_core(*params);
  if (const enmpc::Error e = core.validate(); e != enmpc::Error::kNone)
    return fail(field_of(e), enmpc::describe(e));
  if (c->controller.configure(core) != enmpc::Error::kNone)
    return fail("params", "rejected by the controller");
  c->estimator.configure(core.model, core.sampling_period,
                         Real(ENMPC_CURRENT_PLAUSIBILITY) * core.current_max);
  c->flux_source = static_cast<enmpc_flux_source>(params->flux_source);
  c->configured = true;
  enmpc_fcs_mpc_reset(c);
  copy_message(c->message, sizeof c->message, "params", "ok");
  return ENMPC_OK;
}

const char* enmpc_fcs_mpc_message(const enmpc_fcs_mpc* c) {
  return live(c) ? c->message : "not an initialised controller";
}

enmpc_status enmpc_fcs_mpc_reset(enmpc_fcs_mpc* c) {
  if (!live(c)) return ENMPC_ERROR_NULL;
  if (!c->configured) return ENMPC_ERROR_NOT_CONFIGURED;
  c->controller.reset();
  c->estimator.reset();
  c->held = enmpc::kZeroLow;
  return ENMPC_OK;
}

enmpc_status enmpc_fcs_mpc_resume(enmpc_fcs_mpc* c, enmpc_real angle, enmpc_real force_integral,
                                  uint8_t applied) {
  if (!live(c)) return ENMPC_ERROR_NULL;
  if (!c->configured) return ENMPC_ERROR_NOT_CONFIGURED;
  if (applied >= enmpc::kSwitchStateCount || !std::isfinite(angle) ||
      !std::isfinite(force_integral)) {
    copy_message(c->message, sizeof c->message, "resume",
                 "applied must be a switch state 0..7 (eq 10) and angle and force_integral "
                 "finite; the controller is unchanged");
    return ENMPC_ERROR_PARAMS;
  }
  c->controller.resume(angle, force_integral, applied);
  c->estimator.reset();
  c->held = applied;
  return ENMPC_OK;
}

enmpc_status enmpc_fcs_mpc_step(enmpc_fcs_mpc* c, const enmpc_fcs_mpc_measurements* m,
                                enmpc_fcs_mpc_decision* d) {
  if (d == nullptr) return ENMPC_ERROR_NULL;
  if (!live(c) || m == nullptr) {
    safe_decision(d);
    return ENMPC_ERROR_NULL;
  }
  if (!c->configured) {
    safe_decision(d);
    return ENMPC_ERROR_NOT_CONFIGURED;
  }
  const enmpc::FcsMpcParams<Real>& p = c->controller.params();
  const enmpc::AlphaBeta<Real> current{m->i_alpha, m->i_beta};
  const bool usable = c->estimator.usable(current);
  if (c->flux_source == ENMPC_FLUX_ESTIMATED)
    c->estimator.sample(enmpc::primary_voltage(enmpc::kSwitchStates[c->held], p.vdc), current);
  enmpc::LimMeasurement<Real> input{};
  // An unusable sample reaches the controller as NaN: its fault path answers (a zero vector).
  input.measured.i_alpha = usable ? m->i_alpha : std::numeric_limits<Real>::quiet_NaN();
  input.measured.i_beta = m->i_beta;
  input.measured.v = m->v;
  const enmpc::AlphaBeta<Real> flux = c->flux_source == ENMPC_FLUX_ESTIMATED
                                          ? c->estimator.secondary_flux()
                                          : enmpc::AlphaBeta<Real>{m->lambda_alpha, m->lambda_beta};
  input.measured.lambda_alpha = flux.alpha;
  input.measured.lambda_beta = flux.beta;
  input.w[0] = m->w;

  const enmpc::FcsMpcDecision<Real> decision = c->controller.step(input);
  c->held = decision.pattern.segments[0].state;
  const enmpc::SwitchVector legs = enmpc::kSwitchStates[c->held];
  d->switch_state = c->held;
  d->legs[0] = legs.u1;
  d->legs[1] = legs.u2;
  d->legs[2] = legs.u3;
  d->cost = decision.cost;
  d->nodes = static_cast<uint32_t>(decision.nodes);
  d->force_reference = decision.references.force;
  d->id_reference = decision.references.id;
  d->iq_reference = decision.references.iq;
  d->budget_exhausted = decision.budget_exhausted;
  d->fault = decision.fault;
  return ENMPC_OK;
}

}  // extern "C"
