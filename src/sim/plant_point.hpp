#pragma once
// The plant between the control instants, point by point: the closed loop hands every RK4
// sub-step point of every constant-switching segment to a PlantPointSink as it is produced,
// with the quadrature position (j of n intervals of dt, error_quadrature.hpp) so a sink can
// integrate over the continuous trajectory exactly as the speed-error integral does. The
// drive-quality figures (current spectrum, losses, energy balance) are built on it.

#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/model/lim_state.hpp"
#include "enmpc/model/power_flows.hpp"

namespace enmpc::sim {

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
  PowerFlows<double> power;             // zero for a machine that does not model its power flows
};

class PlantPointSink {
 public:
  virtual ~PlantPointSink() = default;
  virtual void point(const PlantPoint& p) = 0;
};

}  // namespace enmpc::sim
