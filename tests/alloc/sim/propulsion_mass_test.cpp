#include "alloc/sim/propulsion_mass.h"

#include <gtest/gtest.h>

namespace thrustspace::alloc::sim {
namespace {

constexpr double kMassTolerance_kg = 1e-12;

TEST(PropulsionMass, ReproducesPaperFigure17) {
  // Paper 1 Fig. 17 with its own fuel masses: thrusters, thrust, fuel -> total.
  struct Row {
    int thrusters;
    double thrust_N, fuel_kg, thrusters_kg, tank_kg, other_kg, total_kg;
  };
  for (const Row& row :
       {Row{18, 0.7, 0.253, 2.34, 0.8, 4.0, 7.393}, Row{8, 0.5, 0.179, 0.96, 0.8, 2.0, 3.939},
        Row{8, 2.8, 0.599, 1.6, 1.5, 2.0, 5.699}}) {
    SCOPED_TRACE(row.thrust_N);
    const PropulsionMass m = propulsion_mass(row.thrusters, row.thrust_N, row.fuel_kg);
    EXPECT_NEAR(m.thrusters_kg, row.thrusters_kg, 1e-9);
    EXPECT_NEAR(m.tank_kg, row.tank_kg, kMassTolerance_kg);
    EXPECT_NEAR(m.other_kg, row.other_kg, 1e-9);
    EXPECT_NEAR(m.total_kg, row.total_kg, 1e-9);
  }
}

TEST(PropulsionMass, InputsOverrideTheTable) {
  MassInputs inputs;
  inputs.thruster_unit_mass_kg = 0.3;
  inputs.tank_mass_kg = 2.0;
  inputs.other_mass_kg = 1.0;
  const PropulsionMass m = propulsion_mass(4, 1.0, 0.5, inputs);
  EXPECT_NEAR(m.total_kg, 4 * 0.3 + 0.5 + 2.0 + 1.0, kMassTolerance_kg);
  // Interpolated unit mass between the table's 0.7 N and 2.8 N points, and a larger tank beyond.
  EXPECT_NEAR(propulsion_mass(8, 1.75, 0.1).thruster_unit_mass_kg, 0.165, 1e-12);
  EXPECT_NEAR(propulsion_mass(8, 2.8, 1.2).tank_kg, 3.0, 1e-12);
}

}  // namespace
}  // namespace thrustspace::alloc::sim
