#include "geom/scene.h"

#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "geom/input_error.h"
#include "geom/internal/gltf_guard.h"
#include "geom/internal/scene_plugin.h"
#include "geom/internal/thruster_extras.h"
#include "geom/plugin.h"

namespace thrustspace::geom {

namespace fs = std::filesystem;

SceneOptions SceneOptions::overriding(const SceneOptions& base) const {
  SceneOptions out = base;
  if (thruster_prefix) out.thruster_prefix = thruster_prefix;
  if (thrust_axis) out.thrust_axis = thrust_axis;
  if (mesh_scale) out.mesh_scale = mesh_scale;
  if (snap_grid_m) out.snap_grid_m = snap_grid_m;
  return out;
}

namespace {

// assimp reads whole files and seeks in them: a scene must be a regular file of bounded size
// (never /dev/zero, a FIFO or a folder, which would read without end or fail obscurely).
void CheckSceneFile(const std::string& path) {
  std::error_code error;
  if (!fs::exists(path, error)) throw InputError(path, "", "a scene file", "no such file");
  if (fs::is_directory(path, error)) throw InputError(path, "", "a scene file", "a folder");
  if (!fs::is_regular_file(path, error)) {
    throw InputError(path, "", "a regular scene file", "a device, FIFO or socket");
  }
  const auto size = fs::file_size(path, error);
  if (!error && static_cast<double>(size) > internal::kMaxGltfBytes) {
    throw InputError(path, "", "a scene file of at most 1e9 bytes",
                     std::to_string(size) + " bytes");
  }
}

}  // namespace

namespace {

// The assimp reader, loaded on the first scene (geom/internal/scene_plugin.h).
internal::SceneEntry SceneReaderEntry() {
  static const auto entry = [] {
    std::string error;
    void* address = plugin_entry(internal::kScenePluginFile, internal::kScenePluginEntry,
                                 reinterpret_cast<const void*>(&body_mesh_from_file), error);
    return std::make_pair(reinterpret_cast<internal::SceneEntry>(address), error);
  }();
  if (entry.first == nullptr) throw std::runtime_error("scene files: " + entry.second);
  return entry.first;
}

Layout ReadScene(const std::string& path, const SceneOptions& options,
                 const ThrusterDefaults& defaults, bool meshes_only) {
  CheckSceneFile(path);
  Layout out;
  std::exception_ptr failure;
  SceneReaderEntry()(path, options, defaults, meshes_only, out, failure);
  if (failure) std::rethrow_exception(failure);
  return out;
}

}  // namespace

namespace internal {

Layout read_scene_unchecked(const std::string& path, const SceneOptions& options,
                            const ThrusterDefaults& defaults) {
  return ReadScene(path, options, defaults, false);
}

}  // namespace internal

Layout layout_from_scene(const std::string& path, const SceneOptions& options,
                         const ThrusterDefaults& defaults) {
  Layout layout = ReadScene(path, options, defaults, false);
  std::vector<std::string> fields;
  for (const FailureGroup& group : layout.failure_groups) fields.push_back(group.origin);
  internal::check_failure_groups(layout, fields);
  return layout;
}

BodyMesh body_mesh_from_file(const std::string& path, double scale) {
  SceneOptions options;
  options.mesh_scale = scale;
  return ReadScene(path, options, {}, true).body;
}

}  // namespace thrustspace::geom
