#pragma once

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "alloc/sim/modulator.h"
#include "alloc/sim/pd_control.h"

namespace thrustspace::alloc::sim {

inline constexpr const char* kScenarioFormat = "thrustspace-scenario/1";

// When a run passes: the attitude error (rotation angle between body and target) settles inside
// band_deg and stays there to the end, for at least hold_s; it fails on divergence (error above
// divergence_deg or body rate above max_rate_radps) or when it never settles.
struct VerdictRule {
  double band_deg = 0.5;         // [deg]
  double hold_s = 30.0;          // [s]
  double divergence_deg = 90.0;  // [deg]
  double max_rate_radps = 1.0;   // [rad/s]
};

// Propulsion mass inputs (paper 1 Fig. 17); unset values take the paper's table (see
// propulsion_mass.h).
struct MassInputs {
  std::optional<double> thruster_unit_mass_kg;  // [kg] per thruster
  std::optional<double> tank_mass_kg;           // [kg]
  std::optional<double> other_mass_kg;          // [kg] valves, lines, regulator
};

// A closed-loop attitude manoeuvre. Defaults are paper 1's: from (0, 0, 0) to (10, 20, -15) deg in
// (yaw, pitch, roll), Table 6 gains, Table 7 PWPF, the lp allocator, 10 ms steps.
struct Scenario {
  std::string name = "ghobadi2020-manoeuvre";
  std::string description;
  Eigen::Vector3d initial_euler_deg = Eigen::Vector3d::Zero();            // [deg] yaw, pitch, roll
  Eigen::Vector3d target_euler_deg = Eigen::Vector3d(10.0, 20.0, -15.0);  // [deg]
  Eigen::Vector3d initial_rate_radps = Eigen::Vector3d::Zero();           // [rad/s] p, q, r
  std::optional<double> duration_s;  // [s]; unset: the layout's mission.duration_s, else 400
  double step_s = 0.01;              // [s] integration and control step
  double output_interval_s = 0.1;    // [s] between rows of the time history
  std::string allocator = "lp";
  PdGains gains;
  ModulatorSettings modulator;
  std::vector<std::string> failed_ids;  // thrusters dead from failure_time_s on
  // Thrusters stuck open at max_thrust_N from failure_time_s on (the controller, told of it,
  // cancels their torque with the others), and thrusters whose thrust drops to their layout's
  // degraded_fraction then (the controller allocates with the lower bound).
  std::vector<std::string> stuck_on_ids;
  std::vector<std::string> degraded_ids;
  double failure_time_s = 0.0;  // [s]
  VerdictRule verdict;
  MassInputs mass;
  bool control = true;  // false: no thrust at all (a free-tumbling check of the dynamics)
};

// Reads a `thrustspace-scenario/1` file (format documented in alloc/sim/README.md); every key is
// optional except "format", unknown keys are an error. Throws geom::InputError naming the file and
// the field.
Scenario scenario_from_json_file(const std::string& path);
Scenario scenario_from_json_text(const std::string& text, const std::string& source);
// The scenario as a `thrustspace-scenario/1` document (every field; an unset duration left out):
// reading it back gives the same scenario.
nlohmann::json scenario_to_json(const Scenario& scenario);

// Checks value ranges (step > 0, u_off < u_on, ...); throws geom::InputError naming `source` and
// the field. The loaders call it; call it again after changing values from flags.
void check_scenario(const Scenario& scenario, const std::string& source);

}  // namespace thrustspace::alloc::sim
