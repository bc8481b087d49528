// libFuzzer target: ENMPC (Nu 1..3), DTC and FOC steps, and the flux estimators, fed settings
// and inputs decoded from the bytes: raw doubles (NaN, +-Inf, subnormals), huge, negative and
// plausible values. Whatever they get, a step must return a valid switch state (index < 8;
// for FOC a pattern of valid states whose durations sum to the carrier period), raise the
// fault flag on non-finite input or invalid settings, and never do undefined behaviour.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "enmpc/control/dtc.hpp"
#include "enmpc/control/enmpc.hpp"
#include "enmpc/control/foc.hpp"
#include "enmpc/estimation/drift_compensated_flux_estimator.hpp"
#include "enmpc/estimation/voltage_model_flux_estimator.hpp"

#include "fuzz_check.hpp"

namespace {

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return position_ >= size_; }
  std::uint8_t byte() { return position_ < size_ ? data_[position_++] : 0; }

  // A value around `scale`: one tag byte chooses raw bits, a special value or a plausible one.
  double number(double scale) {
    switch (byte() % 10) {
      case 0: {
        std::uint64_t bits = 0;
        for (int i = 0; i < 8; ++i) bits = bits << 8 | byte();
        double x;
        std::memcpy(&x, &bits, sizeof x);
        return x;
      }
      case 1:
        return std::nan("");
      case 2:
        return HUGE_VAL;
      case 3:
        return -HUGE_VAL;
      case 4:
        return 1e300;
      case 5:
        return -1e300;
      case 6:
        return -scale;
      default: {
        const auto raw = static_cast<std::int16_t>(byte() << 8 | byte());
        return scale * raw / 8192.0;  // within +-4 scale
      }
    }
  }
  // Mostly the default, sometimes a fuzzed value.
  double maybe(double value, double scale) { return byte() % 4 == 0 ? number(scale) : value; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t position_ = 0;
};

bool finite(const enmpc::LimState<double>& x) {
  return x.is_finite();
}

enmpc::LimParameters<double> fuzz_model(Bytes& in) {
  enmpc::LimParameters<double> m;
  if (in.byte() % 8 != 0) return m;
  m.Rs = in.maybe(m.Rs, 5);
  m.Rr = in.maybe(m.Rr, 3);
  m.Ls = in.maybe(m.Ls, 0.03);
  m.Lr = in.maybe(m.Lr, 0.03);
  m.Lm = in.maybe(m.Lm, 0.025);
  m.h = in.maybe(m.h, 0.03);
  m.M = in.maybe(m.M, 3);
  m.D = in.maybe(m.D, 36);
  m.np = in.maybe(m.np, 4);
  return m;
}

void fuzz_enmpc(Bytes& in) {
  enmpc::EnmpcParams<double> p;
  p.model = fuzz_model(in);
  p.control_horizon = 1 + in.byte() % 3;
  enmpc::set_default_schedule(p);
  p.vdc = in.maybe(p.vdc, 400);
  p.Ts = in.maybe(p.Ts, 1e-4);
  p.Q = in.maybe(p.Q, 1e6);
  p.Pi = in.maybe(p.Pi, 500);
  p.K = in.maybe(p.K, 150);
  p.P[0] = in.maybe(p.P[0], 1);
  p.integral_limit = in.maybe(p.integral_limit, 1000);
  p.flux_max = in.maybe(p.flux_max, 0.45);
  p.current_max = in.maybe(p.current_max, 50);
  p.computation_delay = in.byte() % 2;
  p.load_knowledge = in.byte() % 2 ? enmpc::LoadKnowledge::kMeasured : enmpc::LoadKnowledge::kNone;
  if (in.byte() % 4 == 0) p.node_budget = in.byte() * 16u;
  enmpc::Enmpc<double> controller;
  const bool valid = controller.configure(p) == enmpc::Error::kNone;
  require(valid == (p.validate() == enmpc::Error::kNone));
  for (int k = 0; k < 64 && !in.empty(); ++k) {
    enmpc::EnmpcInput<double> input;
    input.measured = {in.number(2), in.number(20), in.number(20), in.number(0.2), in.number(0.2)};
    input.load_force = in.number(400);
    const double w = in.number(2);
    bool input_finite = finite(input.measured) && std::isfinite(input.load_force);
    for (double& wi : input.w) {
      wi = in.byte() % 16 == 0 ? in.number(2) : w;
      input_finite = input_finite && std::isfinite(wi);
    }
    const enmpc::EnmpcDecision<double> d = controller.step(input);
    require(d.switch_state < enmpc::kSwitchStateCount);
    require(controller.applied() < enmpc::kSwitchStateCount);
    if (!valid || !input_finite) require(d.fault);
    require(std::isfinite(controller.integral_error()) || !valid);
  }
}

void fuzz_dtc(Bytes& in) {
  enmpc::DtcParams<double> p;
  p.model = fuzz_model(in);
  p.vdc = in.maybe(p.vdc, 400);
  p.Ts = in.maybe(p.Ts, 1e-4);
  p.flux_reference = in.maybe(p.flux_reference, 0.16);
  p.flux_band = in.maybe(p.flux_band, 0.01);
  p.force_band = in.maybe(p.force_band, 150);
  p.speed_kp = in.maybe(p.speed_kp, 700);
  p.speed_ki = in.maybe(p.speed_ki, 5e4);
  p.force_max = in.maybe(p.force_max, 700);
  enmpc::Dtc<double> controller;
  const bool valid = controller.configure(p) == enmpc::Error::kNone;
  require(valid == (p.validate() == enmpc::Error::kNone));
  for (int k = 0; k < 64 && !in.empty(); ++k) {
    const double ia = in.number(20), ib = in.number(20), v = in.number(2), w = in.number(2);
    const auto input = enmpc::measured_current_and_speed<double>({ia, ib}, v, w);
    const bool input_finite =
        std::isfinite(ia) && std::isfinite(ib) && std::isfinite(v) && std::isfinite(w);
    const enmpc::DtcDecision<double> d = controller.step(input);
    require(d.switch_state < enmpc::kSwitchStateCount);
    require(d.sector >= 0 && d.sector < 6);
    if (!valid || !input_finite) require(d.fault);
  }
}

void fuzz_foc(Bytes& in) {
  enmpc::FocParams<double> p;
  p.model = fuzz_model(in);
  p.vdc = in.maybe(p.vdc, 400);
  p.carrier_frequency = in.maybe(p.carrier_frequency, 5000);
  p.rotor_flux_reference = in.maybe(p.rotor_flux_reference, 0.2);
  p.speed_kp = in.maybe(p.speed_kp, 1076);
  p.speed_ki = in.maybe(p.speed_ki, 111200);
  p.force_max = in.maybe(p.force_max, 700);
  p.current_kp = in.maybe(p.current_kp, 15.8);
  p.current_ki = in.maybe(p.current_ki, 15840);
  p.current_max = in.maybe(p.current_max, 50);
  p.decoupling = in.byte() % 2 == 0;
  enmpc::Foc<double> controller;
  const bool valid = controller.configure(p) == enmpc::Error::kNone;
  require(valid == (p.validate() == enmpc::Error::kNone));
  for (int k = 0; k < 64 && !in.empty(); ++k) {
    const double ia = in.number(20), ib = in.number(20), v = in.number(2), w = in.number(2);
    const auto input = enmpc::measured_current_and_speed<double>({ia, ib}, v, w);
    const bool input_finite =
        std::isfinite(ia) && std::isfinite(ib) && std::isfinite(v) && std::isfinite(w);
    const enmpc::FocDecision<double> d = controller.step(input);
    require(d.pattern.count >= 1 && d.pattern.count <= enmpc::kMaxSwitchSegments);
    double total = 0;
    for (int i = 0; i < d.pattern.count; ++i) {
      require(d.pattern.segments[i].state < enmpc::kSwitchStateCount);
      require(d.pattern.segments[i].duration >= 0);
      total += d.pattern.segments[i].duration;
    }
    if (valid) {
      const double period = controller.carrier_period();
      require(std::fabs(total - period) <= 1e-9 * period);
    }
    if (!valid || !input_finite) require(d.fault);
    require(std::isfinite(controller.angle()));
  }
}

void fuzz_estimators(Bytes& in) {
  const enmpc::LimParameters<double> m = fuzz_model(in);
  if (m.validate() != enmpc::Error::kNone) return;  // set up from valid settings only
  const double Ts = 1e-4;
  enmpc::VoltageModelFluxEstimator<double> voltage_model(m, Ts);
  enmpc::DriftCompensationParams<double> dp;
  dp.correction =
      in.byte() % 2 ? enmpc::FluxCorrection::kLowPass : enmpc::FluxCorrection::kCurrentModel;
  dp.crossover = in.maybe(dp.crossover, 300);
  enmpc::DriftCompensatedFluxEstimator<double> drift_safe(m, Ts, dp);
  for (int k = 0; k < 64 && !in.empty(); ++k) {
    const enmpc::AlphaBeta<double> v{in.number(400), in.number(400)};
    const enmpc::AlphaBeta<double> i{in.number(20), in.number(20)};
    const double speed = in.number(2);
    voltage_model.update(v, i);
    (void)drift_safe.update(v, i, speed);
    (void)voltage_model.secondary_flux();
    (void)drift_safe.secondary_flux();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  switch (in.byte() % 4) {
    case 0:
      fuzz_enmpc(in);
      break;
    case 1:
      fuzz_dtc(in);
      break;
    case 2:
      fuzz_foc(in);
      break;
    default:
      fuzz_estimators(in);
      break;
  }
  return 0;
}
