#pragma once
// The C interfaces' built-in secondary-flux estimator (eq 15) fed from sampled currents: a
// current no machine on the drive can carry (non-finite, or beyond the plausibility bound) is a
// sensor fault, so the estimator skips it and integrates the periods it missed, at their mean
// voltage, at the next usable sample. No heap, no exceptions, no I/O.

#include <cstdint>

#include "enmpc/estimation/voltage_model_flux_estimator.hpp"
#include "enmpc/model/lim_parameters.hpp"

namespace enmpc::capi {

template <typename Real>
class SampledFluxEstimator {
 public:
  // `current_bound` [A]: |i| above it is a sensor fault.
  void configure(const LimParameters<Real>& model, Real Ts, Real current_bound) {
    estimator_ = VoltageModelFluxEstimator<Real>(model, Ts);  // eq 15
    Ts_ = Ts;
    current_bound_sq_ = current_bound * current_bound;
    reset();
  }
  // Back to zero flux at the next usable current.
  void reset() {
    started_ = false;
    skipped_periods_ = 0;
    skipped_voltage_integral_ = {};
  }
  // Whether `current` is a current of the machine (false for NaN and infinity).
  bool usable(AlphaBeta<Real> current) const {
    return current.alpha * current.alpha + current.beta * current.beta <= current_bound_sq_;
  }
  // The sample at instant k: `current`, after `voltage` [V] was applied over the period that
  // just ended (its mean, eq 9).
  void sample(AlphaBeta<Real> voltage, AlphaBeta<Real> current) {
    const bool good = usable(current);
    if (!started_) {
      if (good) {
        estimator_.reset(current);  // zero primary flux at the first usable current
        started_ = true;
      }
      return;
    }
    if (!good) {
      skipped_voltage_integral_.alpha += Ts_ * voltage.alpha;
      skipped_voltage_integral_.beta += Ts_ * voltage.beta;
      ++skipped_periods_;
    } else if (skipped_periods_ == 0) {
      estimator_.update(voltage, current);
    } else {
      // The periods of the unusable samples and this one: their mean voltage over their time.
      const Real dt = Ts_ * Real(skipped_periods_ + 1);
      const AlphaBeta<Real> mean{(skipped_voltage_integral_.alpha + Ts_ * voltage.alpha) / dt,
                                 (skipped_voltage_integral_.beta + Ts_ * voltage.beta) / dt};
      estimator_.update(mean, current, dt);
      skipped_periods_ = 0;
      skipped_voltage_integral_ = {};
    }
  }
  bool started() const { return started_; }
  AlphaBeta<Real> secondary_flux() const { return estimator_.secondary_flux(); }

 private:
  VoltageModelFluxEstimator<Real> estimator_{};
  Real Ts_{};
  Real current_bound_sq_{};
  bool started_ = false;
  std::uint32_t skipped_periods_ = 0;
  AlphaBeta<Real> skipped_voltage_integral_{};
};

}  // namespace enmpc::capi
