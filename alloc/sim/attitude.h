#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace thrustspace::alloc::sim {

// Rigid-body attitude (paper 1 Eq. 10 with the full inertia matrix): frames N (inertial reference)
// and B (body). q_NB rotates body components into N components, v_N = q_NB v_B; its DCM
// dcm_BN = R(q_NB)^T maps N components into B (paper 1's [A_S]).
struct AttitudeState {
  Eigen::Quaterniond q_NB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_BN_B_radps = Eigen::Vector3d::Zero();  // [rad/s] body rate (p, q, r)
};

// One fixed RK4 step of I w' + w x (I w) = M and q' = q (x) (0, w) / 2, with M constant over the
// step; the quaternion is renormalised afterwards. inertia_kgm2 is symmetric positive definite.
AttitudeState attitude_step(const AttitudeState& state, const Eigen::Matrix3d& inertia_kgm2,
                            const Eigen::Matrix3d& inverse_inertia,
                            const Eigen::Vector3d& torque_B_Nm, double step_s);

// Angular momentum in N [N·m·s]: R(q_NB) I w.
Eigen::Vector3d angular_momentum_N(const AttitudeState& state, const Eigen::Matrix3d& inertia_kgm2);

// Paper 1's Euler angles: yaw psi about z, then pitch theta about the new y, then roll phi about
// the new x (the 3-2-1 sequence): dcm_BN = R1(phi) R2(theta) R3(psi). Angles in radians, returned
// and taken in the order (yaw, pitch, roll).
Eigen::Matrix3d dcm_from_euler_321(const Eigen::Vector3d& yaw_pitch_roll_rad);
Eigen::Vector3d euler_321_from_dcm(const Eigen::Matrix3d& dcm_BN);

// The rotation angle [rad] of a proper rotation matrix, in [0, pi], computed from its quaternion
// (accurate for small angles).
double rotation_angle_rad(const Eigen::Matrix3d& dcm);

}  // namespace thrustspace::alloc::sim
