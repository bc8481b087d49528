#pragma once
/// @file
/// The controller concept: what every controller of the core is given at sampling instant k
/// (Fig. 2: the measured machine state, the converter's own state, the load, the speed
/// reference over the prediction), what it returns (the switching over the coming period and a
/// fault flag), and the counters a loop reports. One step shape and one error type (error.hpp)
/// for every controller, after ODrive's controllers sharing one update() and one error type.
///
/// configure() is not part of the concept: its arguments differ per controller (ENMPC takes its
/// settings, a machine model and a converter model), but it always returns an Error and never
/// throws; with an invalid setting the controller stays in a fault state in which every step
/// returns a valid switch state with the fault flag raised.

#include <array>
#include <concepts>
#include <cstdint>
#include <type_traits>

#include "enmpc/error.hpp"
#include "enmpc/inverter/switching_pattern.hpp"

namespace enmpc {

/// Entries of Measurement::w: w(k) and the ends of up to 16 prediction steps, plus one period
/// of computation delay (ENMPC_MAX_REFERENCES of the C interface).
inline constexpr int kMaxReferences = 18;

/// What a controller is given at instant k.
template <typename Scalar, typename MachineState, typename ConverterState>
struct Measurement {
  /// The machine state as the drive sees it: currents, speed and angle measured, flux
  /// estimated (or the plant's true flux when told so).
  MachineState measured{};
  /// The converter's own measured state (a neutral-point voltage; empty for two levels).
  ConverterState converter{};
  /// Load force [N] or torque [N m]; read only by the controllers told to use it.
  Scalar load{};
  /// Speed reference: w[i] = w(k + reference_time(i) Ts), w[0] = w(k); entries from
  /// reference_count() on are not read.
  std::array<Scalar, kMaxReferences> w{};
};

/// What a controller decided at instant k; every controller's decision derives from it.
template <typename Scalar>
struct Decision {
  /// What the converter applies over the coming period (with a computation delay: the state
  /// already committed one period ago).
  SwitchingPattern<Scalar> pattern{};
  /// The input or the settings were unusable: `pattern` is a safe state (a zero vector).
  bool fault = false;
};

/// What a controller counts over a run (since configure() or its last reset).
struct StepCounters {
  std::uint32_t fault_steps = 0;             ///< steps given unusable input or settings
  std::uint32_t infeasible_steps = 0;        ///< no decision kept the limits (ENMPC)
  std::uint32_t budget_exhausted_steps = 0;  ///< the node budget ran out (ENMPC anytime mode)
  std::uint64_t nodes = 0;                   ///< prediction steps spent in all (ENMPC)
};

namespace detail {
template <typename T>
struct IsMeasurement : std::false_type {};
template <typename Scalar, typename MachineState, typename ConverterState>
struct IsMeasurement<Measurement<Scalar, MachineState, ConverterState>> : std::true_type {};
}  // namespace detail

/// A controller: one step per sampling period from a Measurement to a Decision.
///  - step(input): the decision at instant k; never throws, never allocates, and given
///    nonsense (NaN, Inf) returns a valid switch state with the fault flag raised;
///  - error(): why the last configure() failed, Error::kNone if it did not;
///  - period(): the sampling period Ts [s];
///  - reference_count(), reference_time(i): how many entries of Measurement::w it reads, and
///    the time of entry i after t_k in sampling periods;
///  - counters(): what it counted.
template <typename T>
concept Controller = requires(T controller, const T& configured, const typename T::Input& input,
                              int i) {
  typename T::Scalar;
  typename T::Input;
  typename T::Output;
  requires detail::IsMeasurement<typename T::Input>::value;
  requires std::derived_from<typename T::Output, Decision<typename T::Scalar>>;
  { controller.step(input) } -> std::same_as<typename T::Output>;
  { configured.error() } -> std::same_as<Error>;
  { configured.period() } -> std::same_as<typename T::Scalar>;
  { configured.reference_count() } -> std::same_as<int>;
  { configured.reference_time(i) } -> std::same_as<int>;
  { configured.counters() } -> std::same_as<StepCounters>;
};

}  // namespace enmpc
