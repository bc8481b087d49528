#pragma once
/// @file
/// The Measurement of a controller of the LIM family on the two-level inverter (DTC, FOC, the
/// LIM's ENMPC): the LIM state as the drive sees it and the speed reference.

#include "enmpc/control/controller.hpp"
#include "enmpc/inverter/two_level_converter.hpp"
#include "enmpc/model/lim_state.hpp"

namespace enmpc {

template <typename Scalar>
using LimMeasurement =
    Measurement<Scalar, LimState<Scalar>, typename TwoLevelConverter<Scalar>::State>;

/// What a controller that measures current and speed only (DTC, FOC) is given: primary
/// current i [A], speed v [m/s] and the reference w(k) [m/s]; the flux entries stay 0.
template <typename Scalar>
constexpr LimMeasurement<Scalar> measured_current_and_speed(AlphaBeta<Scalar> i, Scalar v,
                                                            Scalar w) {
  LimMeasurement<Scalar> m;
  m.measured.i_alpha = i.alpha;
  m.measured.i_beta = i.beta;
  m.measured.v = v;
  m.w[0] = w;
  return m;
}

}  // namespace enmpc
