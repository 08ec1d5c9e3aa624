#include "alloc/sim/attitude.h"

#include <algorithm>
#include <cmath>

namespace thrustspace::alloc::sim {
namespace {

struct Derivative {
  Eigen::Vector4d q_dot;  // (w, x, y, z)
  Eigen::Vector3d omega_dot;
};

Eigen::Vector4d Coefficients(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

Eigen::Quaterniond FromCoefficients(const Eigen::Vector4d& c) {
  return Eigen::Quaterniond(c[0], c[1], c[2], c[3]);
}

Derivative Rates(const Eigen::Vector4d& q, const Eigen::Vector3d& w, const Eigen::Matrix3d& inertia,
                 const Eigen::Matrix3d& inverse_inertia, const Eigen::Vector3d& torque) {
  // q' = q (x) (0, w) / 2 for q = q_NB and w in B.
  const double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  Derivative d;
  d.q_dot << 0.5 * (-q1 * w[0] - q2 * w[1] - q3 * w[2]), 0.5 * (q0 * w[0] + q2 * w[2] - q3 * w[1]),
      0.5 * (q0 * w[1] + q3 * w[0] - q1 * w[2]), 0.5 * (q0 * w[2] + q1 * w[1] - q2 * w[0]);
  d.omega_dot = inverse_inertia * (torque - w.cross(inertia * w));
  return d;
}

}  // namespace

AttitudeState attitude_step(const AttitudeState& state, const Eigen::Matrix3d& inertia_kgm2,
                            const Eigen::Matrix3d& inverse_inertia,
                            const Eigen::Vector3d& torque_B_Nm, double step_s) {
  const Eigen::Vector4d q = Coefficients(state.q_NB);
  const Eigen::Vector3d& w = state.omega_BN_B_radps;
  const double h = step_s;
  const Derivative k1 = Rates(q, w, inertia_kgm2, inverse_inertia, torque_B_Nm);
  const Derivative k2 = Rates(q + 0.5 * h * k1.q_dot, w + 0.5 * h * k1.omega_dot, inertia_kgm2,
                              inverse_inertia, torque_B_Nm);
  const Derivative k3 = Rates(q + 0.5 * h * k2.q_dot, w + 0.5 * h * k2.omega_dot, inertia_kgm2,
                              inverse_inertia, torque_B_Nm);
  const Derivative k4 =
      Rates(q + h * k3.q_dot, w + h * k3.omega_dot, inertia_kgm2, inverse_inertia, torque_B_Nm);
  AttitudeState next;
  next.q_NB = FromCoefficients(q + h / 6.0 * (k1.q_dot + 2 * k2.q_dot + 2 * k3.q_dot + k4.q_dot));
  next.q_NB.normalize();
  next.omega_BN_B_radps =
      w + h / 6.0 * (k1.omega_dot + 2 * k2.omega_dot + 2 * k3.omega_dot + k4.omega_dot);
  return next;
}

Eigen::Vector3d angular_momentum_N(const AttitudeState& state,
                                   const Eigen::Matrix3d& inertia_kgm2) {
  return state.q_NB.toRotationMatrix() * (inertia_kgm2 * state.omega_BN_B_radps);
}

Eigen::Matrix3d dcm_from_euler_321(const Eigen::Vector3d& ypr) {
  // Frame rotations: R3(psi) then R2(theta) then R1(phi).
  const auto r1 = [](double a) {
    Eigen::Matrix3d m;
    m << 1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a);
    return m;
  };
  const auto r2 = [](double a) {
    Eigen::Matrix3d m;
    m << std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a);
    return m;
  };
  const auto r3 = [](double a) {
    Eigen::Matrix3d m;
    m << std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1;
    return m;
  };
  return r1(ypr[2]) * r2(ypr[1]) * r3(ypr[0]);
}

Eigen::Vector3d euler_321_from_dcm(const Eigen::Matrix3d& a) {
  // a = R1(phi) R2(theta) R3(psi): a01 = c(theta) s(psi), a00 = c(theta) c(psi), a02 = -s(theta),
  // a12 = s(phi) c(theta), a22 = c(phi) c(theta).
  const double yaw = std::atan2(a(0, 1), a(0, 0));
  const double pitch = std::asin(std::clamp(-a(0, 2), -1.0, 1.0));
  const double roll = std::atan2(a(1, 2), a(2, 2));
  return {yaw, pitch, roll};
}

double rotation_angle_rad(const Eigen::Matrix3d& dcm) {
  const Eigen::Quaterniond q(dcm);
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

}  // namespace thrustspace::alloc::sim
