#pragma once

#include <Eigen/Core>
#include <optional>

namespace thrustspace::alloc::sim {

// Paper 1 Table 6.
struct PdGains {
  Eigen::Vector3d kp = Eigen::Vector3d(21.0, 53.0, 53.0);     // [N·m] per unit DCM error
  Eigen::Vector3d kd = Eigen::Vector3d(-42.0, -91.0, -91.0);  // [N·m·s/rad], negative: damping
  // A rate limit (not in paper 1): the law written as M = Kd o (w - w_c) with the commanded rate
  // w_c = -(Kp / Kd) o e, and w_c scaled down along itself to at most this norm. Below the limit
  // the law is Eq. 18 unchanged; unset: no limit.
  std::optional<double> max_rate_radps;
};

// Paper 1 Eq. 18 on the DCM error [A_E] = [A_S][A_T]^T = dcm_BN dcm_TN^T (T the target frame):
//   M_c = Kp o (a32 - a23, a13 - a31, a21 - a12) + Kd o (p, q, r),
// applied as I w' + w x I w = M (DESIGN.md's torque sign: the thrusters give +B T). For a small
// error rotation phi of B relative to T, [A_E] ~ I - [phi x], so the proportional part is
// -2 Kp o phi and Table 6's negative Kd damps: the law is stable with the published numbers as they
// stand. (Paper 1 Eq. 12 writes the torque with a minus sign; with that sign both terms would
// push away from the target, so we take Eq. 10's sign and Eq. 18 as printed.)
Eigen::Vector3d pd_torque_Nm(const Eigen::Matrix3d& dcm_BN, const Eigen::Matrix3d& dcm_TN,
                             const Eigen::Vector3d& omega_BN_B_radps, const PdGains& gains);

}  // namespace thrustspace::alloc::sim
