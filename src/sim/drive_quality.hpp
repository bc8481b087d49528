#pragma once
// The figures a drive engineer reads first (docs/metrics.md "Drive quality"), over a run's
// steady window, from the continuous plant trajectory: the closed loop hands every RK4
// sub-step point to this sink (plant_point.hpp) and every control period's energy ledger and
// leg transitions to period(). Memory does not grow with the duration: cumulative integrals,
// snapshotted at two revolutions of the flux angle.
//
// Method. Each point's primary current, secondary current and applied voltage are turned into
// the frame of the machine's flux (d along the flux, no trigonometry: cos = lambda_alpha/|lambda|).
// Over whole electrical periods a harmonic of order n != 1 turns at (n - 1) f1 in that frame
// and its mean is zero, so the mean of i_dq is the fundamental's phasor. The integrals use the
// segment quadrature of error_quadrature.hpp; the window is trimmed to whole periods at the
// first and last crossing of a multiple of 2 pi by the unwrapped flux angle (counted from the
// angle at the window's first segment end), each crossing interpolated linearly in the angle
// between segment ends. Amplitude-invariant alpha-beta (docs/machines.md): a balanced set's
// phase rms is |x_ab| / sqrt 2, so phase rms = sqrt(mean |i|^2 / 2).

#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "energy_ledger.hpp"
#include "plant_point.hpp"
#include "scenario.hpp"

namespace enmpc::sim {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

// Why a metric is null: its key (a literal of the metric table) and the reason, shared by the
// keys one cause nulls together (copied without allocating).
struct NullReason {
  std::string_view key;
  std::shared_ptr<const std::string> why;
};

// What the accumulator needs to know of the run.
struct DriveQualitySetup {
  double steady_from = 0, steady_until = 0;  // the window [s]
  // "" or why the window cannot be steady whatever the run does (empty; the reference or the
  // load changes inside it): every steady-state figure is then null with this reason.
  std::string window_reason;
  double rated_current = 0;        // phase rms [A] (the machine plug-in's)
  double harmonic_inductance = 0;  // the machine's leakage for the OPP floor [H]
  double vdc = 0;                  // eq (9)'s Vdc, the active-vector amplitude [V]
  double settle_band = 0;          // the speed error's window mean must stay within +- this [m/s]
};

// The setup of a validated scenario: its steady window (steady_window()), the nominal
// machine's rated current, Vdc and settling band.
DriveQualitySetup drive_quality_setup(const Scenario& scenario);

// The figures; NaN where null, with the reason in null_reasons under the metric's key.
struct DriveQuality {
  double steady_from = kNoValue, steady_until = kNoValue;  // the window asked for [s]
  double electrical_periods = kNoValue;                    // whole periods of the flux angle used
  double fundamental_frequency = kNoValue;                 // f1 [Hz]
  double modulation_index = kNoValue;         // v1 / (V_link / 2), V_link = 3/2 eq (9)'s Vdc
  double steady_switching_hz = kNoValue;      // device switching frequency in the window [Hz]
  double pulse_number = kNoValue;             // steady_switching_hz / f1
  double fundamental_current = kNoValue;      // I_1, phase rms [A]
  double phase_current_rms = kNoValue;        // I_rms, phase rms [A]
  double harmonic_current = kNoValue;         // I_h = sqrt(I_rms^2 - I_1^2) [A]
  double current_thd = kNoValue;              // I_h / I_1 [%]
  double current_tdd = kNoValue;              // I_h / I_rated [%]
  double rated_current = kNoValue;            // I_rated, phase rms [A]
  double harmonic_current_opp = kNoValue;     // the OPP floor's I_h at m, f1, N [A]
  double harmonic_current_vs_opp = kNoValue;  // harmonic_current / harmonic_current_opp
  double stator_copper_loss = kNoValue;       // mean over the window [W]
  double stator_copper_fundamental = kNoValue;
  double stator_copper_harmonic = kNoValue;
  double secondary_copper_loss = kNoValue;
  double secondary_copper_fundamental = kNoValue;
  double secondary_copper_harmonic = kNoValue;
  double harmonic_copper_loss = kNoValue;     // stator + secondary harmonic parts [W]
  double inverter_loss = kNoValue;            // switching + conduction [W]
  double total_loss = kNoValue;               // machine + inverter losses [W]
  double mechanical_output_power = kNoValue;  // force x speed less friction: to the load [W]
  double efficiency = kNoValue;               // output / (output + total loss) [%]
  double min_speed = kNoValue;                // lowest speed at any point of the run
  double max_reverse_excursion = kNoValue;    // furthest position behind the start, >= 0
  std::vector<NullReason> null_reasons;
};

class DriveQualityAccumulator final : public PlantPointSink {
 public:
  explicit DriveQualityAccumulator(DriveQualitySetup setup);

  void point(const PlantPoint& p) override;
  // Control period [t, t + period) [s] with its leg transitions (all legs) and energy.
  void period(double t, double period, int transitions, const EnergyLedger& energy);
  DriveQuality finish() const;

 private:
  // The integrals over the trajectory, in one array so a snapshot is a copy.
  enum Integral : std::size_t {
    kTime,
    kCurrentD,
    kCurrentQ,
    kCurrentSq,
    kSecondaryD,
    kSecondaryQ,
    kSecondarySq,
    kVoltageD,
    kVoltageQ,
    kSpeedError,
    kIntegrals
  };
  struct Sums {
    double v[kIntegrals] = {};
  };
  struct Mark {  // the trajectory at a segment end or an interpolated crossing
    double t = 0, angle = 0;
    Sums sums;
  };

  void segment_end(const PlantPoint& p);

  DriveQualitySetup setup_;
  // Whole run.
  bool any_point_ = false;
  double min_speed_ = 0;
  double position_ = 0, segment_start_position_ = 0, segment_position_ = 0;
  double previous_speed_ = 0, max_reverse_ = 0, last_t_ = 0;
  // The segment in progress: its weighted integrals and the position's Simpson integral.
  Sums segment_{};
  double segment_speed_integral_ = 0;
  // Window.
  bool started_ = false;            // the first segment end in the window has been seen
  bool ended_ = false;              // a segment end beyond the window has been seen
  double origin_t_ = 0;             // the window's first segment end [s]
  Mark last_end_{};                 // the last segment end in the window (angle from the origin)
  Sums total_{};                    // cumulative from the origin
  double flux_x_ = 0, flux_y_ = 0;  // flux at the last segment end [Wb]
  Mark last_crossing_{};            // the last crossing of a multiple of 2 pi, if any
  long revolutions_ = 0;            // that multiple (signed); 0: none yet
  double window_periods_ = 0;       // control periods in the window [s]
  long window_transitions_ = 0;     // their leg transitions
  EnergyLedger window_energy_{};
};

}  // namespace enmpc::sim
