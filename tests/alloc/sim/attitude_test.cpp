#include "alloc/sim/attitude.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace thrustspace::alloc::sim {
namespace {

constexpr double kDegree = M_PI / 180.0;

Eigen::Matrix3d FullInertia() {
  Eigen::Matrix3d inertia;
  inertia << 9.0, 0.4, -0.3, 0.4, 13.0, 0.2, -0.3, 0.2, 12.0;
  return inertia;
}

TEST(Attitude, TorqueFreeMomentumConservedOver400Seconds) {
  const Eigen::Matrix3d inertia = FullInertia();
  const Eigen::Matrix3d inverse = inertia.inverse();
  AttitudeState s;
  s.q_NB = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  s.omega_BN_B_radps = Eigen::Vector3d(0.05, -0.12, 0.09);  // a real tumble about all axes
  const Eigen::Vector3d h0 = angular_momentum_N(s, inertia);
  const double energy0 = 0.5 * s.omega_BN_B_radps.dot(inertia * s.omega_BN_B_radps);
  double worst_momentum = 0.0, worst_energy = 0.0;
  for (int k = 0; k < 40000; ++k) {  // 400 s at the default 10 ms
    s = attitude_step(s, inertia, inverse, Eigen::Vector3d::Zero(), 0.01);
    worst_momentum =
        std::max(worst_momentum, (angular_momentum_N(s, inertia) - h0).norm() / h0.norm());
    worst_energy = std::max(
        worst_energy,
        std::abs(0.5 * s.omega_BN_B_radps.dot(inertia * s.omega_BN_B_radps) - energy0) / energy0);
  }
  EXPECT_LT(worst_momentum, 1e-9);
  EXPECT_LT(worst_energy, 1e-9);
  // The body really moved: the rate vector changed direction in B (not a trivial spin).
  EXPECT_GT((s.omega_BN_B_radps - Eigen::Vector3d(0.05, -0.12, 0.09)).norm(), 1e-3);
}

TEST(Attitude, ConstantTorqueAboutPrincipalAxisIsExact) {
  // RK4 integrates polynomials of degree <= 4 exactly: w = a t, angle = a t^2 / 2.
  const Eigen::Matrix3d inertia = Eigen::Vector3d(9, 13, 13).asDiagonal();
  AttitudeState s;
  const double torque = 0.1;
  for (int k = 0; k < 1000; ++k) {
    s = attitude_step(s, inertia, inertia.inverse(), Eigen::Vector3d(0, 0, torque), 0.01);
  }
  const double a = torque / 13.0, t = 10.0;
  EXPECT_NEAR(s.omega_BN_B_radps.z(), a * t, 1e-13);
  EXPECT_NEAR(Eigen::AngleAxisd(s.q_NB).angle(), 0.5 * a * t * t, 1e-9);
  EXPECT_GT(s.q_NB.z(), 0.0);  // positive torque about z turns the body positively about N's z
}

TEST(Attitude, EulerRoundTripAndSequence) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> angle(-170.0, 170.0), pitch(-89.0, 89.0);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d ypr(angle(random) * kDegree, pitch(random) * kDegree,
                              angle(random) * kDegree);
    const Eigen::Matrix3d dcm = dcm_from_euler_321(ypr);
    EXPECT_NEAR((dcm * dcm.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
    EXPECT_NEAR(dcm.determinant(), 1.0, 1e-14);
    EXPECT_NEAR((euler_321_from_dcm(dcm) - ypr).norm(), 0.0, 1e-12);
  }
  // Yaw alone is a frame rotation about z: the N x axis seen from B.
  const Eigen::Matrix3d yaw = dcm_from_euler_321(Eigen::Vector3d(30 * kDegree, 0, 0));
  EXPECT_NEAR(
      (yaw * Eigen::Vector3d::UnitX() - Eigen::Vector3d(std::cos(M_PI / 6), -std::sin(M_PI / 6), 0))
          .norm(),
      0.0, 1e-15);
}

TEST(Attitude, BodyRatesMatchPaperEquation14) {
  // p = phi' - psi' s(theta); q = theta' c(phi) + psi' c(theta) s(phi);
  // r = psi' c(theta) c(phi) - theta' s(phi) (paper 1 Eq. 14; the printed "+" on the last term is a
  // typo of the 3-2-1 kinematics).
  const Eigen::Matrix3d inertia = Eigen::Vector3d(9, 13, 13).asDiagonal();
  AttitudeState s;
  const Eigen::Vector3d start(0.3, 0.4, -0.2);  // yaw, pitch, roll [rad]
  s.q_NB = Eigen::Quaterniond(dcm_from_euler_321(start).transpose());
  s.omega_BN_B_radps = Eigen::Vector3d(0.01, -0.02, 0.015);
  const double h = 1e-4;
  const AttitudeState next =
      attitude_step(s, inertia, inertia.inverse(), Eigen::Vector3d::Zero(), h);
  const AttitudeState previous =
      attitude_step(s, inertia, inertia.inverse(), Eigen::Vector3d::Zero(), -h);
  const Eigen::Vector3d rates = (euler_321_from_dcm(next.q_NB.toRotationMatrix().transpose()) -
                                 euler_321_from_dcm(previous.q_NB.toRotationMatrix().transpose())) /
                                (2 * h);
  const double psi_dot = rates[0], theta_dot = rates[1], phi_dot = rates[2];
  const double theta = start[1], phi = start[2];
  const Eigen::Vector3d w = s.omega_BN_B_radps;
  EXPECT_NEAR(w[0], phi_dot - psi_dot * std::sin(theta), 1e-9);
  EXPECT_NEAR(w[1], theta_dot * std::cos(phi) + psi_dot * std::cos(theta) * std::sin(phi), 1e-9);
  EXPECT_NEAR(w[2], psi_dot * std::cos(theta) * std::cos(phi) - theta_dot * std::sin(phi), 1e-9);
}

TEST(Attitude, RotationAngle) {
  EXPECT_DOUBLE_EQ(rotation_angle_rad(Eigen::Matrix3d::Identity()), 0.0);
  const Eigen::Matrix3d small =
      Eigen::AngleAxisd(1e-7, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NEAR(rotation_angle_rad(small), 1e-7, 1e-15);
  const Eigen::Matrix3d big =
      Eigen::AngleAxisd(3.0, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  EXPECT_NEAR(rotation_angle_rad(big), 3.0, 1e-12);
}

}  // namespace
}  // namespace thrustspace::alloc::sim
