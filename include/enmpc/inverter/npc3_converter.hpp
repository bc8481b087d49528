#pragma once
/// @file
/// The three-level neutral-point-clamped (NPC) inverter as a Converter: 27 switch states, two
/// dc-link capacitors and the neutral-point voltage they leave (docs/converters.md).
///
/// Circuit: the dc link is the rails P and N with two capacitors C1 = C2 = C in series, C1
/// from P to the neutral point O, C2 from O to N, fed by a stiff source of Vdc across P-N.
/// Each leg connects its phase to P (level +1), O (level 0) or N (level -1).
///
/// Neutral-point voltage: v_np = v_O - (v_P + v_N)/2, the potential of O above the dc-link
/// midpoint. With v_C1 = v_P - v_O and v_C2 = v_O - v_N (v_C1 + v_C2 = Vdc):
///   v_C1 = Vdc/2 - v_np,  v_C2 = Vdc/2 + v_np,  v_np = (v_C2 - v_C1)/2.
/// Leg (pole) voltage measured from O: +1 -> +v_C1 = Vdc/2 - v_np, 0 -> 0, -1 -> -v_C2 =
/// -(Vdc/2 + v_np): the deviation moves both outer levels. Measured from the midpoint it is
/// +Vdc/2, v_np, -Vdc/2; the two differ by a common-mode voltage that the alpha-beta
/// projection cancels, and the midpoint form is the one computed below.
///
/// Primary voltage: the projection of eq (9) applied to the three pole voltages v_a, v_b, v_c,
///   V_alpha = v_a - (v_b + v_c)/2,  V_beta = (sqrt3/2) (v_c - v_b)
/// (eq 9's matrix with its 3/2 factor), so a large vector such as (+1,-1,-1) is the two-level
/// (1,0,0) of eq (9): magnitude Vdc. With v_np = 0 the 27 states give the 19 distinct vectors
/// of the three-level hexagon: 0 (3 states), small Vdc/2 (12 states, 6 vectors, each a
/// P-type/N-type pair), medium (sqrt3/2) Vdc (6), large Vdc (6). (In the amplitude-invariant
/// 2/3 convention these are 0, Vdc/3, Vdc/sqrt3 and 2Vdc/3.)
///
/// Neutral-point current: i_np = sum of the phase currents of the legs at level 0 (phase
/// current positive out of the inverter into the machine), drawn out of O. KCL at O with
/// C dv_C1/dt = i_C1 (P to O), C dv_C2/dt = i_C2 (O to N): i_C1 - i_C2 = i_np; the stiff
/// source keeps v_C1 + v_C2 = Vdc, so i_C1 = -i_C2 = i_np/2 and
///   dv_np/dt = -i_np / (2C)
/// in physical volts. v_np, like Vdc and every voltage here, is on eq (9)'s scale, 2/3 of the
/// physical value (converter.hpp, docs/model.md), so the code integrates -i_np / (3C).
/// A P-type small vector (one leg at +1, the others at 0) and its N-type twin (one leg at 0,
/// the others at -1) give the same voltage with v_np = 0 but opposite i_np: the redundancy a
/// balancing controller uses.
///
/// Switchings: per leg |level change|, so 0 -> +-1 counts 1; -1 <-> +1 on any leg (both
/// outer devices switching at once, a 2 Vdc/2 step across one leg) is forbidden as a hard
/// constraint (allowed() false); transitions() still reports 2 for such a leg.

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "enmpc/error.hpp"

#include "enmpc/inverter/converter.hpp"
#include "enmpc/inverter/device_losses.hpp"
#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/model/lim_state.hpp"

namespace enmpc {

template <typename Scalar>
struct Npc3Parameters {
  /// Dc-link voltage P-N [V]: the two-level default (docs/model.md), so the large vectors are
  /// the two-level active vectors and npc3 only adds the medium, small and extra zero ones.
  Scalar vdc = Scalar(400);
  /// Each dc-link capacitor, C1 = C2 [F]. 1 mF: at the 50 A current limit the neutral point
  /// moves at most 50 A x 100 us / (2 x 1 mF) = 2.5 V physical per sampling period (0.83 % of
  /// the physical 300 V per capacitor),
  /// so an unbalanced sequence shows within a few periods, well inside any capacitor's rating
  /// (docs/converters.md).
  Scalar capacitance = Scalar(1e-3);
  /// Each of the twelve switches and the six clamping diodes (device_losses.hpp; a clamping
  /// diode conducts like a switch's diode).
  DeviceParameters<Scalar> device{};

  Error validate() const {
    if (!(std::isfinite(vdc) && vdc > 0)) return Error::kNpc3NonPositiveVdc;
    if (!(std::isfinite(capacitance) && capacitance > 0)) return Error::kNpc3NonPositiveCapacitance;
    return device.validate();
  }
};

/// Leg levels (a, b, c), each -1, 0 or +1.
struct LegLevels {
  std::int8_t a, b, c;
  friend constexpr bool operator==(LegLevels, LegLevels) = default;
};

inline constexpr int kNpc3StateCount = 27;

/// Index order: u = 9 (l_a + 1) + 3 (l_b + 1) + (l_c + 1), so index 0 is (-1,-1,-1), 13 is
/// (0,0,0), 26 is (+1,+1,+1), and the lexicographic order of level triples is index order.
constexpr LegLevels npc3_levels(SwitchIndex u) {
  return {static_cast<std::int8_t>(u / 9 - 1), static_cast<std::int8_t>((u / 3) % 3 - 1),
          static_cast<std::int8_t>(u % 3 - 1)};
}
constexpr SwitchIndex npc3_index(LegLevels l) {
  return static_cast<SwitchIndex>(9 * (l.a + 1) + 3 * (l.b + 1) + (l.c + 1));
}

template <typename ScalarT>
class Npc3Converter {
 public:
  using Scalar = ScalarT;
  using Parameters = Npc3Parameters<Scalar>;
  /// The converter's own state: the neutral-point voltage (C1 and C2 follow from it and Vdc).
  struct State {
    Scalar v_np{};  ///< v_O - (v_P + v_N)/2 [V]
    bool is_finite() const { return std::isfinite(v_np); }
  };
  static constexpr const char* kName = "npc3";
  static constexpr int kStateCount = kNpc3StateCount;
  static constexpr int kLegs = 3;
  /// All legs clamped to O: a zero vector from which every state is one allowed step away.
  static constexpr SwitchIndex kInitialState = 13;

  constexpr Npc3Converter() : Npc3Converter(Parameters{}) {}
  constexpr explicit Npc3Converter(const Parameters& p) { configure(p); }
  constexpr void configure(const Parameters& p) {
    parameters_ = p;
    half_vdc_ = p.vdc / Scalar(2);
    // Physically d(v_np)/dt = -i_np/(2C); v_np is on eq (9)'s scale, 1/kPhysicalPerEq9 of it.
    np_rate_ = Scalar(-1) / (Scalar(2) * kPhysicalPerEq9<Scalar> * p.capacitance);
  }
  constexpr const Parameters& parameters() const { return parameters_; }

  /// Upper capacitor voltage v_C1 = Vdc/2 - v_np [V].
  constexpr Scalar upper_capacitor_voltage(const State& s) const { return half_vdc_ - s.v_np; }
  /// Lower capacitor voltage v_C2 = Vdc/2 + v_np [V].
  constexpr Scalar lower_capacitor_voltage(const State& s) const { return half_vdc_ + s.v_np; }
  /// The balancing target of the cost: v_np [V] (0 when C1 and C2 share Vdc equally).
  constexpr Scalar neutral_point_voltage(const State& s) const { return s.v_np; }

  /// Pole voltage of a leg at `level`, measured from the dc-link midpoint [V].
  constexpr Scalar pole_voltage(int level, const State& s) const {
    return level > 0 ? half_vdc_ : (level < 0 ? -half_vdc_ : s.v_np);
  }

  constexpr AlphaBeta<Scalar> voltage(SwitchIndex u, const State& s) const {
    const LegLevels l = npc3_levels(u);
    const Scalar va = pole_voltage(l.a, s), vb = pole_voltage(l.b, s), vc = pole_voltage(l.c, s);
    const Scalar half_sqrt3 = std::numbers::sqrt3_v<Scalar> / Scalar(2);
    return {va - (vb + vc) / Scalar(2), half_sqrt3 * (vc - vb)};  // eq 9's projection
  }

  /// Sum over legs of |level change|.
  constexpr int transitions(SwitchIndex from, SwitchIndex to) const {
    const LegLevels f = npc3_levels(from), t = npc3_levels(to);
    return magnitude(f.a - t.a) + magnitude(f.b - t.b) + magnitude(f.c - t.c);
  }
  /// False when some leg would jump -1 <-> +1.
  constexpr bool allowed(SwitchIndex from, SwitchIndex to) const {
    const LegLevels f = npc3_levels(from), t = npc3_levels(to);
    return magnitude(f.a - t.a) < 2 && magnitude(f.b - t.b) < 2 && magnitude(f.c - t.c) < 2;
  }
  constexpr int leg_level(SwitchIndex u, int leg) const {
    const LegLevels l = npc3_levels(u);
    return leg == 0 ? l.a : (leg == 1 ? l.b : l.c);
  }

  /// i_np: the phase currents of the legs at level 0, drawn out of O [A].
  constexpr Scalar neutral_point_current(SwitchIndex u, ThreePhase<Scalar> i) const {
    const LegLevels l = npc3_levels(u);
    Scalar sum = Scalar(0);
    if (l.a == 0) sum += i.a;
    if (l.b == 0) sum += i.b;
    if (l.c == 0) sum += i.c;
    return sum;
  }

  /// dv_np/dt [V/s] with phase currents i: -i_np/(2C) physically, -i_np/(3C) on eq (9)'s
  /// scale (kPhysicalPerEq9).
  constexpr Scalar neutral_point_rate(SwitchIndex u, ThreePhase<Scalar> i) const {
    return np_rate_ * neutral_point_current(u, i);
  }
  /// v_np after dt with u and i held: exact for a constant current.
  constexpr State advance(const State& s, SwitchIndex u, ThreePhase<Scalar> i, Scalar dt) const {
    return {s.v_np + dt * neutral_point_rate(u, i)};
  }

  /// Physical dc-link voltage P-N, (3/2) Vdc [V] (converter.hpp, docs/model.md).
  constexpr Scalar link_voltage() const { return kPhysicalPerEq9<Scalar> * parameters_.vdc; }
  /// Current the stiff source delivers into P: the legs at P draw i_P, and the capacitors
  /// split i_np so that C1 carries i_np/2 from P (KCL with v_C1 + v_C2 held): i_P + i_np/2 [A].
  constexpr Scalar dc_link_current(SwitchIndex u, const State&, ThreePhase<Scalar> i) const {
    const LegLevels l = npc3_levels(u);
    Scalar upper = Scalar(0);
    if (l.a > 0) upper += i.a;
    if (l.b > 0) upper += i.b;
    if (l.c > 0) upper += i.c;
    return upper + neutral_point_current(u, i) / Scalar(2);
  }
  /// (C/2)(v_C1^2 + v_C2^2) in physical volts [J].
  constexpr Scalar capacitor_energy(const State& s) const {
    const Scalar upper = kPhysicalPerEq9<Scalar> * upper_capacitor_voltage(s);
    const Scalar lower = kPhysicalPerEq9<Scalar> * lower_capacitor_voltage(s);
    return parameters_.capacitance * (upper * upper + lower * lower) / Scalar(2);
  }
  /// Per leg two devices conduct: at +1 the two upper IGBTs (i > 0) or their diodes (i < 0),
  /// at -1 the two lower ones (IGBTs for i < 0), at 0 a clamping diode and an inner IGBT [W].
  constexpr Scalar conduction_loss(SwitchIndex u, ThreePhase<Scalar> i) const {
    const LegLevels l = npc3_levels(u);
    const int levels[] = {l.a, l.b, l.c};
    const Scalar currents[] = {i.a, i.b, i.c};
    const DeviceParameters<Scalar>& d = parameters_.device;
    Scalar loss = Scalar(0);
    for (int leg = 0; leg < 3; ++leg) {
      const Scalar current = currents[leg];
      const Scalar magnitude = current < 0 ? -current : current;
      if (levels[leg] == 0) {
        loss += igbt_conduction(d, magnitude) + diode_conduction(d, magnitude);
      } else {
        const bool igbt = (levels[leg] > 0) == (current > 0);
        loss += Scalar(2) * (igbt ? igbt_conduction(d, magnitude) : diode_conduction(d, magnitude));
      }
    }
    return loss;
  }
  /// Every level step of a leg commutates its phase current against one capacitor, Vdc/2
  /// physical [J] (a forbidden -1 <-> +1 counts two steps).
  constexpr Scalar switching_energy(SwitchIndex from, SwitchIndex to, ThreePhase<Scalar> i) const {
    const LegLevels f = npc3_levels(from), t = npc3_levels(to);
    const int steps[] = {t.a - f.a, t.b - f.b, t.c - f.c};
    const Scalar currents[] = {i.a, i.b, i.c};
    const Scalar half_link = link_voltage() / Scalar(2);
    Scalar energy = Scalar(0);
    for (int leg = 0; leg < 3; ++leg)
      if (steps[leg] != 0)
        energy += transition_energy(parameters_.device, steps[leg], currents[leg], half_link);
    return energy;
  }

 private:
  static constexpr int magnitude(int x) { return x < 0 ? -x : x; }

  Parameters parameters_{};
  Scalar half_vdc_{};  ///< Vdc/2 [V]
  Scalar np_rate_{};   ///< -1/(2 (3/2) C) [V/(A s)], eq (9)'s scale
};

static_assert(Converter<Npc3Converter<double>>);
static_assert(Converter<Npc3Converter<float>>);
static_assert(HasDcLink<Npc3Converter<double>>);

}  // namespace enmpc
