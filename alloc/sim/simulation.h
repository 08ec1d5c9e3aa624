#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "alloc/sim/propulsion_mass.h"
#include "alloc/sim/scenario.h"
#include "geom/layout.h"

namespace thrustspace::alloc::sim {

// Sampled every scenario.output_interval_s (and at the last step).
struct TimeHistory {
  std::vector<double> time_s;
  std::vector<Eigen::Vector4d> q_NB;               // (w, x, y, z)
  std::vector<Eigen::Vector3d> euler_deg;          // [deg] yaw, pitch, roll
  std::vector<Eigen::Vector3d> omega_radps;        // [rad/s] p, q, r
  std::vector<double> error_deg;                   // [deg] rotation angle body -> target
  std::vector<Eigen::Vector3d> torque_command_Nm;  // [N·m] PD output
  std::vector<Eigen::Vector3d> torque_applied_Nm;  // [N·m] from the thrusters, mean over the
                                                   // interval ending at this row (0 at t = 0)
  std::vector<Eigen::VectorXd> thrust_N;           // [N] per thruster, mean over the same interval
  std::vector<double> propellant_kg;               // [kg] used so far
};

struct ThrusterUse {
  std::string id;
  int pulses = 0;
  double on_time_s = 0.0;                          // [s]
  double impulse_Ns = 0.0;                         // [N·s]
  double propellant_kg = 0.0;                      // [kg]
  std::vector<std::pair<double, double>> firings;  // [s] on intervals [start, end)
};

struct SimulationResult {
  std::string layout;
  std::string scenario;
  std::string allocator;
  std::string modulator;
  double duration_s = 0.0;                // [s] simulated (shorter than asked when it diverged)
  double step_s = 0.0;                    // [s]
  std::vector<std::string> failed_ids;    // off from failure_time_s
  std::vector<std::string> stuck_on_ids;  // at max_thrust_N from failure_time_s
  std::vector<std::string> degraded_ids;  // at degraded_fraction x max_thrust_N from then
  double failure_time_s = 0.0;            // [s]

  bool passed = false;
  std::string reason;                         // why it passed or failed, one sentence
  std::optional<double> settling_time_s;      // [s] from which the error stays inside the band
  double band_deg = 0.0;                      // [deg]
  double final_error_deg = 0.0;               // [deg]
  double max_error_deg = 0.0;                 // [deg]
  double max_error_after_settling_deg = 0.0;  // [deg]
  // The steady state: the error over the last quarter of the run (from late_window_start_s), its
  // mean and max, not the band's edge.
  double late_window_start_s = 0.0;  // [s]
  double late_error_mean_deg = 0.0;  // [deg]
  double late_error_max_deg = 0.0;   // [deg]
  double max_rate_radps = 0.0;       // [rad/s]
  double propellant_kg = 0.0;        // [kg]
  double total_impulse_Ns = 0.0;     // [N·s]
  int steps = 0;
  int allocations_exact = 0;  // allocator statuses over all steps
  int allocations_saturated = 0;
  int allocations_infeasible = 0;
  PropulsionMass mass;

  TimeHistory history;
  std::vector<ThrusterUse> thrusters;
};

// Runs the closed loop (alloc/sim/README.md): attitude dynamics with the layout's
// spacecraft.inertia_kgm2, PD law, the scenario's allocator on the torque columns of the layout
// minus the failed thrusters, per-thruster modulator, on/off thrusters at max_thrust_N, propellant
// by F / (Isp g0). From failure_time_s on, stuck-on thrusters fire continuously and the allocator
// (without them) is given the command minus their torque; degraded thrusters fire at their
// degraded_fraction of max_thrust_N and the allocator knows their lower bound. Throws
// geom::InputError when the layout lacks what the run needs (inertia, isp_s, a torque space), names
// an unknown failed id or an unknown allocator. `progress` receives the fraction done, about every
// 1 %.
SimulationResult simulate(const geom::Layout& layout, const Scenario& scenario,
                          const std::function<void(double)>& progress = {});

inline constexpr double kStandardGravity_mps2 = 9.80665;
// Resource guards: beyond these a run would take hours; simulate() refuses up front.
inline constexpr int kMaxSimulationThrusters = 1000;
inline constexpr long long kMaxSimulationSteps = 10000000;

}  // namespace thrustspace::alloc::sim
