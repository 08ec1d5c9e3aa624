#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "alloc/sim/dp_policy.h"
#include "alloc/sim/six_dof_scenario.h"
#include "geom/layout.h"

namespace thrustspace::alloc::sim {

// One channel of a SPHERES-type layout (paper 2 Eq. 9): the thrusters whose wrench columns touch
// one force axis and one torque axis only, in back-to-back pairs.
struct SixDofChannel {
  int force_axis = 0;          // body axis of its force (0 x, 1 y, 2 z)
  int torque_axis = 0;         // body axis of its torque
  double lever_arm_m = 0.0;    // [m] d: |torque| / |force| of its thrusters
  std::vector<int> thrusters;  // layout indices
};

// The channels of a layout, or geom::InputError naming the layout when its wrench columns do not
// split into three channels with distinct force and torque axes of one lever arm each.
std::vector<SixDofChannel> six_dof_channels(const geom::Layout& layout);

// Sampled every scenario.output_interval_s (and at the end).
struct SixDofHistory {
  std::vector<double> time_s;
  std::vector<Eigen::Vector3d> position_m;         // [m] rho in RSW
  std::vector<Eigen::Vector3d> velocity_mps;       // [m/s] in RSW
  std::vector<Eigen::Vector4d> q_RB;               // (w, x, y, z): body relative to RSW, w >= 0
  std::vector<Eigen::Vector3d> angles_deg;         // [deg] theta_i = 2 asin(q_i) (Eq. 16)
  std::vector<Eigen::Vector3d> rate_radps;         // [rad/s] body rate relative to RSW, in B
  std::vector<Eigen::Vector3d> force_command_N;    // [N] policy F* in B (the current period's)
  std::vector<Eigen::Vector3d> torque_command_Nm;  // [N·m] policy M* in B
  std::vector<Eigen::Vector3d> force_B_N;    // [N] thruster force in B, mean over the interval
  std::vector<Eigen::Vector3d> torque_B_Nm;  // [N·m] thruster torque, mean over the interval
  std::vector<double> w_mf;                  // allocator weight of the current period
  std::vector<double> impulse_Ns;            // [N·s] used so far
};

struct SixDofThrusterUse {
  std::string id;
  int pulses = 0;
  double on_time_s = 0.0;                          // [s]
  double impulse_Ns = 0.0;                         // [N·s]
  std::vector<std::pair<double, double>> firings;  // [s] on intervals [start, end)
};

// Per channel: "x", "y", "z" (position, RSW) and "theta1" .. "theta3" (attitude).
struct ChannelSettling {
  std::string name;
  double band = 0.0;                      // [m or deg]
  std::optional<double> settling_time_s;  // [s] entered the band for good (held >= hold_s)
  double final_error = 0.0;               // [m or deg]
  double max_error_after_settling = 0.0;  // [m or deg]
};

struct PolicyUse {
  std::string name;      // "position", "attitude-1", "failed-position-y", ...
  bool loaded = false;   // from the cache
  double seconds = 0.0;  // computing or loading [s]
};

struct SixDofResult {
  std::string layout;
  std::string scenario;
  std::string controller;  // "dp" or "lyapunov"
  std::vector<std::string> failed_ids;
  std::vector<std::string> stuck_on_ids;
  std::vector<std::string> degraded_ids;
  double duration_s = 0.0;  // [s] simulated
  bool passed = false;
  std::string reason;
  std::vector<ChannelSettling> channels;  // x, y, z, theta1, theta2, theta3
  std::optional<double> settling_time_s;  // [s] the latest channel's, when all settled
  double total_impulse_Ns = 0.0;          // [N·s] over the whole run
  // [N·s] up to 10 s after the overall settling time (paper 2's way of reporting Table 4), or the
  // whole run when it did not settle.
  double impulse_to_settling_Ns = 0.0;
  double max_position_error_after_settling_m = 0.0;    // [m] max |rho_i| after settling
  double max_attitude_error_after_settling_deg = 0.0;  // [deg] max |theta_i| after settling
  // The steady state over the last quarter of the run (from late_window_start_s), not the band's
  // edge: |rho| and the largest |theta_i|, mean and max (paper 2 Table 4's "steady-state error").
  double late_window_start_s = 0.0;           // [s]
  double late_position_error_mean_m = 0.0;    // [m]
  double late_position_error_max_m = 0.0;     // [m]
  double late_attitude_error_mean_deg = 0.0;  // [deg]
  double late_attitude_error_max_deg = 0.0;   // [deg]
  double final_position_error_m = 0.0;        // [m] |rho| at the end
  double final_attitude_error_deg = 0.0;      // [deg] rotation angle body-RSW at the end
  int w_mf_switches = 0;                      // changes of W_mf during the run
  double w_mf_failure =
      0.0;             // the W_mf flown with a failed thruster (scenario.w_mf_failure or a try)
  int w_mf_tries = 1;  // runs flown to find it (scenario.w_mf_failure_tries)
  // The Lyapunov controller's steps (inside the firing window) where no on-off set kept every
  // component of the Lyapunov rate non-positive (the ideal wrench beyond the thrusters, Eq. 29
  // breached), as a share of its steps; 0 for the DP controller.
  double lyapunov_inadmissible_share = 0.0;
  std::vector<PolicyUse> policies;
  SixDofHistory history;
  std::vector<SixDofThrusterUse> thrusters;
};

struct SixDofOptions {
  std::string policy_cache_dir;  // "" disables the cache
  int threads = 0;               // for the policies; 0: hardware concurrency
  // Receives (what, fraction done): "policies" while computing them, then "simulation".
  std::function<void(const std::string&, double)> progress;
};

// The DP problems the run needs, by name (nominal position, nominal attitude per axis, and the
// failed channel's): exposed for the benchmark and the tests.
std::vector<DpProblem> six_dof_policy_problems(const geom::Layout& layout,
                                               const SixDofScenario& scenario);

// Runs paper 2's controller (alloc/sim/README.md): DP policies per channel, enum allocation per
// channel with W_mf, pulse modulation in the firing window, coupled 6-DOF dynamics by RK4 at
// step_s; or, with scenario.controller kLyapunov, the section 3.4 baseline (reference models and
// the on-off selection of LyapunovSelection every step inside the firing window). Throws
// geom::InputError when the layout is not SPHERES-type, lacks mass or inertia, a failed id is
// unknown, or the Lyapunov controller is asked to fly with failed or stuck-on thrusters.
SixDofResult simulate_six_dof(const geom::Layout& layout, const SixDofScenario& scenario,
                              const SixDofOptions& options = {});

// Eq. 16 angles [rad] of a unit quaternion (w, x, y, z) taken with w >= 0.
Eigen::Vector3d eq16_angles_rad(const Eigen::Vector4d& q_wxyz);

}  // namespace thrustspace::alloc::sim
