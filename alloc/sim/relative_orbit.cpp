#include "alloc/sim/relative_orbit.h"

#include <Eigen/Geometry>
#include <cmath>

namespace thrustspace::alloc::sim {

TargetState target_state(const OrbitalElements& o, double t_s) {
  const double deg = M_PI / 180.0;
  const double a = o.semi_major_axis_m, e = o.eccentricity, mu = o.mu_m3ps2;
  // Mean anomaly at epoch from the true anomaly, then Kepler's equation by Newton's method.
  const double nu0 = o.true_anomaly_deg * deg;
  const double e0 = 2.0 * std::atan(std::sqrt((1.0 - e) / (1.0 + e)) * std::tan(nu0 / 2.0));
  const double mean = e0 - e * std::sin(e0) + std::sqrt(mu / (a * a * a)) * t_s;
  double ecc = mean;
  for (int k = 0; k < 30; ++k) {
    const double step = (ecc - e * std::sin(ecc) - mean) / (1.0 - e * std::cos(ecc));
    ecc -= step;
    if (std::abs(step) < 1e-15) break;
  }
  const double p = a * (1.0 - e * e);
  const double radius = a * (1.0 - e * std::cos(ecc));
  const double cos_nu = (std::cos(ecc) - e) / (1.0 - e * std::cos(ecc));
  const double sin_nu = std::sqrt(1.0 - e * e) * std::sin(ecc) / (1.0 - e * std::cos(ecc));
  const Eigen::Vector3d r_pqw(radius * cos_nu, radius * sin_nu, 0.0);
  const Eigen::Vector3d v_pqw = std::sqrt(mu / p) * Eigen::Vector3d(-sin_nu, e + cos_nu, 0.0);
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(o.raan_deg * deg, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(o.inclination_deg * deg, Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(o.argument_of_perigee_deg * deg, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  return {rotation * r_pqw, rotation * v_pqw};
}

Eigen::Matrix3d dcm_RI(const TargetState& t) {
  const Eigen::Vector3d r_hat = t.r_I_m.normalized();
  const Eigen::Vector3d w_hat = t.r_I_m.cross(t.v_I_mps).normalized();
  const Eigen::Vector3d s_hat = w_hat.cross(r_hat);
  Eigen::Matrix3d dcm;
  dcm.row(0) = r_hat.transpose();
  dcm.row(1) = s_hat.transpose();
  dcm.row(2) = w_hat.transpose();
  return dcm;
}

Eigen::Vector3d omega_RI_I(const TargetState& t) {
  return t.r_I_m.cross(t.v_I_mps) / t.r_I_m.squaredNorm();
}

Eigen::Vector3d relative_acceleration_R(const OrbitalElements& o, const TargetState& t,
                                        const Eigen::Vector3d& rho,
                                        const Eigen::Vector3d& rho_dot) {
  const double r = t.r_I_m.norm();
  const double h = t.r_I_m.cross(t.v_I_mps).norm();
  const double vr = t.v_I_mps.dot(t.r_I_m);
  const double mu_r3 = o.mu_m3ps2 / (r * r * r);
  const double h2_r4 = h * h / (r * r * r * r);
  const double c = 2.0 * vr * h / (r * r * r * r);
  const double w = 2.0 * h / (r * r);
  return {(2.0 * mu_r3 + h2_r4) * rho.x() - c * rho.y() + w * rho_dot.y(),
          (h2_r4 - mu_r3) * rho.y() + c * rho.x() - w * rho_dot.x(), -mu_r3 * rho.z()};
}

}  // namespace thrustspace::alloc::sim
