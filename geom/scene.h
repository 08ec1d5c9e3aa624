#pragma once

#include <optional>
#include <string>

#include "geom/layout.h"

namespace thrustspace::geom {

// How a scene file (glTF 2.0 .gltf/.glb, FBX, COLLADA, any assimp format with nodes) becomes a
// layout. Unset fields take the defaults below; a sidecar JSON layout's "import" object sets them,
// and command-line flags override both.
struct SceneOptions {
  std::optional<std::string> thruster_prefix;  // node-name prefix of thrusters; "thruster"
  std::optional<std::string> thrust_axis;      // local axis of thrust: +x -x +y -y +z -z; "+z"
  std::optional<double> mesh_scale;            // [m per scene unit] > 0; 1
  // [m] grid that positions are snapped to, undoing assimp's single precision; 1e-6. Directions are
  // divided by their largest |component| and snapped to the same grid (relative) before they are
  // made unit length. 0 turns snapping off.
  std::optional<double> snap_grid_m;

  // `base` with every field that is set here replacing it.
  SceneOptions overriding(const SceneOptions& base) const;
};

inline constexpr const char* kDefaultThrusterPrefix = "thruster";
inline constexpr const char* kDefaultThrustAxis = "+z";
inline constexpr double kDefaultMeshScale = 1.0;
inline constexpr double kDefaultSnapGrid_m = 1e-6;

// Reads a scene: every node whose name starts with the prefix is a thruster at the node's world
// origin pushing along the node's thrust axis in world (= body) coordinates. Node metadata (glTF
// `extras`) may carry id, max_thrust_N, min_thrust_N, isp_s, failure_rate_per_s; the rest comes
// from `defaults`. Meshes outside thruster subtrees become the body mesh.
// Throws InputError naming the file and node.
Layout layout_from_scene(const std::string& path, const SceneOptions& options,
                         const ThrusterDefaults& defaults = {});

// All meshes of a file, in world coordinates times `scale` (for `spacecraft.mesh`).
BodyMesh body_mesh_from_file(const std::string& path, double scale);

}  // namespace thrustspace::geom
