// The C interface of include/enmpc/enmpc.h: a thin adapter of enmpc_params onto EnmpcParams
// and of one step onto Enmpc::step with the voltage-model flux estimator (eq 15), laid out in
// the caller's memory. No heap, no exceptions, no I/O: it builds for bare-metal Cortex-M.

#include "enmpc/enmpc.h"

#include <cstdint>
#include <new>

#include "enmpc/control/enmpc.hpp"
#include "enmpc/estimation/voltage_model_flux_estimator.hpp"
#include "enmpc/inverter/switching_pattern.hpp"

namespace {

using Real = enmpc_real;

constexpr std::uint32_t kLiveTag = 0x454e4d50u;  // "ENMP": set by enmpc_init

}  // namespace

struct enmpc_controller {
  std::uint32_t tag = kLiveTag;
  bool configured = false;
  bool estimator_started = false;  // the estimator has seen its first current
  enmpc_flux_source flux_source = ENMPC_FLUX_ESTIMATED;
  enmpc::Enmpc<Real> controller{};
  enmpc::VoltageModelFluxEstimator<Real> estimator{};
  char message[256] = "not configured";  // the longest: the trade-off fields, ~235 bytes
};

namespace {

void copy_message(char* out, std::size_t size, const char* field, const char* what) {
  std::size_t n = 0;
  for (const char* p = field; *p != '\0' && n + 1 < size; ++p) out[n++] = *p;
  for (const char* p = ": "; *p != '\0' && n + 1 < size; ++p) out[n++] = *p;
  for (const char* p = what; *p != '\0' && n + 1 < size; ++p) out[n++] = *p;
  out[n] = '\0';
}

// The enmpc_params field an EnmpcParams error is about.
const char* field_of(enmpc::Error error) {
  using E = enmpc::Error;
  switch (error) {
    case E::kNone:
      return "params";
    case E::kEnmpcModel:
      return "params.model";
    case E::kEnmpcNonPositiveVdc:
      return "params.vdc";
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
      return "params.flux_weight/flux_reference/flux_time/terminal_weight/cost_to_go_time/"
             "load_observer_time/offset_time";
    case E::kEnmpcCurrentWeight:
      return "params.current_weight";
    default:
      return "params";  // not an EnmpcParams error
  }
}

enmpc::EnmpcParams<Real> to_core(const enmpc_params& c) {
  enmpc::EnmpcParams<Real> p;
  p.model = {c.model.Rs, c.model.Rr, c.model.Ls, c.model.Lr, c.model.Lm,
             c.model.h,  c.model.M,  c.model.D,  c.model.np};
  p.vdc = c.vdc;
  p.Ts = c.Ts;
  p.control_horizon = c.control_horizon;
  p.prediction_steps = c.prediction_steps;
  for (int j = 0; j < ENMPC_MAX_PREDICTION_STEPS; ++j) p.step_multiples[j] = c.step_multiples[j];
  p.Q = c.Q;
  p.Pi = c.Pi;
  p.K = c.K;
  for (int j = 0; j < ENMPC_MAX_CONTROL_HORIZON; ++j) p.P[j] = c.P[j];
  p.integral_limit = c.integral_limit;
  p.flux_max = c.flux_max;
  p.current_max = c.current_max;
  p.integral_prediction = static_cast<enmpc::IntegralPrediction>(c.integral_prediction);
  p.load_knowledge =
      c.load_measured ? enmpc::LoadKnowledge::kMeasured : enmpc::LoadKnowledge::kNone;
  p.reference_preview = c.reference_preview != 0;
  p.computation_delay = c.computation_delay;
  if (c.node_budget > 0) p.node_budget = c.node_budget;
  p.current_weight = c.current_weight;
  if (c.formulation == ENMPC_FORMULATION_TRADEOFF) {
    p.formulation = enmpc::CostFormulation::kTradeoff;
    p.flux_weight = c.flux_weight;
    p.flux_reference = c.flux_reference;
    p.flux_time = c.flux_time;
    p.terminal_weight = c.terminal_weight;
    p.cost_to_go_time = c.cost_to_go_time;
    p.load_observer_time = c.load_observer_time;
    p.offset_time = c.offset_time;
  }
  return p;
}

void from_core(const enmpc::EnmpcParams<Real>& p, enmpc_params& c) {
  c.model = {p.model.Rs, p.model.Rr, p.model.Ls, p.model.Lr, p.model.Lm,
             p.model.h,  p.model.M,  p.model.D,  p.model.np};
  c.vdc = p.vdc;
  c.Ts = p.Ts;
  c.control_horizon = p.control_horizon;
  c.prediction_steps = p.prediction_steps;
  for (int j = 0; j < ENMPC_MAX_PREDICTION_STEPS; ++j) c.step_multiples[j] = p.step_multiples[j];
  c.Q = p.Q;
  c.Pi = p.Pi;
  c.K = p.K;
  for (int j = 0; j < ENMPC_MAX_CONTROL_HORIZON; ++j) c.P[j] = p.P[j];
  c.integral_limit = p.integral_limit;
  c.flux_max = p.flux_max;
  c.current_max = p.current_max;
  c.integral_prediction = static_cast<int>(p.integral_prediction);
  c.load_measured = p.load_knowledge == enmpc::LoadKnowledge::kMeasured;
  c.reference_preview = p.reference_preview ? 1 : 0;
  c.computation_delay = p.computation_delay;
  c.node_budget = p.node_budget ? *p.node_budget : 0;
  c.flux_source = ENMPC_FLUX_ESTIMATED;
  c.formulation = p.tradeoff() ? ENMPC_FORMULATION_TRADEOFF : ENMPC_FORMULATION_PAPER;
  c.flux_weight = p.flux_weight;
  c.flux_reference = p.flux_reference;
  c.flux_time = p.flux_time;
  c.terminal_weight = p.terminal_weight;
  c.cost_to_go_time = p.cost_to_go_time;
  c.load_observer_time = p.load_observer_time;
  c.offset_time = p.offset_time;
  c.current_weight = p.current_weight;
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
  return sizeof(enmpc_controller) + alignof(enmpc_controller) - 1;
}

void enmpc_default_params(enmpc_params* params) {
  if (params == nullptr) return;
  *params = enmpc_params{};
  from_core(enmpc::EnmpcParams<Real>{}, *params);
}

void enmpc_default_schedule(enmpc_params* params) {
  if (params == nullptr) return;
  enmpc::EnmpcParams<Real> p;
  p.control_horizon = params->control_horizon;
  p.Ts = params->Ts;
  if (params->formulation == ENMPC_FORMULATION_TRADEOFF)
    p.formulation = enmpc::CostFormulation::kTradeoff;
  enmpc::set_default_schedule(p);
  params->prediction_steps = p.prediction_steps;
  for (int j = 0; j < ENMPC_MAX_PREDICTION_STEPS; ++j)
    params->step_multiples[j] = p.step_multiples[j];
}

enmpc_status enmpc_init(void* memory, size_t size, enmpc_controller** controller) {
  if (memory == nullptr || controller == nullptr) return ENMPC_ERROR_NULL;
  if (size < enmpc_memory_size()) return ENMPC_ERROR_MEMORY_SIZE;
  const std::uintptr_t address = reinterpret_cast<std::uintptr_t>(memory);
  const std::uintptr_t alignment = alignof(enmpc_controller);
  void* aligned =
      static_cast<unsigned char*>(memory) + (alignment - address % alignment) % alignment;
  *controller = ::new (aligned) enmpc_controller{};  // placement: the caller's buffer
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
  if (params->integral_prediction < 0 || params->integral_prediction > 2)
    return fail("params.integral_prediction", "must be 0 (scaled), 1 (per step) or 2 (frozen)");
  if (params->flux_source != ENMPC_FLUX_ESTIMATED && params->flux_source != ENMPC_FLUX_GIVEN)
    return fail("params.flux_source", "must be 0 (estimated) or 1 (given)");
  if (params->formulation != ENMPC_FORMULATION_PAPER &&
      params->formulation != ENMPC_FORMULATION_TRADEOFF)
    return fail("params.formulation", "must be 0 (paper, objective 13) or 1 (tradeoff)");
  const enmpc::EnmpcParams<Real> core = to_core(*params);
  const enmpc::Error error = core.validate();
  if (error == enmpc::Error::kEnmpcModel)
    return fail("params.model", enmpc::describe(core.model.validate()));
  if (error != enmpc::Error::kNone) return fail(field_of(error), enmpc::describe(error));
  if (c->controller.configure(core) != enmpc::Error::kNone)
    return fail("params", "rejected by the controller");
  c->estimator = enmpc::VoltageModelFluxEstimator<Real>(core.model, core.Ts);  // eq 15
  c->flux_source = static_cast<enmpc_flux_source>(params->flux_source);
  c->configured = true;
  copy_message(c->message, sizeof c->message, "params", "ok");
  enmpc_reset(c, enmpc::kZeroLow, Real(0));
  return ENMPC_OK;
}

const char* enmpc_message(const enmpc_controller* c) {
  return live(c) ? c->message : "not an initialised controller";
}

void enmpc_reset(enmpc_controller* c, uint8_t previous, enmpc_real integral_error) {
  if (!live(c) || !c->configured) return;
  c->controller.reset(previous, integral_error);
  c->estimator_started = false;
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
  if (c->flux_source == ENMPC_FLUX_ESTIMATED) {
    if (!c->estimator_started) {
      c->estimator.reset(current);  // zero primary flux at the first measured current
      c->estimator_started = true;
    } else {
      // The state applied over the period that just ended, as the simulator's estimator
      // integrates it (its mean voltage over the period, eq 9).
      const Real Ts = c->controller.params().Ts;
      const auto applied = enmpc::SwitchingPattern<Real>::hold(c->controller.applied(), Ts);
      c->estimator.update(applied.average_voltage(c->controller.params().vdc), current);
    }
  }
  enmpc::EnmpcInput<Real> input;
  input.measured.i_alpha = m->i_alpha;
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
  input.load_force = m->load_force;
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
