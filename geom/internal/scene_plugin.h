#pragma once

#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "geom/layout.h"
#include "geom/scene.h"

// Scene files are read by a plugin (libthrustspace_assimp.so, geom/plugin.h): layout_from_scene and
// body_mesh_from_file load it on first use, so that commands on JSON layouts never load assimp and
// its dependencies. Its one entry point reads `path` (the layout, or with `meshes_only` its meshes
// into out.body); an exception comes back through `failure`.
extern "C" void thrustspace_read_scene(const std::string& path,
                                       const thrustspace::geom::SceneOptions& options,
                                       const thrustspace::geom::ThrusterDefaults& defaults,
                                       bool meshes_only, thrustspace::geom::Layout& out,
                                       std::exception_ptr& failure);

// The exporter (geom/mesh_file.h): `mesh` as assimp's export format `format_id` ("gltf2", "glb2",
// "ply", "stlb", "objnomtl"), one (blob name, bytes) pair per file, the main file first with an
// empty name; an exception comes back through `failure`.
extern "C" void thrustspace_export_mesh(const thrustspace::geom::BodyMesh& mesh,
                                        const char* format_id, const std::string& name,
                                        std::vector<std::pair<std::string, std::string>>& blobs,
                                        std::exception_ptr& failure);

namespace thrustspace::geom::internal {

using SceneEntry = void (*)(const std::string&, const SceneOptions&, const ThrusterDefaults&, bool,
                            Layout&, std::exception_ptr&);
inline constexpr const char* kScenePluginFile = "libthrustspace_assimp.so";
inline constexpr const char* kScenePluginEntry = "thrustspace_read_scene";
using ExportEntry = void (*)(const BodyMesh&, const char*, const std::string&,
                             std::vector<std::pair<std::string, std::string>>&,
                             std::exception_ptr&);
inline constexpr const char* kExportPluginEntry = "thrustspace_export_mesh";

// A scene's layout before its failure groups are checked: a sidecar layout may still give the
// kinds of groups its nodes' extras name (geom/layout_json.cpp). layout_from_scene checks them.
Layout read_scene_unchecked(const std::string& path, const SceneOptions& options,
                            const ThrusterDefaults& defaults);

}  // namespace thrustspace::geom::internal
