#pragma once
// Where the closed loop puts its rows: one TraceRow per control step, handed to a TraceSink as
// it is produced, so a run of any length needs memory for one row, not for all of them.

#include <array>
#include <vector>

#include "enmpc/model/lim_state.hpp"
#include "plant_point.hpp"

namespace enmpc::sim {

// One control step k: plant state at t = k Tc, switching applied over [t, t+Tc), load at t.
struct TraceRow {
  double t;                      // [s]
  double w;                      // speed reference [m/s]
  LimState<double> x;            // true plant state
  AlphaBeta<double> lambda_est;  // secondary-flux estimate at t [Wb]
  // Fraction of the period each leg spends up (u_i = 1): the switch state itself (0 or 1) for
  // ENMPC and DTC, the duty cycle for PWM.
  std::array<double, 3> u;
  int transitions;  // leg transitions during [t, t+Tc), including the one entering the period
  double F_e;       // electromagnetic force [N] (eq 6)
  double F_L;       // load force [N]
  // Neutral-point voltage of a converter with one (NPC) at t [V]; 0 without one.
  double v_np = 0;
};

// Receives the rows of a run, once per control step and in order. row() may throw to abort
// the run (a writer whose disk is full); simulate() lets the exception through.
class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void row(const TraceRow& row) = 0;
  // A sink that also wants every plant sub-step point (plant_point.hpp) returns where they go.
  virtual PlantPointSink* plant_points() { return nullptr; }
};

// Keeps every row in memory: for tests and short runs only (memory grows with duration).
class TraceRecorder : public TraceSink {
 public:
  void row(const TraceRow& row) override { rows.push_back(row); }
  std::vector<TraceRow> rows;
};

// Hands each row to several sinks in turn.
class TraceTee : public TraceSink {
 public:
  explicit TraceTee(std::vector<TraceSink*> sinks) : sinks_(std::move(sinks)) {}
  void row(const TraceRow& row) override {
    for (TraceSink* sink : sinks_) sink->row(row);
  }

 private:
  std::vector<TraceSink*> sinks_;
};

}  // namespace enmpc::sim
