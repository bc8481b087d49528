#pragma once
// The drive's energy over an interval (one control period, a window, a run), every term in
// joules of the physical three-phase drive (docs/model.md): what the DC link delivered and
// where it went. The balance dc_input = losses + stored-energy changes + mechanical work holds
// to the plant integration's accuracy (tests/test_energy_balance.cpp).

#include <cmath>

namespace enmpc::sim {

struct EnergyLedger {
  // Integral of v_dc i_dc: from the DC link into the converter [J]. The plant sees ideal
  // switches, so the link supplies the ideal converter's power plus the device losses.
  double dc_input = 0;
  double switching_loss = 0;     // device switching energy of the transitions in the interval [J]
  double conduction_loss = 0;    // IGBT and diode conduction loss [J]
  double capacitor_energy = 0;   // change of the DC-link capacitors' stored energy (NPC) [J]
  double stator_copper = 0;      // [J]
  double secondary_copper = 0;   // [J]
  double other_loss = 0;         // the machine's further losses (end effects) [J]
  double magnetic_energy = 0;    // change of the machine's stored magnetic energy [J]
  double mechanical_output = 0;  // electromagnetic work on the mover, friction included [J]
  double friction = 0;           // viscous friction loss, part of mechanical_output [J]
  // Energy the end-effect model's quasi-static f(Q(v)) leaves out of its equations,
  // -integral (dW/dv)(dv/dt) dt (power_flows.hpp); 0 for every other machine [J].
  double quasi_static_gap = 0;

  double inverter_loss() const { return switching_loss + conduction_loss; }
  double machine_loss() const { return stator_copper + secondary_copper + other_loss + friction; }
  // dc_input minus everything it went to; 0 for an exact model and integration [J].
  double residual() const {
    return dc_input - (inverter_loss() + capacitor_energy + stator_copper + secondary_copper +
                       other_loss + magnetic_energy + mechanical_output + quasi_static_gap);
  }
  EnergyLedger& operator+=(const EnergyLedger& o) {
    dc_input += o.dc_input;
    switching_loss += o.switching_loss;
    conduction_loss += o.conduction_loss;
    capacitor_energy += o.capacitor_energy;
    stator_copper += o.stator_copper;
    secondary_copper += o.secondary_copper;
    other_loss += o.other_loss;
    magnetic_energy += o.magnetic_energy;
    mechanical_output += o.mechanical_output;
    friction += o.friction;
    quasi_static_gap += o.quasi_static_gap;
    return *this;
  }
};

}  // namespace enmpc::sim
