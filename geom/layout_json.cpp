#include "geom/layout_json.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "geom/formats.h"
#include "geom/input_error.h"
#include "geom/internal/scene_plugin.h"
#include "geom/internal/thruster_extras.h"
#include "geom/internal/thruster_values.h"
#include "geom/json_reader.h"

namespace thrustspace::geom {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using Reader = JsonReader;

// A per-thruster value (max_thrust_N, ...), checked by its key's rule.
std::optional<double> OptionalThrusterValue(const Reader& in, const json& object,
                                            const std::string& path, const char* key) {
  std::optional<double> number = in.OptionalNumber(object, path, key);
  if (number) internal::check_value(key, *number, in.source(), Reader::Join(path, key));
  return number;
}

// A position or arm [m] within kMaxCoordinate_m in every component.
Eigen::Vector3d Coordinates(const Reader& in, const json& value, const std::string& path) {
  const Eigen::Vector3d v = in.Vector3(value, path);
  if (v.cwiseAbs().maxCoeff() > kMaxCoordinate_m) {
    in.Fail(path, "coordinates within 1e6 m of the origin", describe_json(value));
  }
  return v;
}

// --- sections -------------------------------------------------------------------------------

ThrusterDefaults ReadDefaults(const Reader& in, const json& value) {
  const std::string path = "defaults";
  in.Object(value, path,
            {"max_thrust_N", "min_thrust_N", "isp_s", "failure_rate_per_s", "min_on_time_s"});
  ThrusterDefaults defaults;
  defaults.max_thrust_N = OptionalThrusterValue(in, value, path, "max_thrust_N");
  defaults.min_thrust_N = OptionalThrusterValue(in, value, path, "min_thrust_N");
  defaults.isp_s = OptionalThrusterValue(in, value, path, "isp_s");
  defaults.failure_rate_per_s = OptionalThrusterValue(in, value, path, "failure_rate_per_s");
  defaults.min_on_time_s = OptionalThrusterValue(in, value, path, "min_on_time_s");
  if (defaults.max_thrust_N && defaults.min_thrust_N &&
      !(*defaults.min_thrust_N < *defaults.max_thrust_N)) {
    in.Fail("defaults.min_thrust_N", "min_thrust_N < max_thrust_N",
            internal::describe(*defaults.min_thrust_N) + " with max_thrust_N " +
                internal::describe(*defaults.max_thrust_N));
  }
  return defaults;
}

Mission ReadMission(const Reader& in, const json& value) {
  const std::string path = "mission";
  in.Object(value, path,
            {"duration_s", "required_torque_Nm", "required_force_N", "target_reliability",
             "redundancy_level", "fault_tolerance"});
  Mission mission;
  mission.duration_s = in.OptionalNumber(value, path, "duration_s");
  if (mission.duration_s && !(*mission.duration_s > 0.0)) {
    in.Fail("mission.duration_s", "a duration > 0 [s]", internal::describe(*mission.duration_s));
  }
  mission.required_torque_Nm = in.OptionalNumber(value, path, "required_torque_Nm");
  if (mission.required_torque_Nm && !(*mission.required_torque_Nm >= 0.0)) {
    in.Fail("mission.required_torque_Nm", "a torque >= 0 [N·m]",
            internal::describe(*mission.required_torque_Nm));
  }
  mission.required_force_N = in.OptionalNumber(value, path, "required_force_N");
  if (mission.required_force_N && !(*mission.required_force_N >= 0.0)) {
    in.Fail("mission.required_force_N", "a force >= 0 [N]",
            internal::describe(*mission.required_force_N));
  }
  mission.target_reliability = in.OptionalNumber(value, path, "target_reliability");
  if (mission.target_reliability &&
      !(*mission.target_reliability > 0.0 && *mission.target_reliability < 1.0)) {
    in.Fail("mission.target_reliability", "a probability strictly between 0 and 1",
            internal::describe(*mission.target_reliability));
  }
  if (value.contains("redundancy_level")) {
    const int level = in.Integer(value.at("redundancy_level"), "mission.redundancy_level");
    if (level < 0) in.Fail("mission.redundancy_level", "an integer >= 0", std::to_string(level));
    mission.redundancy_level = level;
  }
  if (value.contains("fault_tolerance")) {
    const int level = in.Integer(value.at("fault_tolerance"), "mission.fault_tolerance");
    if (level < 0) in.Fail("mission.fault_tolerance", "an integer >= 0", std::to_string(level));
    mission.fault_tolerance = level;
  }
  return mission;
}

Eigen::Matrix3d ReadInertia(const Reader& in, const json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 3) {
    in.Fail(path, "a 3 x 3 array of numbers [kg·m²]", describe_json(value));
  }
  Eigen::Matrix3d inertia;
  for (int row = 0; row < 3; ++row) {
    inertia.row(row) = in.Vector3(value[row], path + "[" + std::to_string(row) + "]").transpose();
  }
  // Symmetry as typed: the two off-diagonal copies must agree to the last few digits.
  const double scale = inertia.cwiseAbs().maxCoeff();
  for (int row = 0; row < 3; ++row) {
    for (int col = row + 1; col < 3; ++col) {
      if (std::abs(inertia(row, col) - inertia(col, row)) > 1e-12 * scale) {
        in.Fail(path + "[" + std::to_string(row) + "][" + std::to_string(col) + "]",
                "a symmetric inertia matrix (equal to [" + std::to_string(col) + "][" +
                    std::to_string(row) + "] = " + internal::describe(inertia(col, row)) + ")",
                internal::describe(inertia(row, col)));
      }
    }
  }
  if (Eigen::LLT<Eigen::Matrix3d>(inertia).info() != Eigen::Success || !(scale > 0.0)) {
    in.Fail(path, "a positive definite inertia matrix", describe_json(value));
  }
  // Physical range: what a simulation can integrate without overflow or a stiff blow-up.
  const Eigen::Vector3d moments =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues();
  if (!(moments.maxCoeff() <= kMaxInertia_kgm2 && moments.minCoeff() >= kMinInertia_kgm2 &&
        moments.minCoeff() >= 1e-9 * moments.maxCoeff())) {
    in.Fail(path,
            "principal moments in [1e-9, 1e9] kg·m², the smallest at least 1e-9 of the largest",
            "moments " + internal::describe(moments.minCoeff()) + " to " +
                internal::describe(moments.maxCoeff()));
  }
  return inertia;
}

Spacecraft ReadSpacecraft(const Reader& in, const json& value) {
  const std::string path = "spacecraft";
  in.Object(value, path, {"mass_kg", "inertia_kgm2", "mesh"});
  Spacecraft spacecraft;
  spacecraft.mass_kg = in.OptionalNumber(value, path, "mass_kg");
  if (spacecraft.mass_kg &&
      !(*spacecraft.mass_kg >= kMinMass_kg && *spacecraft.mass_kg <= kMaxMass_kg)) {
    in.Fail("spacecraft.mass_kg", "a mass in [1e-3, 1e7] [kg]",
            internal::describe(*spacecraft.mass_kg));
  }
  if (value.contains("inertia_kgm2")) {
    spacecraft.inertia_kgm2 = ReadInertia(in, value.at("inertia_kgm2"), "spacecraft.inertia_kgm2");
  }
  if (value.contains("mesh")) {
    spacecraft.mesh = in.String(value.at("mesh"), "spacecraft.mesh");
    if (spacecraft.mesh->empty()) in.Fail("spacecraft.mesh", "a file name", "\"\"");
  }
  return spacecraft;
}

// The scene options of an "import" object, and its mesh path.
std::pair<std::string, SceneOptions> ReadImport(const Reader& in, const json& value) {
  const std::string path = "import";
  in.Object(value, path, {"mesh", "thruster_prefix", "thrust_axis", "mesh_scale", "snap_grid_m"});
  if (!value.contains("mesh")) in.Fail("import.mesh", "the scene file to import", "nothing");
  const std::string mesh = in.String(value.at("mesh"), "import.mesh");
  SceneOptions options;
  if (value.contains("thruster_prefix")) {
    options.thruster_prefix = in.String(value.at("thruster_prefix"), "import.thruster_prefix");
  }
  if (value.contains("thrust_axis")) {
    options.thrust_axis = in.String(value.at("thrust_axis"), "import.thrust_axis");
  }
  options.mesh_scale = in.OptionalNumber(value, path, "mesh_scale");
  options.snap_grid_m = in.OptionalNumber(value, path, "snap_grid_m");
  return {mesh, options};
}

// Free text that reaches every output (terminal, CSV, HTML): bounded, and without control
// characters (a NUL or an escape sequence would corrupt them); a description may break lines.
void CheckText(const Reader& in, const std::string& text, const std::string& field,
               std::size_t max_length, bool lines) {
  if (text.size() > max_length) {
    in.Fail(field, "at most " + std::to_string(max_length) + " characters",
            std::to_string(text.size()) + " characters");
  }
  for (std::size_t k = 0; k < text.size(); ++k) {
    const unsigned char c = static_cast<unsigned char>(text[k]);
    if ((c < 0x20 && !(lines && (c == '\n' || c == '\t'))) || c == 0x7f) {
      char code[16];
      std::snprintf(code, sizeof code, "\\x%02x", c);
      in.Fail(field,
              std::string("text without control characters") +
                  (lines ? " (line breaks and tabs are fine)" : ""),
              std::string("the character ") + code + " at position " + std::to_string(k));
    }
  }
}

// A failure rate [1/s] in [0, 1e3], as failure_rate_per_s everywhere.
std::optional<double> OptionalRate(const Reader& in, const json& object, const std::string& path) {
  return OptionalThrusterValue(in, object, path, "failure_rate_per_s");
}

// thrusters[i].failure_modes: "off" | "on" | "degraded", or {"mode": ..., "failure_rate_per_s":
// ...}, each mode once; and degraded_fraction in (0, 1), required by (and only with) "degraded".
void ReadFailureModes(const Reader& in, const json& value, const std::string& path,
                      Thruster& thruster) {
  if (value.contains("failure_modes")) {
    const std::string list_path = path + ".failure_modes";
    const json& list = value.at("failure_modes");
    if (!list.is_array() || list.empty()) {
      in.Fail(list_path, "a non-empty array of failure modes (\"off\", \"on\", \"degraded\")",
              describe_json(list));
    }
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string entry_path = list_path + "[" + std::to_string(k) + "]";
      const json& entry = list[k];
      ThrusterFailureMode mode;
      std::string name;
      std::string name_path = entry_path;
      if (entry.is_object()) {
        in.Object(entry, entry_path, {"mode", "failure_rate_per_s"});
        if (!entry.contains("mode")) in.Fail(entry_path + ".mode", "a failure mode", "nothing");
        name_path = entry_path + ".mode";
        name = in.String(entry.at("mode"), name_path);
        mode.failure_rate_per_s = OptionalRate(in, entry, entry_path);
      } else if (entry.is_string()) {
        name = entry.get<std::string>();
      } else {
        in.Fail(entry_path, "a failure mode name or {\"mode\": ..., \"failure_rate_per_s\": ...}",
                describe_json(entry));
      }
      if (name == "off") {
        mode.mode = FailureMode::kOff;
      } else if (name == "on") {
        mode.mode = FailureMode::kOn;
      } else if (name == "degraded") {
        mode.mode = FailureMode::kDegraded;
      } else {
        in.Fail(name_path, "one of \"off\", \"on\", \"degraded\"", "\"" + name + "\"");
      }
      for (const ThrusterFailureMode& before : thruster.failure_modes) {
        if (before.mode == mode.mode)
          in.Fail(name_path, "each mode once", "\"" + name + "\" again");
      }
      if (mode.mode == FailureMode::kOff && !mode.failure_rate_per_s) {
        mode.failure_rate_per_s = thruster.failure_rate_per_s;
      }
      thruster.failure_modes.push_back(mode);
    }
  }
  const bool degrades =
      std::any_of(thruster.failure_modes.begin(), thruster.failure_modes.end(),
                  [](const ThrusterFailureMode& m) { return m.mode == FailureMode::kDegraded; });
  thruster.degraded_fraction = in.OptionalNumber(value, path, "degraded_fraction");
  if (thruster.degraded_fraction &&
      !(*thruster.degraded_fraction > 0.0 && *thruster.degraded_fraction < 1.0)) {
    in.Fail(path + ".degraded_fraction", "a fraction strictly between 0 and 1",
            internal::describe(*thruster.degraded_fraction));
  }
  if (degrades && !thruster.degraded_fraction) {
    in.Fail(path + ".degraded_fraction",
            "the degraded thrust as a fraction of the bounds (failure_modes lists \"degraded\")",
            "nothing");
  }
}

// Uncertainty values (layout `uncertainty`, `thrusters[].uncertainty`) over `base`.
ThrusterErrors ReadErrors(const Reader& in, const json& object, const std::string& path,
                          ThrusterErrors errors) {
  if (auto angle = in.OptionalNumber(object, path, "direction_error_deg")) {
    if (!(*angle >= 0.0 && *angle < 90.0)) {
      in.Fail(Reader::Join(path, "direction_error_deg"),
              "a cone half-angle in [0, 90) [deg] (a cone of 90 deg or more admits thrust "
              "sideways or backwards)",
              internal::describe(*angle));
    }
    errors.direction_error_deg = *angle;
  }
  if (auto fraction = in.OptionalNumber(object, path, "thrust_error_fraction")) {
    if (!(*fraction >= 0.0 && *fraction < 1.0)) {
      in.Fail(Reader::Join(path, "thrust_error_fraction"), "a fraction in [0, 1)",
              internal::describe(*fraction));
    }
    errors.thrust_error_fraction = *fraction;
  }
  if (auto half_width = in.OptionalNumber(object, path, "position_error_m")) {
    if (!(*half_width >= 0.0 && *half_width <= kMaxCoordinate_m)) {
      in.Fail(Reader::Join(path, "position_error_m"), "a box half-width in [0, 1e6] [m]",
              internal::describe(*half_width));
    }
    errors.position_error_m = *half_width;
  }
  return errors;
}

Uncertainty ReadUncertainty(const Reader& in, const json& value) {
  const std::string path = "uncertainty";
  in.Object(value, path,
            {"direction_error_deg", "thrust_error_fraction", "position_error_m",
             "center_of_mass_box_m", "center_of_mass_path_m"});
  Uncertainty uncertainty;
  uncertainty.defaults = ReadErrors(in, value, path, {});
  if (value.contains("center_of_mass_box_m")) {
    const std::string field = path + ".center_of_mass_box_m";
    const Eigen::Vector3d box = Coordinates(in, value.at("center_of_mass_box_m"), field);
    if (!(box.minCoeff() >= 0.0)) {
      in.Fail(field, "half-widths >= 0 [m] about the centre of mass",
              describe_json(value.at("center_of_mass_box_m")));
    }
    uncertainty.center_of_mass_box_m = box;
  }
  if (value.contains("center_of_mass_path_m")) {
    const std::string field = path + ".center_of_mass_path_m";
    const json& list = value.at("center_of_mass_path_m");
    if (!list.is_array() || list.empty()) {
      in.Fail(field, "a non-empty array of {\"t_s\": time [s], \"position_m\": [x, y, z]}",
              describe_json(list));
    }
    if (list.size() > 100000) in.Fail(field, "at most 100000 points", std::to_string(list.size()));
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string at = field + "[" + std::to_string(k) + "]";
      const json& point = list[k];
      if (!point.is_object()) {
        in.Fail(at, "an object {\"t_s\": time [s], \"position_m\": [x, y, z]}",
                describe_json(point));
      }
      in.Object(point, at, {"t_s", "position_m"});
      if (!point.contains("t_s")) in.Fail(at + ".t_s", "the point's mission time [s]", "nothing");
      if (!point.contains("position_m")) {
        in.Fail(at + ".position_m", "the centre of mass [m] at t_s", "nothing");
      }
      CenterOfMassPoint p;
      p.t_s = in.Number(point.at("t_s"), at + ".t_s");
      if (k > 0 && !(p.t_s > uncertainty.center_of_mass_path_m.back().t_s)) {
        in.Fail(at + ".t_s",
                "a time after the previous point's (" +
                    internal::describe(uncertainty.center_of_mass_path_m.back().t_s) + " s)",
                internal::describe(p.t_s));
      }
      p.position_m = Coordinates(in, point.at("position_m"), at + ".position_m");
      uncertainty.center_of_mass_path_m.push_back(p);
    }
  }
  return uncertainty;
}

// A thruster's errors need what they perturb: a position error the geometric form, a moving
// centre of mass a force direction. (A matrix-form thruster's direction error is a cone about its
// torque column and about its force_direction, geom/robust.h.)
void CheckErrorsFit(const Reader& in, const Thruster& thruster, const std::string& path,
                    bool own_errors, const Uncertainty& uncertainty, bool com_moves) {
  const std::string where = own_errors ? path + ".uncertainty." : "uncertainty.";
  if (!thruster.is_geometric()) {
    if (thruster.errors.position_error_m > 0.0) {
      in.Fail(where + "position_error_m",
              "a position error only for geometric thrusters (position_m + direction)",
              path + " in matrix form (torque_arm_m)");
    }
    if (com_moves && !thruster.has_force_direction()) {
      const bool box = uncertainty.center_of_mass_box_m.maxCoeff() > 0.0;
      in.Fail(
          std::string("uncertainty.") + (box ? "center_of_mass_box_m" : "center_of_mass_path_m"),
          "a moving centre of mass only when every thruster has a force direction",
          path + " in matrix form without force_direction");
    }
  }
}

Thruster ReadThruster(const Reader& in, const json& value, int index,
                      const ThrusterDefaults& defaults, const Uncertainty& uncertainty) {
  const std::string path = "thrusters[" + std::to_string(index) + "]";
  in.Object(value, path,
            {"id", "position_m", "direction", "torque_arm_m", "force_direction", "max_thrust_N",
             "min_thrust_N", "isp_s", "failure_rate_per_s", "min_on_time_s", "failure_modes",
             "degraded_fraction", "uncertainty"});
  Thruster thruster;
  thruster.id =
      value.contains("id") ? in.String(value.at("id"), path + ".id") : std::to_string(index + 1);
  internal::check_id(thruster.id, in.source(), path + ".id");

  const bool has_position = value.contains("position_m");
  const bool has_direction = value.contains("direction");
  const bool has_arm = value.contains("torque_arm_m");
  if (has_arm && (has_position || has_direction)) {
    in.Fail(path + "." + (has_position ? "position_m" : "direction"),
            "either position_m + direction (geometric form) or torque_arm_m (matrix form)",
            "both forms in one thruster");
  }
  if (value.contains("force_direction") && !has_arm) {
    in.Fail(
        path + ".force_direction", "force_direction only beside torque_arm_m",
        has_direction ? "it beside direction (use direction alone)" : "it without torque_arm_m");
  }
  if (has_arm) {
    thruster.torque_arm_m = Coordinates(in, value.at("torque_arm_m"), path + ".torque_arm_m");
    if (value.contains("force_direction")) {
      thruster.u_T_B = in.Direction(value.at("force_direction"), path + ".force_direction");
    }
  } else if (has_position || has_direction) {
    if (!has_position) in.Fail(path + ".position_m", "a position [m] beside direction", "nothing");
    if (!has_direction) in.Fail(path + ".direction", "a direction beside position_m", "nothing");
    thruster.r_TB_B_m = Coordinates(in, value.at("position_m"), path + ".position_m");
    thruster.u_T_B = in.Direction(value.at("direction"), path + ".direction");
  } else {
    in.Fail(path, "position_m + direction or torque_arm_m", "neither");
  }

  internal::ThrusterValues given;
  given.max_thrust_N = OptionalThrusterValue(in, value, path, "max_thrust_N");
  given.min_thrust_N = OptionalThrusterValue(in, value, path, "min_thrust_N");
  given.isp_s = OptionalThrusterValue(in, value, path, "isp_s");
  given.failure_rate_per_s = OptionalThrusterValue(in, value, path, "failure_rate_per_s");
  given.min_on_time_s = OptionalThrusterValue(in, value, path, "min_on_time_s");
  internal::apply_values(thruster, given, defaults, {in.source(), path + ".", "defaults"});
  ReadFailureModes(in, value, path, thruster);
  thruster.errors = uncertainty.defaults;
  const bool own_errors = value.contains("uncertainty");
  if (own_errors) {
    const json& own = value.at("uncertainty");
    in.Object(own, path + ".uncertainty",
              {"direction_error_deg", "thrust_error_fraction", "position_error_m"});
    thruster.errors = ReadErrors(in, own, path + ".uncertainty", thruster.errors);
  }
  return thruster;
}

void CheckUniqueIds(const Reader& in, const std::vector<Thruster>& thrusters) {
  std::map<std::string, int> first;
  for (int i = 0; i < static_cast<int>(thrusters.size()); ++i) {
    const auto [it, inserted] = first.emplace(thrusters[i].id, i);
    if (!inserted) {
      in.Fail("thrusters[" + std::to_string(i) + "].id",
              "a unique id (thrusters[" + std::to_string(it->second) + "] has it already)",
              "\"" + thrusters[i].id + "\"");
    }
  }
}

// A list of thruster ids (failure_groups[g].thrusters, modes[m].inhibited) as increasing indices:
// each a known id, once.
std::vector<int> ThrusterList(const Reader& in, const Layout& layout, const json& value,
                              const std::string& path, bool allow_empty) {
  const std::vector<std::string> ids = in.Strings(value, path, "thruster ids");
  if (ids.empty() && !allow_empty) in.Fail(path, "at least one thruster id", "an empty list");
  std::vector<int> out;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const std::string entry = path + "[" + std::to_string(k) + "]";
    const int index = layout.index_of(ids[k]);
    if (index < 0) in.Fail(entry, "the id of a thruster of this layout", "\"" + ids[k] + "\"");
    if (std::find(out.begin(), out.end(), index) != out.end()) {
      in.Fail(entry, "each thruster once", "\"" + ids[k] + "\" again");
    }
    out.push_back(index);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// failure_groups[]: the layout file's groups. With a scene, `layout.failure_groups` holds on entry
// the groups its nodes' extras name: an entry with such a group's id gives (or overrides) its
// kind, rate and isolation and lists no thrusters (the members are the nodes that name it); the
// scene's other groups follow the file's. `fields` gets each group's name for messages.
void ReadFailureGroups(const Reader& in, Layout& layout, const json& value,
                       std::vector<std::string>& fields) {
  if (!value.is_array()) in.Fail("failure_groups", "an array of groups", describe_json(value));
  std::vector<FailureGroup> scene = std::move(layout.failure_groups);
  std::vector<bool> scene_used(scene.size(), false);
  std::vector<FailureGroup> groups;
  for (std::size_t g = 0; g < value.size(); ++g) {
    const std::string path = "failure_groups[" + std::to_string(g) + "]";
    const json& entry = value[g];
    in.Object(entry, path, {"id", "kind", "thrusters", "failure_rate_per_s", "isolates"});
    FailureGroup group;
    if (!entry.contains("id")) in.Fail(path + ".id", "a group id", "nothing");
    group.id = in.String(entry.at("id"), path + ".id");
    internal::check_id(group.id, in.source(), path + ".id");
    for (std::size_t before = 0; before < groups.size(); ++before) {
      if (groups[before].id == group.id) {
        in.Fail(path + ".id",
                "a unique group id (failure_groups[" + std::to_string(before) + "] has it)",
                "\"" + group.id + "\"");
      }
    }
    const auto in_scene = std::find_if(scene.begin(), scene.end(),
                                       [&](const FailureGroup& s) { return s.id == group.id; });
    const FailureGroup* named = in_scene == scene.end() ? nullptr : &*in_scene;
    if (named != nullptr) {
      scene_used[static_cast<std::size_t>(in_scene - scene.begin())] = true;
      group = *named;
    }
    if (entry.contains("kind")) {
      group.kind = in.String(entry.at("kind"), path + ".kind");
      internal::check_id(group.kind, in.source(), path + ".kind");
    } else if (group.kind.empty()) {
      in.Fail(path + ".kind", "what fails together: pod, manifold, valve, driver, ...", "nothing");
    }
    if (named != nullptr) {
      if (entry.contains("thrusters")) {
        in.Fail(path + ".thrusters",
                "no thrusters list for a group the scene's extras name (its members are the "
                "nodes that name it, first " +
                    named->origin + ")",
                "a list");
      }
    } else {
      if (!entry.contains("thrusters"))
        in.Fail(path + ".thrusters", "member thruster ids", "nothing");
      group.thrusters = ThrusterList(in, layout, entry.at("thrusters"), path + ".thrusters", false);
    }
    if (auto rate = OptionalRate(in, entry, path)) group.failure_rate_per_s = rate;
    if (entry.contains("isolates"))
      group.isolates = in.Boolean(entry.at("isolates"), path + ".isolates");
    groups.push_back(std::move(group));
    fields.push_back(path);
  }
  for (std::size_t k = 0; k < scene.size(); ++k) {
    if (scene_used[k]) continue;
    fields.push_back(scene[k].origin);
    groups.push_back(std::move(scene[k]));
  }
  layout.failure_groups = std::move(groups);
}

std::vector<InhibitMode> ReadModes(const Reader& in, const Layout& layout, const json& value) {
  if (!value.is_array()) in.Fail("modes", "an array of inhibit modes", describe_json(value));
  std::vector<InhibitMode> modes;
  for (std::size_t m = 0; m < value.size(); ++m) {
    const std::string path = "modes[" + std::to_string(m) + "]";
    const json& entry = value[m];
    in.Object(entry, path, {"id", "inhibited", "required_torque_Nm"});
    InhibitMode mode;
    if (!entry.contains("id")) in.Fail(path + ".id", "a mode id", "nothing");
    mode.id = in.String(entry.at("id"), path + ".id");
    internal::check_id(mode.id, in.source(), path + ".id");
    for (std::size_t before = 0; before < modes.size(); ++before) {
      if (modes[before].id == mode.id) {
        in.Fail(path + ".id", "a unique mode id (modes[" + std::to_string(before) + "] has it)",
                "\"" + mode.id + "\"");
      }
    }
    if (!entry.contains("inhibited")) {
      in.Fail(path + ".inhibited", "the ids of the thrusters this mode inhibits", "nothing");
    }
    mode.inhibited = ThrusterList(in, layout, entry.at("inhibited"), path + ".inhibited", true);
    mode.required_torque_Nm = in.OptionalNumber(entry, path, "required_torque_Nm");
    if (mode.required_torque_Nm && !(*mode.required_torque_Nm >= 0.0)) {
      in.Fail(path + ".required_torque_Nm", "a torque >= 0 [N·m]",
              internal::describe(*mode.required_torque_Nm));
    }
    modes.push_back(std::move(mode));
  }
  return modes;
}

std::string Resolve(const std::string& base_dir, const std::string& file) {
  const fs::path path(file);
  if (path.is_absolute() || base_dir.empty()) return path.lexically_normal().string();
  return (fs::path(base_dir) / path).lexically_normal().string();
}

}  // namespace

Layout layout_from_json_text(const std::string& text, const std::string& source,
                             const std::string& base_dir, const SceneOptions& scene_overrides) {
  const Reader in(source);
  const json root = parse_json(text, source);

  in.Object(root, "",
            {"format", "name", "description", "center_of_mass_m", "defaults", "mission",
             "spacecraft", "thrusters", "import", "failure_groups", "modes", "uncertainty"});
  in.Format(root, kLayoutFormat);

  Layout layout;
  layout.source = source;
  layout.name =
      root.contains("name") ? in.String(root.at("name"), "name") : fs::path(source).stem().string();
  if (root.contains("name")) CheckText(in, layout.name, "name", 200, false);
  if (root.contains("description")) {
    layout.description = in.String(root.at("description"), "description");
    CheckText(in, layout.description, "description", 20000, true);
  }
  if (root.contains("center_of_mass_m")) {
    layout.center_of_mass_m = Coordinates(in, root.at("center_of_mass_m"), "center_of_mass_m");
  }
  if (root.contains("defaults")) layout.defaults = ReadDefaults(in, root.at("defaults"));
  if (root.contains("mission")) layout.mission = ReadMission(in, root.at("mission"));
  if (root.contains("spacecraft")) layout.spacecraft = ReadSpacecraft(in, root.at("spacecraft"));
  if (root.contains("uncertainty"))
    layout.uncertainty = ReadUncertainty(in, root.at("uncertainty"));

  const bool has_import = root.contains("import");
  if (has_import && root.contains("thrusters")) {
    in.Fail("thrusters", "thrusters from import.mesh or from this list, not both",
            "both import and thrusters");
  }
  if (has_import) {
    const auto [mesh, import_options] = ReadImport(in, root.at("import"));
    if (layout.spacecraft.mesh) {
      in.Fail("spacecraft.mesh", "no body mesh beside import.mesh (the scene gives the body)",
              "\"" + *layout.spacecraft.mesh + "\"");
    }
    // The scene's thrusters take their own uncertainty (extras) over the layout's.
    layout.defaults.errors = layout.uncertainty.defaults;
    Layout scene = internal::read_scene_unchecked(
        Resolve(base_dir, mesh), scene_overrides.overriding(import_options), layout.defaults);
    layout.thrusters = std::move(scene.thrusters);
    layout.failure_groups = std::move(scene.failure_groups);
    layout.body = std::move(scene.body);
    layout.warnings = std::move(scene.warnings);
  } else {
    if (!root.contains("thrusters")) {
      in.Fail("thrusters", "a list of thrusters (or an import of a scene)", "nothing");
    }
    const json& list = root.at("thrusters");
    if (!list.is_array()) in.Fail("thrusters", "an array of thrusters", describe_json(list));
    if (list.empty()) in.Fail("thrusters", "at least one thruster", "an empty list");
    if (list.size() > static_cast<std::size_t>(kMaxThrusters)) {
      in.Fail("thrusters", "at most " + std::to_string(kMaxThrusters) + " thrusters",
              std::to_string(list.size()) + " thrusters");
    }
    for (int i = 0; i < static_cast<int>(list.size()); ++i) {
      layout.thrusters.push_back(ReadThruster(in, list[i], i, layout.defaults, layout.uncertainty));
    }
    CheckUniqueIds(in, layout.thrusters);
    if (layout.spacecraft.mesh) {
      const std::string mesh_path = Resolve(base_dir, *layout.spacecraft.mesh);
      if (!fs::exists(mesh_path)) {
        in.Fail("spacecraft.mesh", "an existing mesh file", "no file " + mesh_path);
      }
      layout.body = body_mesh_from_file(mesh_path, 1.0);
    }
  }
  std::vector<std::string> group_fields;
  if (root.contains("failure_groups")) {
    ReadFailureGroups(in, layout, root.at("failure_groups"), group_fields);
  } else {
    for (const FailureGroup& group : layout.failure_groups) group_fields.push_back(group.origin);
  }
  internal::check_failure_groups(layout, group_fields);
  if (root.contains("modes")) layout.modes = ReadModes(in, layout, root.at("modes"));
  const bool com_moves =
      layout.has_uncertainty() && (layout.uncertainty.center_of_mass_box_m.maxCoeff() > 0.0 ||
                                   !layout.uncertainty.center_of_mass_path_m.empty());
  for (int i = 0; i < layout.size(); ++i) {
    const bool own = !has_import && root.at("thrusters")[i].contains("uncertainty");
    CheckErrorsFit(in, layout.thrusters[i], "thrusters[" + std::to_string(i) + "]", own,
                   layout.uncertainty, com_moves);
  }
  return layout;
}

namespace internal {

namespace {

// A text "a, b" as the array ["a", "b"]: glTF writers (Blender's custom properties) give lists of
// names most easily as one string.
json NameList(const json& value) {
  if (!value.is_string()) return value;
  json out = json::array();
  std::stringstream cells(value.get<std::string>());
  std::string cell;
  while (std::getline(cells, cell, ',')) {
    const auto first = cell.find_first_not_of(" \t");
    const auto last = cell.find_last_not_of(" \t");
    out.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  return out;
}

bool LooksLikeThrusterKey(std::string key) {
  for (char& c : key) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* word : {"thrust", "isp", "failure", "rate", "on_time", "degraded", "uncert"}) {
    if (key.find(word) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

NodeExtras read_node_extras(const json& extras, const std::string& source,
                            const std::string& node_field, bool strict,
                            const ThrusterDefaults& defaults, Thruster& thruster,
                            std::vector<std::string>& warnings) {
  static const std::vector<std::string> kKeys = {"id",
                                                 "max_thrust_N",
                                                 "min_thrust_N",
                                                 "isp_s",
                                                 "failure_rate_per_s",
                                                 "min_on_time_s",
                                                 "failure_modes",
                                                 "degraded_fraction",
                                                 "uncertainty",
                                                 "failure_groups"};
  const Reader in(source);
  const std::string path = node_field + " extras";
  json known = json::object();
  for (const auto& [key, value] : extras.items()) {
    if (std::find(kKeys.begin(), kKeys.end(), key) != kKeys.end()) {
      known[key] = key == "failure_modes" || key == "failure_groups" ? NameList(value) : value;
      continue;
    }
    if (strict) {
      std::string names;
      for (const std::string& k : kKeys) names += (names.empty() ? "" : ", ") + k;
      in.Fail(path + "." + key, "one of the keys " + names, "unknown key \"" + key + "\"");
    }
    if (LooksLikeThrusterKey(key)) {
      warnings.push_back(path + "." + key + " is not a thruster key; ignored");
    }
  }
  NodeExtras out;
  if (known.contains("id")) {
    out.id = in.String(known.at("id"), path + ".id");
    if (out.id->empty()) in.Fail(path + ".id", "a non-empty id", "\"\"");
  }
  ThrusterValues given;
  given.max_thrust_N = OptionalThrusterValue(in, known, path, "max_thrust_N");
  given.min_thrust_N = OptionalThrusterValue(in, known, path, "min_thrust_N");
  given.isp_s = OptionalThrusterValue(in, known, path, "isp_s");
  given.failure_rate_per_s = OptionalThrusterValue(in, known, path, "failure_rate_per_s");
  given.min_on_time_s = OptionalThrusterValue(in, known, path, "min_on_time_s");
  apply_values(thruster, given, defaults, {source, path + ".", "the sidecar layout's defaults"});
  ReadFailureModes(in, known, path, thruster);
  thruster.errors = defaults.errors;
  if (known.contains("uncertainty")) {
    const json& own = known.at("uncertainty");
    in.Object(own, path + ".uncertainty",
              {"direction_error_deg", "thrust_error_fraction", "position_error_m"});
    thruster.errors = ReadErrors(in, own, path + ".uncertainty", thruster.errors);
  }
  if (known.contains("failure_groups")) {
    const std::string list_path = path + ".failure_groups";
    const json& list = known.at("failure_groups");
    if (!list.is_array()) {
      in.Fail(list_path,
              "group ids, or {\"id\", \"kind\", \"failure_rate_per_s\", \"isolates\"} objects",
              describe_json(list));
    }
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string entry_path = list_path + "[" + std::to_string(k) + "]";
      const json& entry = list[k];
      ExtrasGroup group;
      group.field = entry_path;
      if (entry.is_string()) {
        group.id = entry.get<std::string>();
        check_id(group.id, source, entry_path);
      } else if (entry.is_object()) {
        in.Object(entry, entry_path, {"id", "kind", "failure_rate_per_s", "isolates"});
        if (!entry.contains("id")) in.Fail(entry_path + ".id", "a group id", "nothing");
        group.id = in.String(entry.at("id"), entry_path + ".id");
        check_id(group.id, source, entry_path + ".id");
        if (entry.contains("kind")) {
          group.kind = in.String(entry.at("kind"), entry_path + ".kind");
          check_id(*group.kind, source, entry_path + ".kind");
        }
        group.failure_rate_per_s = OptionalRate(in, entry, entry_path);
        if (entry.contains("isolates"))
          group.isolates = in.Boolean(entry.at("isolates"), entry_path + ".isolates");
      } else {
        in.Fail(entry_path, "a group id or {\"id\": ..., \"kind\": ...}", describe_json(entry));
      }
      for (const ExtrasGroup& before : out.groups) {
        if (before.id == group.id) {
          in.Fail(entry_path, "each group once (" + before.field + " names it)",
                  "\"" + group.id + "\" again");
        }
      }
      out.groups.push_back(std::move(group));
    }
  }
  return out;
}

std::vector<FailureGroup> scene_failure_groups(
    const std::vector<std::vector<ExtrasGroup>>& memberships, const std::string& source) {
  struct Defined {
    std::string kind, rate, isolates;  // the field that gave each, empty: not yet
    std::optional<bool> isolates_value;
  };
  std::vector<FailureGroup> groups;
  std::vector<Defined> defined;
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < memberships.size(); ++i) {
    for (const ExtrasGroup& entry : memberships[i]) {
      auto [it, inserted] = index.emplace(entry.id, groups.size());
      if (inserted) {
        FailureGroup group;
        group.id = entry.id;
        group.origin = entry.field;
        groups.push_back(std::move(group));
        defined.emplace_back();
      }
      FailureGroup& group = groups[it->second];
      Defined& by = defined[it->second];
      group.thrusters.push_back(static_cast<int>(i));
      const auto disagree = [&](const std::string& key, const std::string& first,
                                const std::string& had, const std::string& now) {
        throw InputError(source, entry.field + "." + key,
                         "the group's " + key + " as " + first + " gives it (" + had + ")", now);
      };
      if (entry.kind) {
        if (by.kind.empty()) {
          group.kind = *entry.kind;
          by.kind = entry.field;
        } else if (*entry.kind != group.kind) {
          disagree("kind", by.kind, "\"" + group.kind + "\"", "\"" + *entry.kind + "\"");
        }
      }
      if (entry.failure_rate_per_s) {
        if (by.rate.empty()) {
          group.failure_rate_per_s = entry.failure_rate_per_s;
          by.rate = entry.field;
        } else if (*entry.failure_rate_per_s != *group.failure_rate_per_s) {
          disagree("failure_rate_per_s", by.rate, describe(*group.failure_rate_per_s),
                   describe(*entry.failure_rate_per_s));
        }
      }
      if (entry.isolates) {
        if (by.isolates.empty()) {
          group.isolates = *entry.isolates;
          by.isolates = entry.field;
        } else if (*entry.isolates != group.isolates) {
          disagree("isolates", by.isolates, group.isolates ? "true" : "false",
                   *entry.isolates ? "true" : "false");
        }
      }
    }
  }
  return groups;
}

void check_failure_groups(const Layout& layout, const std::vector<std::string>& fields) {
  std::vector<int> isolated_by(static_cast<std::size_t>(layout.size()), -1);
  for (std::size_t g = 0; g < layout.failure_groups.size(); ++g) {
    const FailureGroup& group = layout.failure_groups[g];
    const std::string& field = fields[g];
    const bool from_file = group.origin.empty();
    if (group.kind.empty()) {
      throw InputError(layout.source, field,
                       "the kind of group \"" + group.id +
                           "\" (pod, manifold, valve, ...): {\"id\": \"" + group.id +
                           "\", \"kind\": ...} in a member's extras.failure_groups, or an "
                           "entry of a sidecar layout's failure_groups",
                       "only its id");
    }
    if (!group.isolates) continue;
    for (int i : group.thrusters) {
      const int before = isolated_by[static_cast<std::size_t>(i)];
      if (before >= 0) {
        const std::string& id = layout.thrusters[static_cast<std::size_t>(i)].id;
        throw InputError(layout.source, from_file ? field + ".thrusters" : field,
                         "thrusters in at most one isolating group (\"" + id + "\" is in " +
                             fields[static_cast<std::size_t>(before)] + " too)",
                         "\"" + id + "\" in two isolating groups");
      }
      isolated_by[static_cast<std::size_t>(i)] = static_cast<int>(g);
    }
  }
}

}  // namespace internal

Layout layout_from_json_file(const std::string& path, const SceneOptions& scene_overrides) {
  return layout_from_json_text(read_text_file(path), path, fs::path(path).parent_path().string(),
                               scene_overrides);
}

Layout load_layout(const std::string& path, const SceneOptions& scene_options) {
  const std::string extension = lowercase_extension(path);
  if (extension == ".json") {
    // Read once: the text is told apart and loaded from the same bytes.
    const std::string text = read_text_file(path);
    if (is_basilisk_dump(text)) return import_layout_text(text, path, LayoutFormat::kBasiliskJson);
    return layout_from_json_text(text, path, fs::path(path).parent_path().string(), scene_options);
  }
  // Other tools' formats (geom/formats.h) by their extensions; anything else is a scene.
  for (const LayoutFormatInfo& format : layout_formats()) {
    if (format.imports && format.format != LayoutFormat::kThrustspace &&
        format.format != LayoutFormat::kBasiliskJson && extension == format.extensions) {
      return import_layout(path, format.format);
    }
  }
  if (!fs::exists(path))
    throw InputError(path, "", "a layout file (.json or a scene)", "no such file");
  return layout_from_scene(path, scene_options);
}

}  // namespace thrustspace::geom
