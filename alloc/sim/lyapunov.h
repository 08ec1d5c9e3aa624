#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

namespace thrustspace::alloc::sim {

// Paper 2's baseline (section 3.4, after Curti, Romano and Bevilacqua 2010): second-order
// reference models per axis (Eq. 28 with v_c = 0), followed by on-off thrusters chosen so that a
// Lyapunov function of the tracking error does not grow. Our reading of the method, from paper 2's
// description (Curti et al.'s text is not in our sources): alloc/sim/README.md gives the
// equations. Defaults are paper 2 Table 3.
struct LyapunovGains {
  Eigen::Vector3d k1 = Eigen::Vector3d(3.44e-2, 3.20e-2, 3.39e-2);  // [1/s] position damping
  Eigen::Vector3d k2 = Eigen::Vector3d::Constant(3.7e-4);           // [1/s^2] position stiffness
  Eigen::Vector3d k3 = Eigen::Vector3d(3.31, 4.60, 3.23);           // [1/s] attitude (MRP) damping
  Eigen::Vector3d k4 = Eigen::Vector3d(0.47, 0.69, 0.48);           // [1/s^2] attitude stiffness
  double position_weight = 5e4;  // Q_1L: Q of the position error's Lyapunov equation
  double attitude_weight = 1.0;  // Q_2L (printed "-" in Table 3: we take the identity)
};

// Per axis, the error e of a reference model x'' + k1 x' + k2 x = v tracked by a plant with the
// ideal control has e'' = -k1 e' - k2 e + (a - a_ideal); V = [e e'] P [e e']^T with
// A^T P + P A = -q I (A = [0 1; -k1 -k2]) gives V' = -q |(e, e')|^2 + 2 (p12 e + p22 e')
// (a - a_ideal). Returns (p12, p22): p12 = q / (2 k2), p22 = (p12 + q / 2) / k1.
std::pair<double, double> lyapunov_switching_weights(double k1, double k2, double q);

// B(sigma) of the MRP kinematics sigma' = B(sigma) omega / 4:
// (1 - |sigma|^2) I + 2 [sigma x] + 2 sigma sigma^T.
Eigen::Matrix3d mrp_kinematics(const Eigen::Vector3d& sigma);

// One axis of a reference model: x'' + k1 x' + k2 x = 0, advanced by RK4.
struct ReferenceAxis {
  double x = 0.0, v = 0.0;
  double Acceleration(double k1, double k2) const { return -k1 * v - k2 * x; }
  void Advance(double k1, double k2, double h);
};

// One reference model's gains fitted to a trajectory (paper 2 section 4.1: "a generalized pattern
// search ... to find the best set of parameters {K1, ..., K4} that minimize the position and
// attitude trajectory errors"): the model x'' + k1 x' + k2 x = 0 from (x[0], v0) at t[0], advanced
// by RK4 at step_s, against the samples x at the times t (increasing); least squares. A pattern
// search over (ln k1, ln k2) from the given gains: steps of at most ln 2, doubled after a
// successful poll, halved after a failed one, down to 1e-4 (or 3,000 evaluations).
struct ReferenceFit {
  double k1 = 0.0, k2 = 0.0;
  double rms = 0.0;  // root mean square of the residuals at the samples
  int evaluations = 0;
};
ReferenceFit fit_reference_axis(const std::vector<double>& t, const std::vector<double>& x,
                                double v0, double k1, double k2, double step_s);

// What one step of paper 2's baseline asks of the thrusters. The Lyapunov function is the sum over
// the position and attitude axes of lyapunov_switching_weights' quadratic forms (Q = weight_force
// for the position errors, weight_torque for the attitude ones); its rate is a negative definite
// term plus s^T (w - w̄), with s the switching vector (6: force then torque, body frame) and w̄
// the ideal wrench (the one that makes the errors decay like the reference models).
struct LyapunovDemand {
  Eigen::Matrix<double, 6, 1> s = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> ideal = Eigen::Matrix<double, 6, 1>::Zero();
  double weight_force = 1.0, weight_torque = 1.0;  // Q of each part (> 0)
};

// The on-off choice over every on/off set of the commandable thrusters. A set is admissible when
// every component keeps its part of V' non-positive, s_k (w_k - w̄_k) <= 0 (per axis, as
// Curti et al.'s auxiliary switching variables are). select() returns the admissible set with the
// fewest thrusters ("minimum active thrusters"), the most negative s^T w among those (the first
// in order on ties); when none is admissible (w̄ beyond what the thrusters give, Eq. 29 breached),
// the set with the least violation (the positive parts over their weights, summed), then as
// before. alloc/sim/README.md compares this rule with weaker ones.
class LyapunovSelection {
 public:
  // columns: 6 x n, thruster i's wrench when on; commandable[i] false leaves it off. At most 32
  // thrusters of which at most 16 commandable (2^16 sets); throws std::invalid_argument beyond.
  LyapunovSelection(const Eigen::MatrixXd& columns, const std::vector<bool>& commandable);
  // Bit i of the result: thruster i on.
  std::uint32_t select(const LyapunovDemand& demand) const;
  // Whether `mask` keeps both parts of V' <= 0.
  bool admissible(std::uint32_t mask, const LyapunovDemand& demand) const;
  // The wrench of the thrusters of `mask`.
  Eigen::Matrix<double, 6, 1> wrench(std::uint32_t mask) const;

 private:
  struct Set {
    std::uint32_t mask;
    int count;
    Eigen::Matrix<double, 6, 1> wrench;
  };
  Eigen::MatrixXd columns_;
  std::vector<Set> sets_;  // by count, then mask
};

}  // namespace thrustspace::alloc::sim
