#include "geom/effectiveness.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "tests/geom/layout_builders.h"
#include "tests/test_support.h"

namespace thrustspace::geom {
namespace {

using testing::GeometricThruster;
using ::testing::HasSubstr;
using testing::MatrixLayout;

TEST(EffectivenessMatrix, TorqueColumnIsLeverArmAboutCentreOfMassCrossDirection) {
  Layout layout;
  layout.center_of_mass_m = {0.1, 0, 0};
  layout.thrusters = {GeometricThruster("1", {0.3, 0, 0.3}, {0, 1, 0})};
  // (r - c) x u = (0.2, 0, 0.3) x (0, 1, 0) = (-0.3, 0, 0.2)
  const Eigen::MatrixXd torque = effectiveness_matrix(layout, Space::kTorque);
  ASSERT_EQ(torque.rows(), 3);
  ASSERT_EQ(torque.cols(), 1);
  EXPECT_EQ(torque(0, 0), -0.3);
  EXPECT_EQ(torque(1, 0), 0.0);
  // 0.3 - 0.1 is exact in binary (Sterbenz) and is 0.19999999999999998, not the double 0.2:
  // the column is the exact value of the given doubles.
  EXPECT_EQ(torque(2, 0), 0.3 - 0.1);
}

TEST(EffectivenessMatrix, WrenchStacksForceAboveTorque) {
  Layout layout;
  layout.thrusters = {GeometricThruster("1", {0, 0, 1}, {1, 0, 0}),
                      GeometricThruster("2", {1, 0, 0}, {0, 0, -2})};
  const Eigen::MatrixXd force = effectiveness_matrix(layout, Space::kForce);
  const Eigen::MatrixXd torque = effectiveness_matrix(layout, Space::kTorque);
  const Eigen::MatrixXd wrench = effectiveness_matrix(layout, Space::kWrench);
  ASSERT_EQ(wrench.rows(), 6);
  EXPECT_EQ(wrench.topRows(3), force);
  EXPECT_EQ(wrench.bottomRows(3), torque);
  EXPECT_EQ(force.col(1), Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(torque.col(0), Eigen::Vector3d(0, 1, 0));  // (0,0,1) x (1,0,0)
  EXPECT_EQ(torque.col(1), Eigen::Vector3d(0, 1, 0));  // (1,0,0) x (0,0,-1)
}

TEST(EffectivenessMatrix, MatrixFormKeepsTheGivenColumnsBitForBit) {
  const Layout layout = MatrixLayout({{0.21213203435596426, -0.1, 1e-300}, {-3, 0, 7}});
  const Eigen::MatrixXd torque = effectiveness_matrix(layout, Space::kTorque);
  EXPECT_EQ(torque.col(0), Eigen::Vector3d(0.21213203435596426, -0.1, 1e-300));
  EXPECT_EQ(torque.col(1), Eigen::Vector3d(-3, 0, 7));
}

TEST(EffectivenessMatrix, MatrixFormHasNoForceSpace) {
  const Layout layout = MatrixLayout({{1, 0, 0}});
  EXPECT_FALSE(has_space(layout, Space::kForce));
  EXPECT_FALSE(has_space(layout, Space::kWrench));
  EXPECT_THAT([&] { effectiveness_matrix(layout, Space::kWrench); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("force_direction")));
}

TEST(EffectivenessMatrix, EntriesAreTheExactValueRoundedOnce) {
  // b_x = r_y u_z - r_z u_y cancels almost completely; computing it in double would round twice.
  // __float128 holds both products exactly, so it is an independent reference here.
  Layout layout;
  layout.thrusters = {GeometricThruster("1", {0, 0.3, 0.1}, {0, 3, 1})};
  const Eigen::Vector3d u = *layout.thrusters[0].u_T_B;
  const __float128 exact =
      static_cast<__float128>(0.3) * u[2] - static_cast<__float128>(0.1) * u[1];
  const double expected = static_cast<double>(exact);
  EXPECT_NE(expected, 0.0);
  EXPECT_EQ(effectiveness_matrix(layout, Space::kTorque)(0, 0), expected);
}

TEST(EffectivenessMatrix, OverflowIsAnInputErrorNamingTheThruster) {
  Layout layout;
  layout.source = "huge.json";
  layout.center_of_mass_m = {-1e308, 0, 0};
  layout.thrusters = {GeometricThruster("1", {1e308, 0, 0}, {0, 1, 0})};
  EXPECT_THAT([&] { effectiveness_matrix(layout, Space::kTorque); },
              ::testing::ThrowsMessage<InputError>(
                  ::testing::AllOf(HasSubstr("huge.json"), HasSubstr("thrusters[0]"))));
}

TEST(Space, NamesParseAndDimensions) {
  EXPECT_EQ(parse_space("wrench", "--space"), Space::kWrench);
  EXPECT_EQ(dimension(Space::kWrench), 6);
  EXPECT_EQ(dimension(Space::kForce), 3);
  EXPECT_THAT([] { parse_space("torques", "--space"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("--space")));
}

TEST(EffectivenessMatrix, SpheresChannelsPairAForceAxisWithATorqueAxis) {
  // Paper 2, section 2.3: six back-to-back pairs; every four thrusters push along one body axis
  // and turn about another (channel x: force along x, torque about y), lever arm d = 0.0965 m.
  const Layout layout = load_layout(thrustspace::testing::LayoutPath("spheres.json"));
  const Eigen::MatrixXd force = effectiveness_matrix(layout, Space::kForce);
  const Eigen::MatrixXd torque = effectiveness_matrix(layout, Space::kTorque);
  Eigen::MatrixXd expected_force(3, 12);
  expected_force << 1, 1, 0, 0, 0, 0, -1, -1, 0, 0, 0, 0,  //
      0, 0, 1, 1, 0, 0, 0, 0, -1, -1, 0, 0,                //
      0, 0, 0, 0, 1, 1, 0, 0, 0, 0, -1, -1;
  Eigen::MatrixXd expected_torque(3, 12);
  expected_torque << 0, 0, 0, 0, 1, -1, 0, 0, 0, 0, -1, 1,  //
      1, -1, 0, 0, 0, 0, -1, 1, 0, 0, 0, 0,                 //
      0, 0, 1, -1, 0, 0, 0, 0, -1, 1, 0, 0;
  EXPECT_EQ(force, expected_force);
  EXPECT_EQ(torque, 0.0965 * expected_torque);
}

}  // namespace
}  // namespace thrustspace::geom
