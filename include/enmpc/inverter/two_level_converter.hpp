#pragma once
/// @file
/// The paper's two-level three-phase inverter (eqs 8-10, Table 1) as a Converter: the
/// reference model of the concept, forwarding to switch_state.hpp.

#include <array>
#include <cmath>

#include "enmpc/error.hpp"
#include "enmpc/inverter/converter.hpp"
#include "enmpc/inverter/switch_state.hpp"

namespace enmpc {

template <typename Scalar>
struct TwoLevelParameters {
  Scalar vdc = Scalar(400);  ///< dc-link voltage [V] (docs/model.md)

  Error validate() const {
    return std::isfinite(vdc) && vdc > 0 ? Error::kNone : Error::kTwoLevelNonPositiveVdc;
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

 private:
  Parameters parameters_{};
  std::array<AlphaBeta<Scalar>, kStateCount> voltages_{};
};

static_assert(Converter<TwoLevelConverter<double>>);
static_assert(Converter<TwoLevelConverter<float>>);

}  // namespace enmpc
