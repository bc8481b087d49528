#pragma once
/// @file
/// The paper's two-level three-phase inverter (eqs 8-10, Table 1) as a Converter: the
/// reference model of the concept, forwarding to switch_state.hpp.

#include <array>
#include <cmath>

#include "enmpc/error.hpp"
#include "enmpc/inverter/converter.hpp"
#include "enmpc/inverter/device_losses.hpp"
#include "enmpc/inverter/switch_state.hpp"

namespace enmpc {

template <typename Scalar>
struct TwoLevelParameters {
  Scalar vdc = Scalar(400);           ///< dc-link voltage of eq (9) [V] (docs/model.md)
  DeviceParameters<Scalar> device{};  ///< each of the six switches (device_losses.hpp)

  Error validate() const {
    if (!(std::isfinite(vdc) && vdc > 0)) return Error::kTwoLevelNonPositiveVdc;
    return device.validate();
  }
};

template <typename ScalarT>
class TwoLevelConverter {
 public:
  using Scalar = ScalarT;
  using Parameters = TwoLevelParameters<Scalar>;
  struct State {};  ///< a stiff dc link: no state of its own
  static constexpr const char* kName = "2l";
  static constexpr int kStateCount = kSwitchStateCount;  ///< the set U of eq (10)
  static constexpr int kLegs = 3;
  static constexpr SwitchIndex kInitialState = kZeroLow;  ///< all lower switches on

  constexpr TwoLevelConverter() : TwoLevelConverter(Parameters{}) {}
  constexpr explicit TwoLevelConverter(const Parameters& p) { configure(p); }
  constexpr void configure(const Parameters& p) {
    parameters_ = p;
    voltages_ = voltage_table(p.vdc);  // eq 9
  }
  constexpr const Parameters& parameters() const { return parameters_; }

  constexpr AlphaBeta<Scalar> voltage(SwitchIndex u, const State&) const { return voltages_[u]; }
  constexpr int transitions(SwitchIndex from, SwitchIndex to) const {
    return kTransitionTable[from][to];  // Table 1
  }
  constexpr bool allowed(SwitchIndex, SwitchIndex) const { return true; }
  constexpr int leg_level(SwitchIndex u, int leg) const {
    const SwitchVector s = kSwitchStates[u];  // eq 10
    return leg == 0 ? s.u1 : (leg == 1 ? s.u2 : s.u3);
  }
  constexpr State advance(const State& s, SwitchIndex, ThreePhase<Scalar>, Scalar) const {
    return s;
  }

  /// Physical dc-link voltage (3/2) Vdc [V] (converter.hpp, docs/model.md).
  constexpr Scalar link_voltage() const { return kPhysicalPerEq9<Scalar> * parameters_.vdc; }
  /// Current out of the positive rail: the phase currents of the legs up, sum u_x i_x [A].
  /// With pole voltages +-link/2 and i_a + i_b + i_c = 0, link x it = sum v_x i_x.
  constexpr Scalar dc_link_current(SwitchIndex u, const State&, ThreePhase<Scalar> i) const {
    const SwitchVector v = kSwitchStates[u];
    return (v.u1 ? i.a : Scalar(0)) + (v.u2 ? i.b : Scalar(0)) + (v.u3 ? i.c : Scalar(0));
  }
  constexpr Scalar capacitor_energy(const State&) const { return Scalar(0); }
  /// Per leg one device conducts: the IGBT when the current flows the way the leg's on
  /// switch drives it (up and i > 0, down and i < 0), else the diode of the same position [W].
  constexpr Scalar conduction_loss(SwitchIndex u, ThreePhase<Scalar> i) const {
    const Scalar currents[] = {i.a, i.b, i.c};
    Scalar loss = Scalar(0);
    for (int leg = 0; leg < 3; ++leg) {
      const Scalar current = currents[leg];
      const Scalar magnitude = current < 0 ? -current : current;
      const bool igbt = (leg_level(u, leg) == 1) == (current > 0);
      loss += igbt ? igbt_conduction(parameters_.device, magnitude)
                   : diode_conduction(parameters_.device, magnitude);
    }
    return loss;
  }
  /// Every leg that changes commutates its phase current against the whole link [J].
  constexpr Scalar switching_energy(SwitchIndex from, SwitchIndex to, ThreePhase<Scalar> i) const {
    const Scalar currents[] = {i.a, i.b, i.c};
    Scalar energy = Scalar(0);
    for (int leg = 0; leg < 3; ++leg) {
      const int step = leg_level(to, leg) - leg_level(from, leg);
      if (step != 0)
        energy += transition_energy(parameters_.device, step, currents[leg], link_voltage());
    }
    return energy;
  }

 private:
  Parameters parameters_{};
  std::array<AlphaBeta<Scalar>, kStateCount> voltages_{};
};

static_assert(Converter<TwoLevelConverter<double>>);
static_assert(Converter<TwoLevelConverter<float>>);
static_assert(HasDcLink<TwoLevelConverter<double>>);

}  // namespace enmpc
