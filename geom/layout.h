#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace thrustspace::geom {

// Input limits, checked by every loader so that no later computation overflows or runs for hours:
// at most kMaxThrusters thrusters, and positions, torque arms and the centre of mass within
// kMaxCoordinate_m of the origin in every component, thrust bounds within kMaxThrust_N (specific
// impulse up to 1e7 s, failure rates up to 1e3 per second).
inline constexpr int kMaxThrusters = 10000;
inline constexpr double kMaxCoordinate_m = 1e6;
inline constexpr double kMaxThrust_N = 1e6;  // |max_thrust_N| and |min_thrust_N|
inline constexpr double kMinMass_kg = 1e-3;  // spacecraft.mass_kg
inline constexpr double kMaxMass_kg = 1e7;
inline constexpr double kMinInertia_kgm2 = 1e-9;  // principal moments of spacecraft.inertia_kgm2
inline constexpr double kMaxInertia_kgm2 = 1e9;

// Thruster ids: letters, digits and _ - . + #, 1 to kMaxIdLength characters, so that an id can be
// named in a comma-separated --fail list, an event name ("3:on"), a CSV cell and a report as is.
inline constexpr const char* kIdCharacters =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-.+#";
inline constexpr std::size_t kMaxIdLength = 64;

// How a thruster fails (layout `thrusters[].failure_modes`; a thruster that lists none fails
// `off` only, at its failure_rate_per_s):
//  - kOff: no thrust;
//  - kOn: stuck open at max_thrust_N, so the others must cancel its force and torque;
//  - kDegraded: thrust bounds scaled by the thruster's degraded_fraction.
enum class FailureMode { kOff, kOn, kDegraded };
const char* failure_mode_name(FailureMode mode);  // "off", "on", "degraded"

struct ThrusterFailureMode {
  FailureMode mode = FailureMode::kOff;
  // [1/s] >= 0; for kOff the thruster's failure_rate_per_s when unset, otherwise unknown.
  std::optional<double> failure_rate_per_s;
};

// How far a built thruster may differ from its drawing (layout `uncertainty`, overridden per
// thruster by `thrusters[].uncertainty`); zero when the layout says nothing. A position error needs
// the geometric form; in matrix form (no position) the direction error is a cone about the torque
// column (its magnitude kept) and about force_direction.
struct ThrusterErrors {
  double direction_error_deg = 0.0;    // [deg] in [0, 90): half-angle of the cone about u_T_B
  double thrust_error_fraction = 0.0;  // [-] in [0, 1): realised thrust (1 + e) T with |e| <= it
  double position_error_m = 0.0;       // [m] >= 0: half-width of the box about r_TB_B_m

  bool any() const {
    return direction_error_deg > 0.0 || thrust_error_fraction > 0.0 || position_error_m > 0.0;
  }
};

// One thruster. Frames: B is the body frame of the layout, T the thruster.
// A thruster is given in one of two forms:
//  - geometric: position r_TB_B_m and unit force direction u_T_B (the force on the spacecraft,
//    opposite the exhaust); its torque column is (r_TB_B_m - c) x u_T_B;
//  - matrix: torque_arm_m, the torque column itself [N·m per N] (a published configuration
//    matrix); u_T_B may accompany it (`force_direction` in the file) and then gives the force
//    column.
struct Thruster {
  std::string id;                               // unique within the layout
  std::optional<Eigen::Vector3d> r_TB_B_m;      // [m] geometric form only
  std::optional<Eigen::Vector3d> u_T_B;         // [-] unit force direction
  std::optional<Eigen::Vector3d> torque_arm_m;  // [N·m/N] matrix form only
  double max_thrust_N = 0.0;                    // [N] > min_thrust_N, > 0
  double min_thrust_N = 0.0;                    // [N] < 0 models a two-sided actuator
  std::optional<double> isp_s;                  // [s] specific impulse, > 0
  std::optional<double> failure_rate_per_s;     // [1/s] exponential life, >= 0
  // [s] in [0, 10]: the shortest pulse the valve gives (the simulation's modulator never fires
  // this thruster for less; Basilisk's MinOnTime).
  std::optional<double> min_on_time_s;
  std::vector<ThrusterFailureMode> failure_modes;  // empty: {kOff}
  std::optional<double> degraded_fraction;         // (0, 1): kDegraded's share of the bounds
  ThrusterErrors errors;                           // as built: the layout's uncertainty

  bool is_geometric() const { return r_TB_B_m.has_value(); }
  bool is_two_sided() const { return min_thrust_N < 0.0; }
  bool has_force_direction() const { return u_T_B.has_value(); }
};

// Per-thruster values used where a thruster omits them (as read from the file).
struct ThrusterDefaults {
  std::optional<double> max_thrust_N;        // [N]
  std::optional<double> min_thrust_N;        // [N]; 0 when neither thruster nor defaults give it
  std::optional<double> isp_s;               // [s]
  std::optional<double> failure_rate_per_s;  // [1/s]
  std::optional<double> min_on_time_s;       // [s]
  // The layout's `uncertainty` values, under which a thruster's own uncertainty applies (a scene
  // read for a sidecar layout gets them here).
  ThrusterErrors errors;
};

// What the mission asks of the layout. Every value is optional; a command that needs a missing one
// names the key to add.
struct Mission {
  std::optional<double> duration_s;          // [s] > 0
  std::optional<double> required_torque_Nm;  // [N·m] >= 0, radius of the required-torque sphere
  std::optional<double> required_force_N;    // [N] >= 0, radius of the required-force sphere
  std::optional<double> target_reliability;  // (0, 1)
  std::optional<int> redundancy_level;       // >= 0
  // >= 0: failure events (thruster modes, group events) every combination of which must keep the
  // required sphere (NASA's "two-fault tolerant" is 2).
  std::optional<int> fault_tolerance;
};

// Thrusters that fail together (layout `failure_groups[]`): a pod, a propellant manifold, a valve,
// a driver board. Its event takes every member off. `isolates`: the group's valve can be closed on
// a member stuck on, turning that member's kOn failure into this group's event.
struct FailureGroup {
  std::string id;              // unique among groups; named "group:ID" in event lists
  std::string kind;            // "pod", "manifold", "valve", "driver", ... (free text, an id)
  std::vector<int> thrusters;  // member indices, increasing, at least one
  std::optional<double> failure_rate_per_s;  // [1/s] >= 0
  bool isolates = false;
  // Where a scene's thruster extras first named the group (for messages); empty for a group of
  // the layout file's failure_groups.
  std::string origin;
};

// An operating mode with some thrusters inhibited (layout `modes[]`), e.g. docking with the jets
// that face the target off; it may ask for its own torque sphere.
struct InhibitMode {
  std::string id;
  std::vector<int> inhibited;                // thruster indices, increasing
  std::optional<double> required_torque_Nm;  // [N·m] >= 0; the mission's when unset
};

// A point of the centre of mass's travel over the mission (e.g. as propellant is used).
struct CenterOfMassPoint {
  double t_s = 0.0;                                      // [s] mission time, increasing
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // [m] in B
};

// Where the built vehicle's centre of mass may be (layout `uncertainty`): anywhere in the box of
// half-widths center_of_mass_box_m about center_of_mass_m or, with a path, about any point of the
// path (piecewise linear in time between its points). Per-thruster errors are in
// Thruster::errors; `defaults` is what the file gave at the top level.
struct Uncertainty {
  ThrusterErrors defaults;
  Eigen::Vector3d center_of_mass_box_m = Eigen::Vector3d::Zero();  // [m] half-widths >= 0
  std::vector<CenterOfMassPoint> center_of_mass_path_m;            // empty: no travel
};

// A triangle mesh in the body frame, used for rendering only.
struct BodyMesh {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> vertices_m;  // [m] V x 3
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> triangles;      // T x 3 vertex indices

  bool empty() const { return triangles.rows() == 0; }
};

struct Spacecraft {
  std::optional<double> mass_kg;                // [kg] > 0
  std::optional<Eigen::Matrix3d> inertia_kgm2;  // [kg·m²] symmetric positive definite, about c
  std::optional<std::string> mesh;              // body mesh file as written in the layout
};

// An immutable thruster layout, as loaded from a `thrustspace-layout/1` file or a scene.
struct Layout {
  std::string name;
  std::string description;
  std::string source;                                          // file it was read from
  Eigen::Vector3d center_of_mass_m = Eigen::Vector3d::Zero();  // [m] c, in B
  ThrusterDefaults defaults;
  Mission mission;
  Spacecraft spacecraft;
  std::vector<Thruster> thrusters;
  std::vector<FailureGroup> failure_groups;
  std::vector<InhibitMode> modes;
  Uncertainty uncertainty;
  BodyMesh body;                      // the spacecraft body: scene meshes or spacecraft.mesh
  std::vector<std::string> warnings;  // said while loading (snapped values, ignored metadata)

  int size() const { return static_cast<int>(thrusters.size()); }
  std::vector<std::string> ids() const;
  // Index of the thruster with this id, or -1.
  int index_of(const std::string& id) const;
  // True when every thruster has a force direction, so force and wrench spaces exist.
  bool has_force_directions() const;
  bool is_geometric() const;    // every thruster in geometric form
  bool is_matrix_form() const;  // every thruster in matrix form
  // The failure mode list of thruster i, {kOff} when it lists none.
  std::vector<ThrusterFailureMode> failure_modes_of(int i) const;
  // True when some thruster fails otherwise than off or some failure group exists: failures are
  // then events (geom/failure_events.h), not thruster subsets.
  bool has_failure_events() const;
  int group_index(const std::string& id) const;  // -1 when none has it
  int mode_index(const std::string& id) const;   // -1 when none has it
  // True when some thruster has an error or the centre of mass moves (a box or a path of more
  // than one distinct point): the layout is then a set of admissible realisations.
  bool has_uncertainty() const;
};

// The thruster indices named by a comma-separated id list ("1,8"); "" names none. Throws
// InputError naming `source` (the caller's name for the list: a file and field, or a flag) for
// an unknown or repeated id.
std::vector<int> thruster_indices(const Layout& layout, const std::string& ids,
                                  const std::string& source);

// Thruster indices as a mask over the layout (size n). Throws InputError naming `failed` for an
// index out of range.
std::vector<bool> failure_mask(const Layout& layout, const std::vector<int>& failed);

// The layout with every max thrust 1 N and each min scaled with it (min_i / max_i): attainable
// sets scale linearly with a common max thrust, so sizing happens here.
Layout unit_thrust_layout(const Layout& layout);

// A direction made unit length robustly: divided first by its largest |component| (so tiny,
// huge and axis-aligned vectors come out exact), then by its norm.
// Precondition: finite and not zero (checked by the loaders, which name the field).
Eigen::Vector3d unit_direction(const Eigen::Vector3d& v);

}  // namespace thrustspace::geom
