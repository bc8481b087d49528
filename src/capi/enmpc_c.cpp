// The C interface of include/enmpc/enmpc.h: a thin adapter of enmpc_params onto EnmpcParams,
// the LIM model and the two-level inverter, and of one step onto LimEnmpc::step with the
// voltage-model flux estimator (eq 15), laid out in the caller's memory. No heap, no
// exceptions, no I/O: it builds for bare-metal Cortex-M.

#include "enmpc/enmpc.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "enmpc/control/enmpc.hpp"
#include "enmpc/inverter/switching_pattern.hpp"
#include "message.hpp"
#include "placement.hpp"
#include "sampled_flux_estimator.hpp"

namespace {

using Real = enmpc_real;

constexpr std::uint32_t kLiveTag = 0x454e4d50u;  // "ENMP": set by enmpc_init

}  // namespace

struct enmpc_controller {
  std::uint32_t tag = kLiveTag;
  bool configured = false;
  enmpc_flux_source flux_source = ENMPC_FLUX_ESTIMATED;
  enmpc::LimEnmpc<Real> controller{};
  // Eq (15) on the sampled currents; a current beyond ENMPC_CURRENT_PLAUSIBILITY x current_max
  // is a sensor fault it skips.
  enmpc::capi::SampledFluxEstimator<Real> estimator{};
  char message[256] = "not configured";  // the longest: the trade-off fields, ~120 bytes
};

namespace {

using enmpc::capi::copy_message;

// The enmpc_params field an EnmpcParams error is about.
const char* field_of(enmpc::Error error) {
  using E = enmpc::Error;
  switch (error) {
    case E::kNone:
      return "params";
    case E::kEnmpcNonPositiveTs:
      return "params.Ts";
    case E::kEnmpcControlHorizonRange:
      return "params.control_horizon";
    case E::kEnmpcPredictionStepsRange:
      return "params.prediction_steps";
    case E::kEnmpcStepMultipleRange:
      return "params.step_multiples";
    case E::kEnmpcNegativeWeight:
      return "params.Q/Pi/K/P";
    case E::kEnmpcNonPositiveLimit:
      return "params.flux_max/current_max";
    case E::kEnmpcNonPositiveIntegralLimit:
      return "params.integral_limit";
    case E::kEnmpcDelayRange:
      return "params.computation_delay";
    case E::kEnmpcTradeoffSetting:
      return "params.flux_weight/flux_reference/load_observer_time/offset_time";
    case E::kEnmpcCurrentWeight:
      return "params.current_weight";
    default:
      return "params";  // not an EnmpcParams error
  }
}

enmpc::LimParameters<Real> model_of(const enmpc_params& c) {
  return {c.model.Rs, c.model.Rr, c.model.Ls, c.model.Lr, c.model.Lm,
          c.model.h,  c.model.M,  c.model.D,  c.model.np};
}

enmpc::EnmpcParams<Real> to_core(const enmpc_params& c) {
  enmpc::EnmpcParams<Real> p;
  p.Ts = c.Ts;
  p.control_horizon = c.control_horizon;
  p.prediction_steps = c.prediction_steps;
  for (int j = 0; j < ENMPC_MAX_PREDICTION_STEPS; ++j) p.step_multiples[j] = c.step_multiples[j];
  p.Q = c.Q;
  for (int j = 0; j < ENMPC_MAX_CONTROL_HORIZON; ++j) p.P[j] = c.P[j];
  p.flux_max = c.flux_max;
  p.current_max = c.current_max;
  p.load_knowledge =
      c.load_measured ? enmpc::LoadKnowledge::kMeasured : enmpc::LoadKnowledge::kNone;
  p.reference_preview = c.reference_preview != 0;
  p.computation_delay = c.computation_delay;
  if (c.node_budget > 0) p.node_budget = c.node_budget;
  p.current_weight = c.current_weight;
  if (c.formulation == ENMPC_FORMULATION_TRADEOFF) {
    p.objective = enmpc::TradeoffObjective<Real>{c.flux_weight, c.flux_reference,
                                                 c.load_observer_time, c.offset_time};
  } else {
    p.objective = enmpc::PaperObjective<Real>{c.Pi, c.K, c.integral_limit};
  }
  return p;
}

void from_core(const enmpc::EnmpcParams<Real>& p, const enmpc::LimParameters<Real>& m, Real vdc,
               enmpc_params& c) {
  c.model = {m.Rs, m.Rr, m.Ls, m.Lr, m.Lm, m.h, m.M, m.D, m.np};
  c.vdc = vdc;
  c.Ts = p.Ts;
  c.control_horizon = p.control_horizon;
  c.prediction_steps = p.prediction_steps;
  for (int j = 0; j < ENMPC_MAX_PREDICTION_STEPS; ++j) c.step_multiples[j] = p.step_multiples[j];
  c.Q = p.Q;
  for (int j = 0; j < ENMPC_MAX_CONTROL_HORIZON; ++j) c.P[j] = p.P[j];
  c.flux_max = p.flux_max;
  c.current_max = p.current_max;
  c.load_measured = p.load_knowledge == enmpc::LoadKnowledge::kMeasured;
  c.reference_preview = p.reference_preview ? 1 : 0;
  c.computation_delay = p.computation_delay;
  c.node_budget = p.node_budget ? *p.node_budget : 0;
  c.flux_source = ENMPC_FLUX_ESTIMATED;
  c.current_weight = p.current_weight;
  // Both groups: the chosen objective's settings, the other's defaults.
  c.formulation = p.tradeoff() ? ENMPC_FORMULATION_TRADEOFF : ENMPC_FORMULATION_PAPER;
  const enmpc::PaperObjective<Real>* paper = p.paper_objective();
  const enmpc::PaperObjective<Real> paper_settings = paper ? *paper : enmpc::PaperObjective<Real>{};
  c.Pi = paper_settings.Pi;
  c.K = paper_settings.K;
  c.integral_limit = paper_settings.integral_limit;
  const enmpc::TradeoffObjective<Real>* tradeoff = p.tradeoff_objective();
  const enmpc::TradeoffObjective<Real> tradeoff_settings =
      tradeoff ? *tradeoff : enmpc::TradeoffObjective<Real>{};
  c.flux_weight = tradeoff_settings.flux_weight;
  c.flux_reference = tradeoff_settings.flux_reference;
  c.load_observer_time = tradeoff_settings.load_observer_time;
  c.offset_time = tradeoff_settings.offset_time;
}

bool live(const enmpc_controller* c) {
  return c != nullptr && c->tag == kLiveTag;
}

// A safe answer without a configured controller: the zero vector (all lower switches on).
void safe_decision(enmpc_decision* d) {
  d->switch_state = enmpc::kZeroLow;
  d->legs[0] = d->legs[1] = d->legs[2] = 0;
  d->cost = Real(0);
  d->nodes = 0;
  d->limits_hit = 0;
  d->budget_exhausted = 0;
  d->fault = 1;
}

}  // namespace

extern "C" {

size_t enmpc_real_bytes(void) {
  return sizeof(Real);
}
// The search keeps 16-byte SIMD packs: room to align the controller anywhere in the buffer.
size_t enmpc_memory_size(void) {
  return enmpc::capi::placement_size<enmpc_controller>();
}

void enmpc_default_params(enmpc_params* params) {
  if (params == nullptr) return;
  *params = enmpc_params{};
  from_core(enmpc::EnmpcParams<Real>{}, enmpc::LimParameters<Real>{},
            enmpc::TwoLevelParameters<Real>{}.vdc, *params);
}

void enmpc_default_schedule(enmpc_params* params) {
  if (params == nullptr) return;
  enmpc::EnmpcParams<Real> p;
  p.control_horizon = params->control_horizon;
  p.Ts = params->Ts;
  if (params->formulation == ENMPC_FORMULATION_TRADEOFF)
    p.objective = enmpc::TradeoffObjective<Real>{};
  enmpc::set_default_schedule(p);
  params->prediction_steps = p.prediction_steps;
  for (int j = 0; j < ENMPC_MAX_PREDICTION_STEPS; ++j)
    params->step_multiples[j] = p.step_multiples[j];
}

enmpc_status enmpc_init(void* memory, size_t size, enmpc_controller** controller) {
  if (memory == nullptr || controller == nullptr) return ENMPC_ERROR_NULL;
  if (size < enmpc_memory_size()) return ENMPC_ERROR_MEMORY_SIZE;
  *controller = enmpc::capi::place<enmpc_controller>(memory);  // the caller's buffer
  return ENMPC_OK;
}

enmpc_status enmpc_configure(enmpc_controller* c, const enmpc_params* params) {
  if (!live(c) || params == nullptr) return ENMPC_ERROR_NULL;
  c->configured = false;
  const auto fail = [c](const char* field, const char* what) {
    copy_message(c->message, sizeof c->message, field, what);
    return ENMPC_ERROR_PARAMS;
  };
  // What EnmpcParams cannot hold out of range is checked here; the rest by validate().

  if (params->flux_source != ENMPC_FLUX_ESTIMATED && params->flux_source != ENMPC_FLUX_GIVEN)
    return fail("params.flux_source", "must be 0 (estimated) or 1 (given)");
  if (params->formulation != ENMPC_FORMULATION_PAPER &&
      params->formulation != ENMPC_FORMULATION_TRADEOFF)
    return fail("params.formulation", "must be 0 (paper, objective 13) or 1 (tradeoff)");
  const enmpc::EnmpcParams<Real> core = to_core(*params);
  const enmpc::LimParameters<Real> model = model_of(*params);
  const enmpc::TwoLevelParameters<Real> inverter{params->vdc};
  if (const enmpc::Error e = model.validate(); e != enmpc::Error::kNone)
    return fail("params.model", enmpc::describe(e));
  if (const enmpc::Error e = inverter.validate(); e != enmpc::Error::kNone)
    return fail("params.vdc", enmpc::describe(e));
  const enmpc::Error error = core.validate();
  if (error != enmpc::Error::kNone) return fail(field_of(error), enmpc::describe(error));
  if (c->controller.configure(core, enmpc::LimMachine<Real>(model),
                              enmpc::TwoLevelConverter<Real>(inverter)) != enmpc::Error::kNone)
    return fail("params", "rejected by the controller");
  c->estimator.configure(model, core.Ts, Real(ENMPC_CURRENT_PLAUSIBILITY) * core.current_max);
  c->flux_source = static_cast<enmpc_flux_source>(params->flux_source);
  c->configured = true;
  enmpc_reset(c, enmpc::kZeroLow, Real(0));
  copy_message(c->message, sizeof c->message, "params", "ok");
  return ENMPC_OK;
}

const char* enmpc_message(const enmpc_controller* c) {
  return live(c) ? c->message : "not an initialised controller";
}

enmpc_status enmpc_reset(enmpc_controller* c, uint8_t previous, enmpc_real integral_error) {
  if (!live(c)) return ENMPC_ERROR_NULL;
  if (!c->configured) return ENMPC_ERROR_NOT_CONFIGURED;
  if (previous >= enmpc::kSwitchStateCount) {
    copy_message(c->message, sizeof c->message, "previous",
                 "must be a switch state index 0..7 (eq 10); the controller is unchanged");
    return ENMPC_ERROR_PARAMS;
  }
  if (!std::isfinite(integral_error)) {
    copy_message(c->message, sizeof c->message, "integral_error",
                 "must be a finite number; the controller is unchanged");
    return ENMPC_ERROR_PARAMS;
  }
  c->controller.reset(previous, integral_error);
  c->estimator.reset();
  return ENMPC_OK;
}

int enmpc_reference_count(const enmpc_controller* c) {
  return live(c) && c->configured ? c->controller.reference_count() : 0;
}

int enmpc_reference_time(const enmpc_controller* c, int i) {
  return live(c) && c->configured ? c->controller.reference_time(i) : 0;
}

enmpc_status enmpc_step(enmpc_controller* c, const enmpc_measurements* m, enmpc_decision* d) {
  if (d == nullptr) return ENMPC_ERROR_NULL;
  if (!live(c) || m == nullptr) {
    safe_decision(d);
    return ENMPC_ERROR_NULL;
  }
  if (!c->configured) {
    safe_decision(d);
    return ENMPC_ERROR_NOT_CONFIGURED;
  }
  const enmpc::AlphaBeta<Real> current{m->i_alpha, m->i_beta};
  // A current no machine on this drive can carry is a sensor fault: the step faults and the
  // estimator does not integrate it.
  const bool usable = c->estimator.usable(current);
  if (c->flux_source == ENMPC_FLUX_ESTIMATED) {
    // The state applied over the period that just ended, as the simulator's estimator
    // integrates it (its mean voltage over the period, eq 9).
    const Real Ts = c->controller.params().Ts;
    const auto applied = enmpc::SwitchingPattern<Real>::hold(c->controller.applied(), Ts);
    c->estimator.sample(applied.average_voltage(c->controller.converter().parameters().vdc),
                        current);
  }
  enmpc::EnmpcInput<Real> input{};
  // An unusable sample reaches the controller as NaN: its fault path answers (a zero vector).
  input.measured.i_alpha = usable ? m->i_alpha : std::numeric_limits<Real>::quiet_NaN();
  input.measured.i_beta = m->i_beta;
  input.measured.v = m->v;
  if (c->flux_source == ENMPC_FLUX_ESTIMATED) {
    const enmpc::AlphaBeta<Real> flux = c->estimator.secondary_flux();
    input.measured.lambda_alpha = flux.alpha;
    input.measured.lambda_beta = flux.beta;
  } else {
    input.measured.lambda_alpha = m->lambda_alpha;
    input.measured.lambda_beta = m->lambda_beta;
  }
  input.load = m->load_force;
  const int count = c->controller.reference_count();
  for (int i = 0; i < count; ++i) input.w[i] = m->w[i];
  for (int i = count; i < ENMPC_MAX_REFERENCES; ++i) input.w[i] = m->w[count - 1];

  const enmpc::EnmpcDecision<Real> decision = c->controller.step(input);
  // With a computation delay the inverter holds the previous decision over the next period.
  const enmpc::SwitchIndex held = c->controller.applied();
  const enmpc::SwitchVector legs = enmpc::kSwitchStates[held];
  d->switch_state = held;
  d->legs[0] = static_cast<uint8_t>(legs.u1);
  d->legs[1] = static_cast<uint8_t>(legs.u2);
  d->legs[2] = static_cast<uint8_t>(legs.u3);
  d->cost = decision.cost;
  d->nodes = decision.nodes;
  d->limits_hit = !decision.feasible && !decision.fault;
  d->budget_exhausted = decision.budget_exhausted;
  d->fault = decision.fault;
  return ENMPC_OK;
}

}  // extern "C"
