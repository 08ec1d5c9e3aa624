#include "alloc/sim/pd_control.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace thrustspace::alloc::sim {
namespace {

TEST(PdControl, RestoresEachAxisWithTableSixGains) {
  const PdGains gains;  // Table 6
  EXPECT_EQ(gains.kp, Eigen::Vector3d(21, 53, 53));
  EXPECT_EQ(gains.kd, Eigen::Vector3d(-42, -91, -91));
  const Eigen::Matrix3d target = Eigen::Matrix3d::Identity();
  for (int axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE(axis);
    const double phi = 1e-4;
    // The body frame rotated by +phi about the axis relative to the target: dcm_BN = R(phi)^T.
    const Eigen::Matrix3d dcm_BN =
        Eigen::AngleAxisd(phi, Eigen::Vector3d::Unit(axis)).toRotationMatrix().transpose();
    const Eigen::Vector3d m = pd_torque_Nm(dcm_BN, target, Eigen::Vector3d::Zero(), gains);
    EXPECT_NEAR(m[axis], -2.0 * gains.kp[axis] * phi, 1e-10);  // pushes back
    EXPECT_NEAR(m.norm(), std::abs(m[axis]), 1e-12);
    const Eigen::Vector3d rate = Eigen::Vector3d::Unit(axis) * 0.01;
    const Eigen::Vector3d damping = pd_torque_Nm(target, target, rate, gains);
    EXPECT_NEAR(damping[axis], gains.kd[axis] * 0.01, 1e-15);  // opposes the rate
  }
}

}  // namespace
}  // namespace thrustspace::alloc::sim
