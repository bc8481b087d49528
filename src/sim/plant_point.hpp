#pragma once
// The plant between the control instants, point by point: the closed loop hands every RK4
// sub-step point of every constant-switching segment to a PlantPointSink as it is produced,
// with the quadrature position (j of n intervals of dt, error_quadrature.hpp) so a sink can
// integrate over the continuous trajectory exactly as the speed-error integral does. The
// drive-quality figures (current spectrum, losses, energy balance) are built on it.

#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/model/lim_state.hpp"

namespace enmpc::sim {

// Instantaneous power flows of the machine at a point, in the physical (three-phase) units of
// docs/model.md [W]; filled by machines that model them, zero otherwise.
struct PowerFlows {
  double electrical_input = 0;   // p = sum over phases v_x i_x
  double stator_copper = 0;      // primary copper loss
  double secondary_copper = 0;   // secondary (rotor, reaction plate) copper loss
  double other_loss = 0;         // any other loss the model has (e.g. end-effect eddy currents)
  double magnetic_power = 0;     // rate of change of the stored magnetic energy
  double mechanical_output = 0;  // F v (or T w): electromagnetic power to the mover
  double friction = 0;           // viscous friction loss
};

struct PlantPoint {
  double t = 0;                       // the point's time [s]
  int j = 0, n = 1;                   // point j of the segment's n sub-steps (error_quadrature.hpp)
  double dt = 0;                      // sub-step length [s]
  SwitchIndex u = 0;                  // switch state held over the segment
  AlphaBeta<double> voltage;          // applied primary voltage [V]
  AlphaBeta<double> primary_current;  // [A]
  AlphaBeta<double> secondary_current;  // [A]; zero for a machine without one (PMSM)
  AlphaBeta<double> flux;               // the machine's flux() [Wb]
  double speed = 0;                     // [m/s] or [rad/s]
  double reference = 0;                 // speed reference at t
  double thrust = 0;                    // [N] or [N m]
  double load = 0;                      // [N] or [N m]
  PowerFlows power;
};

class PlantPointSink {
 public:
  virtual ~PlantPointSink() = default;
  virtual void point(const PlantPoint& p) = 0;
};

}  // namespace enmpc::sim
