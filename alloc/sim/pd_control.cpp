#include "alloc/sim/pd_control.h"

#include <Eigen/Dense>

namespace thrustspace::alloc::sim {

Eigen::Vector3d pd_torque_Nm(const Eigen::Matrix3d& dcm_BN, const Eigen::Matrix3d& dcm_TN,
                             const Eigen::Vector3d& omega_BN_B_radps, const PdGains& gains) {
  const Eigen::Matrix3d a = dcm_BN * dcm_TN.transpose();
  // Paper indices are 1-based: a32 is a(2, 1).
  const Eigen::Vector3d error(a(2, 1) - a(1, 2), a(0, 2) - a(2, 0), a(1, 0) - a(0, 1));
  if (!gains.max_rate_radps || (gains.kd.array() == 0.0).any()) {
    return gains.kp.cwiseProduct(error) + gains.kd.cwiseProduct(omega_BN_B_radps);
  }
  Eigen::Vector3d commanded = -gains.kp.cwiseProduct(error).cwiseQuotient(gains.kd);
  const double norm = commanded.norm();
  if (norm > *gains.max_rate_radps) commanded *= *gains.max_rate_radps / norm;
  return gains.kd.cwiseProduct(omega_BN_B_radps - commanded);
}

}  // namespace thrustspace::alloc::sim
