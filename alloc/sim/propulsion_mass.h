#pragma once

#include <string>

#include "alloc/sim/scenario.h"

namespace thrustspace::alloc::sim {

// Paper 1 Fig. 17: a cold-gas propulsion set's mass = thrusters x unit mass + propellant + tank +
// other. Values not given in MassInputs come from the paper's table:
//  - unit mass: piecewise linear in the thrust through its three points (0.5 N, 0.12 kg),
//    (0.7 N, 0.13 kg), (2.8 N, 0.20 kg), constant outside them;
//  - tank: 0.8 kg up to 0.3 kg of propellant (the table's 0.179 and 0.253 kg), 1.5 kg up to
//    0.6 kg (its 0.599 kg), and 1.5 kg x propellant / 0.6 kg beyond (an extrapolation);
//  - other (valves, lines, regulator): 2 kg up to 8 thrusters, plus 0.2 kg per thruster beyond
//    (the table's 4 kg for 18).
struct PropulsionMass {
  int thrusters = 0;
  double thruster_unit_mass_kg = 0.0;  // [kg]
  double thrusters_kg = 0.0;           // [kg]
  double propellant_kg = 0.0;          // [kg]
  double tank_kg = 0.0;                // [kg]
  double other_kg = 0.0;               // [kg]
  double total_kg = 0.0;               // [kg]
};

// max_thrust_N: the thrusters' (largest) rating [N]; propellant_kg >= 0.
PropulsionMass propulsion_mass(int thrusters, double max_thrust_N, double propellant_kg,
                               const MassInputs& inputs = {});

}  // namespace thrustspace::alloc::sim
