#pragma once
/// @file
/// The whole header-only core in one include: the machine and converter concepts with the LIM
/// (eqs 1-7) and the two-level inverter (eqs 8-10, Table 1) as their models, the controllers
/// (ENMPC of Section III, DTC, FOC, the linearised MPC) and the flux estimators (eq 15). Nothing
/// here allocates, throws, does I/O or reads a clock. The simulation library is apart:
/// <enmpc/sim/*.hpp>, target enmpc::sim.

#include "enmpc/error.hpp"
#include "enmpc/model/induction_machine.hpp"
#include "enmpc/model/integrators.hpp"
#include "enmpc/model/lim_dynamics.hpp"
#include "enmpc/model/lim_end_effects_machine.hpp"
#include "enmpc/model/lim_machine.hpp"
#include "enmpc/model/lim_parameters.hpp"
#include "enmpc/model/lim_power.hpp"
#include "enmpc/model/lim_state.hpp"
#include "enmpc/model/lim_structured_model.hpp"
#include "enmpc/model/machine.hpp"
#include "enmpc/model/pmsm_machine.hpp"
#include "enmpc/model/power_flows.hpp"

#include "enmpc/inverter/converter.hpp"
#include "enmpc/inverter/device_losses.hpp"
#include "enmpc/inverter/npc3_converter.hpp"
#include "enmpc/inverter/space_vector_pwm.hpp"
#include "enmpc/inverter/switch_state.hpp"
#include "enmpc/inverter/switching_pattern.hpp"
#include "enmpc/inverter/two_level_converter.hpp"

#include "enmpc/estimation/drift_compensated_flux_estimator.hpp"
#include "enmpc/estimation/stator_flux_estimator.hpp"
#include "enmpc/estimation/voltage_model_flux_estimator.hpp"

#include "enmpc/control/controller.hpp"
#include "enmpc/control/current_mpc_lattice.hpp"
#include "enmpc/control/dtc.hpp"
#include "enmpc/control/enmpc.hpp"
#include "enmpc/control/enmpc_params.hpp"
#include "enmpc/control/enmpc_search.hpp"
#include "enmpc/control/fcs_mpc.hpp"
#include "enmpc/control/fcs_mpc_params.hpp"
#include "enmpc/control/foc.hpp"
#include "enmpc/control/foc_params.hpp"
#include "enmpc/control/generic_search.hpp"
#include "enmpc/control/induction_tuning.hpp"
#include "enmpc/control/lim_measurement.hpp"
#include "enmpc/control/lim_two_level_search.hpp"
#include "enmpc/control/lmpc_active_set.hpp"
#include "enmpc/control/lmpc_model.hpp"
#include "enmpc/control/lmpc_params.hpp"
#include "enmpc/control/lmpc_qp.hpp"
#include "enmpc/control/loss_minimising_flux.hpp"
#include "enmpc/control/pi_controller.hpp"
#include "enmpc/control/pmsm_foc.hpp"
#include "enmpc/control/rotor_flux_outer_loop.hpp"
#include "enmpc/control/search_incumbent.hpp"
#include "enmpc/control/sphere_decoder.hpp"
