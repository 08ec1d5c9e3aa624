#include "alloc/sim/relative_orbit.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace thrustspace::alloc::sim {
namespace {

TEST(RelativeOrbit, KeplerOrbitKeepsEnergyAndMomentum) {
  const OrbitalElements iss;
  const TargetState s0 = target_state(iss, 0.0);
  const double energy0 = s0.v_I_mps.squaredNorm() / 2 - iss.mu_m3ps2 / s0.r_I_m.norm();
  const Eigen::Vector3d h0 = s0.r_I_m.cross(s0.v_I_mps);
  for (double t : {100.0, 1234.5, 5000.0}) {
    const TargetState s = target_state(iss, t);
    const double energy = s.v_I_mps.squaredNorm() / 2 - iss.mu_m3ps2 / s.r_I_m.norm();
    EXPECT_NEAR(energy, energy0, 1e-9 * std::abs(energy0));
    EXPECT_LT((s.r_I_m.cross(s.v_I_mps) - h0).norm(), 1e-9 * h0.norm());
  }
  // Perigee at t = 0 (true anomaly 0) and one period later.
  const double period = 2 * M_PI * std::sqrt(std::pow(iss.semi_major_axis_m, 3) / iss.mu_m3ps2);
  EXPECT_NEAR(s0.r_I_m.norm(), iss.semi_major_axis_m * (1 - iss.eccentricity), 1e-6);
  EXPECT_LT((target_state(iss, period).r_I_m - s0.r_I_m).norm(), 1e-4);
  // The RSW frame: orthonormal, x along R, z along the orbital angular momentum.
  const Eigen::Matrix3d c = dcm_RI(s0);
  EXPECT_LT((c * c.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(c.determinant(), 1.0, 1e-14);
  EXPECT_LT((c * s0.r_I_m.normalized() - Eigen::Vector3d::UnitX()).norm(), 1e-14);
  EXPECT_NEAR((c * h0.normalized()).z(), 1.0, 1e-14);
}

// Two-body acceleration in I.
Eigen::Vector3d Gravity(const OrbitalElements& o, const Eigen::Vector3d& r) {
  return -o.mu_m3ps2 * r / std::pow(r.norm(), 3);
}

TEST(RelativeOrbit, LinearisedMotionMatchesTwoOrbitsDifferenced) {
  // Independent check of Eq. 4 (Curtis 7.36): a chaser on its own two-body orbit, integrated in I,
  // seen from the target's rotating RSW frame, against the linearised equations integrated in RSW.
  OrbitalElements o;
  o.eccentricity = 0.01;  // exercise the eccentric terms
  const Eigen::Vector3d rho0(-10.0, 10.0, 10.0), rho_dot0(0.01, -0.02, 0.005);
  const TargetState t0 = target_state(o, 0.0);
  const Eigen::Matrix3d c0 = dcm_RI(t0);
  const Eigen::Vector3d omega0 = omega_RI_I(t0);
  Eigen::Vector3d r = t0.r_I_m + c0.transpose() * rho0;
  Eigen::Vector3d v = t0.v_I_mps + c0.transpose() * rho_dot0 + omega0.cross(c0.transpose() * rho0);
  Eigen::Vector3d rho = rho0, rho_dot = rho_dot0;
  const double h = 0.25;
  for (int k = 0; k < 2400; ++k) {  // 600 s
    const double t = k * h;
    // Chaser: RK4 in I.
    auto f = [&](const Eigen::Vector3d& rr) { return Gravity(o, rr); };
    const Eigen::Vector3d k1r = v, k1v = f(r);
    const Eigen::Vector3d k2r = v + h / 2 * k1v, k2v = f(r + h / 2 * k1r);
    const Eigen::Vector3d k3r = v + h / 2 * k2v, k3v = f(r + h / 2 * k2r);
    const Eigen::Vector3d k4r = v + h * k3v, k4v = f(r + h * k3r);
    r += h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    // Linearised: RK4 in RSW.
    auto g = [&](double tt, const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
      return relative_acceleration_R(o, target_state(o, tt), p, q);
    };
    const Eigen::Vector3d a1p = rho_dot, a1v = g(t, rho, rho_dot);
    const Eigen::Vector3d a2p = rho_dot + h / 2 * a1v, a2v = g(t + h / 2, rho + h / 2 * a1p, a2p);
    const Eigen::Vector3d a3p = rho_dot + h / 2 * a2v, a3v = g(t + h / 2, rho + h / 2 * a2p, a3p);
    const Eigen::Vector3d a4p = rho_dot + h * a3v, a4v = g(t + h, rho + h * a3p, a4p);
    rho += h / 6 * (a1p + 2 * a2p + 2 * a3p + a4p);
    rho_dot += h / 6 * (a1v + 2 * a2v + 2 * a3v + a4v);
  }
  const TargetState t1 = target_state(o, 600.0);
  const Eigen::Vector3d exact = dcm_RI(t1) * (r - t1.r_I_m);
  // The linearisation error is of order |rho|^2 / R: micrometres here, against a drift of metres.
  EXPECT_LT((exact - rho).norm(), 1e-3) << exact.transpose() << " vs " << rho.transpose();
  EXPECT_GT((rho - rho0).norm(), 1.0);
}

}  // namespace
}  // namespace thrustspace::alloc::sim
