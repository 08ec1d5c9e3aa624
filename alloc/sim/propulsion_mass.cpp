#include "alloc/sim/propulsion_mass.h"

#include <algorithm>

namespace thrustspace::alloc::sim {
namespace {

double UnitMass(double thrust_N) {
  constexpr double kThrust[] = {0.5, 0.7, 2.8};
  constexpr double kMass[] = {0.12, 0.13, 0.20};
  if (thrust_N <= kThrust[0]) return kMass[0];
  for (int k = 1; k < 3; ++k) {
    if (thrust_N <= kThrust[k]) {
      const double f = (thrust_N - kThrust[k - 1]) / (kThrust[k] - kThrust[k - 1]);
      return kMass[k - 1] + f * (kMass[k] - kMass[k - 1]);
    }
  }
  return kMass[2];
}

double TankMass(double propellant_kg) {
  if (propellant_kg <= 0.3) return 0.8;
  if (propellant_kg <= 0.6) return 1.5;
  return 1.5 * propellant_kg / 0.6;
}

double OtherMass(int thrusters) { return 2.0 + 0.2 * std::max(0, thrusters - 8); }

}  // namespace

PropulsionMass propulsion_mass(int thrusters, double max_thrust_N, double propellant_kg,
                               const MassInputs& inputs) {
  PropulsionMass m;
  m.thrusters = thrusters;
  m.thruster_unit_mass_kg = inputs.thruster_unit_mass_kg.value_or(UnitMass(max_thrust_N));
  m.thrusters_kg = thrusters * m.thruster_unit_mass_kg;
  m.propellant_kg = propellant_kg;
  m.tank_kg = inputs.tank_mass_kg.value_or(TankMass(propellant_kg));
  m.other_kg = inputs.other_mass_kg.value_or(OtherMass(thrusters));
  m.total_kg = m.thrusters_kg + m.propellant_kg + m.tank_kg + m.other_kg;
  return m;
}

}  // namespace thrustspace::alloc::sim
