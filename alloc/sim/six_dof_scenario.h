#pragma once

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "alloc/sim/dp_policy.h"
#include "alloc/sim/lyapunov.h"
#include "alloc/sim/relative_orbit.h"

namespace thrustspace::alloc::sim {

inline constexpr const char* kSixDofScenarioFormat = "thrustspace-scenario-6dof/1";

// The dynamic-programming parameters of one kind of channel (paper 2 Table 2): the grid ranges,
// the weights Q = diag(q1, q2) and R, the horizon T_final.
struct DpChannelSettings {
  double state1_max = 40.0;  // [m] position, or [deg] angle
  double state2_max = 1.5;   // [m/s] velocity, or [rad/s] rate
  double q1 = 0.03e-4;
  double q2 = 21e-4;
  double r = 1.0;
  double horizon_s = 500.0;  // [s]
};

// When a channel has settled: its error stays within max(fraction x |initial error|, floor) from
// some time to the end, for at least hold_s (the 2 % settling band of the paper's Table 4).
struct SettlingRule {
  double fraction = 0.02;
  double position_floor_m = 0.1;          // [m]
  double attitude_floor_deg = 1.0;        // [deg]
  double hold_s = 30.0;                   // [s]
  double divergence_distance_m = 1000.0;  // [m] the run stops as failed beyond it
  double divergence_rate_radps = 5.0;     // [rad/s]
};

// Which controller flies the manoeuvre: paper 2's DP policies with enum allocation and W_mf
// (JSON "dp"), or its baseline, the Lyapunov-based thruster selection of section 3.4
// ("lyapunov": reference models with Table 3's gains, thrusters chosen every step_s inside the
// firing window; every thruster commandable, none failed or stuck on).
enum class SixDofController { kDynamicProgramming, kLyapunov };

// Paper 2's 6-DOF manoeuvre of SPHERES relative to a target on the ISS orbit. Defaults are the
// nominal case of section 4.1: rho0 = (-10, 10, 10) m in RSW, theta0 = (30, 30, -30) deg (Eq. 16
// angles of the body relative to RSW), zero rates, 500 s; Table 2 for the policies, W_mf = 1.
struct SixDofScenario {
  std::string name = "taheri2020-nominal";
  std::string description;
  Eigen::Vector3d initial_position_m = Eigen::Vector3d(-10.0, 10.0, 10.0);  // [m] rho in RSW
  Eigen::Vector3d initial_velocity_mps = Eigen::Vector3d::Zero();           // [m/s] in RSW
  Eigen::Vector3d initial_angles_deg = Eigen::Vector3d(30.0, 30.0, -30.0);  // [deg] theta_i
  Eigen::Vector3d initial_rate_radps = Eigen::Vector3d::Zero();  // [rad/s] body rel. RSW, in B
  double duration_s = 500.0;                                     // [s]
  double step_s = 0.01;            // [s] integration step = minimum pulse time (10 ms)
  double control_period_s = 1.0;   // [s] Δt of the policies
  double firing_window_s = 0.2;    // [s] thrusting allowed at the start of each period
  double output_interval_s = 0.1;  // [s] rows of the time history
  OrbitalElements orbit;

  int grid_points = 700;            // per state (Table 2 text: 700 log-spaced points)
  double smallest_fraction = 1e-4;  // smallest |grid value| / range
  int actions = 41;                 // per channel (41 linearly spaced)
  DpChannelSettings position;       // Table 2, position control
  DpChannelSettings attitude{400.0, 2.6, 0.1, 0.5, 1.0, 200.0};  // Table 2, attitude control
  // The faulty channel's parameters (paper 2 Table 5, whose values our copy of the paper does not
  // print): Table 2's position weights, a stiffer attitude weight q1 = 0.2; alloc/sim/README.md.
  DpChannelSettings failed_position{40.0, 1.5, 0.03e-4, 21e-4, 1.0, 500.0};
  DpChannelSettings failed_attitude{400.0, 2.6, 0.2, 0.5, 1.0, 200.0};

  // The attitude error in the policies' cost: 2 sin(theta/2) (default; zero at whole turns only)
  // or Eq. 18's sin(theta) as printed (JSON "attitude_error": "2sin(theta/2)" or "sin(theta)").
  AngleError attitude_error = AngleError::kHalfAngleSine;

  std::vector<std::string> failed_ids;  // failed for the whole run (known to the controller)
  // Stuck open at max_thrust_N for the whole run (the controller cancels their wrench with the
  // others), and degraded to their layout's degraded_fraction (the controller allocates with it).
  std::vector<std::string> stuck_on_ids;
  std::vector<std::string> degraded_ids;
  double w_mf = 1.0;  // W_mf with all thrusters operative (section 4.1)
  // With a failed thruster (section 3.3): W_mf approaching from the side with two operative
  // thrusters (paper: 0.93; its per-failure tuning may need another value, alloc/sim/README.md) ...
  double w_mf_failure = 0.93;
  // Paper 2 tunes W_mf "for each of the 12 cases": with a failed thruster, these values in turn,
  // each a whole run, until one passes (the result says which); empty: w_mf_failure only.
  std::vector<double> w_mf_failure_tries;
  double w_mf_suspend = 10.0;    // ... approaching from the other side (position suspended) ...
  double switch_margin_m = 0.5;  // [m] ... until this far past the target on the good side ...
  double w_mf_hold = 2.0;        // ... and holding within hold_distance_m of the target
  double hold_distance_m = 0.5;  // [m]
  SettlingRule settling;
  SixDofController controller = SixDofController::kDynamicProgramming;
  LyapunovGains lyapunov;  // the "lyapunov" controller's reference models (Table 3)
  bool control = true;     // false: no thrust at all (a free-motion check of the dynamics)
};

// Reads a `thrustspace-scenario-6dof/1` file (alloc/sim/README.md); every key is optional except
// "format"; unknown keys are errors. Throws geom::InputError naming the file and the field.
SixDofScenario six_dof_scenario_from_json_file(const std::string& path);
SixDofScenario six_dof_scenario_from_json_text(const std::string& text, const std::string& source);
// The scenario as a `thrustspace-scenario-6dof/1` document (every field): reading it back gives
// the same scenario.
nlohmann::json six_dof_scenario_to_json(const SixDofScenario& scenario);
// Range checks; throws geom::InputError naming `source` and the field.
void check_six_dof_scenario(const SixDofScenario& scenario, const std::string& source);

}  // namespace thrustspace::alloc::sim
