#include "geom/layout.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace thrustspace::geom {
namespace {

TEST(UnitDirection, AxisAlignedVectorsComeOutExact) {
  EXPECT_EQ(unit_direction({0, -3, 0}), Eigen::Vector3d(0, -1, 0));
  EXPECT_EQ(unit_direction({1e-320, 0, 0}), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(unit_direction({0, 0, 1e300}), Eigen::Vector3d(0, 0, 1));
}

TEST(UnitDirection, ScaleDoesNotChangeTheResult) {
  // Dividing by the largest component first makes (a, a, 0) give the same bits for every a.
  const Eigen::Vector3d reference = unit_direction({1, 1, 0});
  for (double a : {0.7071068, 3.0, 1e-200, 1e200}) {
    EXPECT_EQ(unit_direction({a, a, 0}), reference) << a;
  }
  EXPECT_DOUBLE_EQ(reference.norm(), 1.0);
}

TEST(UnitDirection, RejectsZeroAndNonFinite) {
  EXPECT_THROW(unit_direction({0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(unit_direction({std::nan(""), 0, 0}), std::invalid_argument);
}

TEST(Layout, IdsIndexAndForms) {
  Layout layout;
  Thruster a;
  a.id = "a";
  a.r_TB_B_m = Eigen::Vector3d(1, 0, 0);
  a.u_T_B = Eigen::Vector3d(0, 1, 0);
  Thruster b;
  b.id = "b";
  b.torque_arm_m = Eigen::Vector3d(0, 0, 1);
  layout.thrusters = {a, b};
  EXPECT_EQ(layout.ids(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(layout.index_of("b"), 1);
  EXPECT_EQ(layout.index_of("c"), -1);
  EXPECT_FALSE(layout.is_geometric());
  EXPECT_FALSE(layout.is_matrix_form());
  EXPECT_FALSE(layout.has_force_directions());
}

}  // namespace
}  // namespace thrustspace::geom
