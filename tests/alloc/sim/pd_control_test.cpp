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

TEST(PdControl, RateLimitKeepsEquation18BelowItAndCapsTheCommandedRate) {
  PdGains limited;
  limited.max_rate_radps = 0.1;
  const Eigen::Matrix3d target = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d rate(0.02, -0.01, 0.03);
  // A small error: the commanded rate -(Kp/Kd) e is below the limit, the law is Eq. 18's.
  const Eigen::Matrix3d small =
      Eigen::AngleAxisd(1e-3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_LT(
      (pd_torque_Nm(small, target, rate, limited) - pd_torque_Nm(small, target, rate, PdGains{}))
          .norm(),
      1e-12);
  // A large error: M = Kd o (w - w_c) with |w_c| at the limit, w_c along Eq. 18's own.
  const Eigen::Matrix3d large =
      Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, -2, 1).normalized()).toRotationMatrix();
  const PdGains plain;
  const Eigen::Vector3d unlimited = pd_torque_Nm(large, target, Eigen::Vector3d::Zero(), plain);
  const Eigen::Vector3d own_rate = unlimited.cwiseQuotient(-plain.kd);  // -(Kp/Kd) e
  ASSERT_GT(own_rate.norm(), 0.1);
  const Eigen::Vector3d commanded = own_rate * (0.1 / own_rate.norm());
  const Eigen::Vector3d m = pd_torque_Nm(large, target, rate, limited);
  EXPECT_LT((m - plain.kd.cwiseProduct(rate - commanded)).norm(), 1e-12);
  // Spinning at the commanded rate: no torque.
  EXPECT_LT(pd_torque_Nm(large, target, commanded, limited).norm(), 1e-12);
}

}  // namespace
}  // namespace thrustspace::alloc::sim
