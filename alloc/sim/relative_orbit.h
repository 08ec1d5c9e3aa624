#pragma once

#include <Eigen/Core>

namespace thrustspace::alloc::sim {

// The target's orbit and the chaser's motion relative to it (paper 2 section 2.2). Frames: I is
// Earth-centred inertial, R the target's RSW frame (x along the target's position R, z along the
// orbital angular momentum R x V, y completing the right-handed set).
struct OrbitalElements {
  // Defaults: the ISS (paper 2 uses its orbit): 420 km mean altitude over a 6378.137 km Earth,
  // e = 0.0005, i = 51.64 deg; node, perigee and initial true anomaly 0.
  double semi_major_axis_m = 6798137.0;  // [m]
  double eccentricity = 0.0005;
  double inclination_deg = 51.64;        // [deg]
  double raan_deg = 0.0;                 // [deg] right ascension of the ascending node
  double argument_of_perigee_deg = 0.0;  // [deg]
  double true_anomaly_deg = 0.0;         // [deg] at t = 0
  double mu_m3ps2 = 3.986004418e14;      // [m^3/s^2] Earth's gravitational parameter
};

struct TargetState {
  Eigen::Vector3d r_I_m;    // [m] target position in I
  Eigen::Vector3d v_I_mps;  // [m/s] target velocity in I
};

// Two-body (Kepler) position and velocity of the target at time t_s after epoch.
TargetState target_state(const OrbitalElements& elements, double t_s);

// dcm_RI = [R^ S^ W^]^T: maps I components into RSW components (Eq. 6).
Eigen::Matrix3d dcm_RI(const TargetState& target);

// The RSW frame's angular velocity relative to I, in I: (R x V) / |R|^2 [rad/s].
Eigen::Vector3d omega_RI_I(const TargetState& target);

// The linearised relative acceleration of Eq. 4 without thrust, in RSW [m/s^2], as in Curtis
// (2013) Eq. 7.36 for an orbit of any eccentricity (h = |R x V|):
//   x'' = (2 mu/R^3 + h^2/R^4) x - 2 (V.R) h/R^4 y + 2 h/R^2 y'
//   y'' = (h^2/R^4 - mu/R^3) y + 2 (V.R) h/R^4 x - 2 h/R^2 x'
//   z'' = -mu/R^3 z
// (the paper's print of Eq. 4 drops the squares on h, two signs and the z row).
Eigen::Vector3d relative_acceleration_R(const OrbitalElements& elements, const TargetState& target,
                                        const Eigen::Vector3d& rho_R_m,
                                        const Eigen::Vector3d& rho_dot_R_mps);

}  // namespace thrustspace::alloc::sim
