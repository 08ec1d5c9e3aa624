#pragma once

#include <optional>
#include <string>
#include <vector>

#include "geom/layout.h"

namespace CLI {
class App;
}

namespace thrustspace::cli {

// --export FILE (ams, render): the exact set drawn or computed as a mesh file for other tools
// (geom/mesh_file.h: .gltf + .bin, .glb, .ply, .stl, .obj).
void AddExportOption(CLI::App* command, std::optional<std::string>& path);

// The mesh's name in the file: "attainable torque set" or "pure force set", with " after failing
// {ids}" when thrusters failed (ams and render name the same set alike).
std::string ExportName(const std::string& set, const geom::Layout& layout,
                       const std::vector<int>& failed);

// Checks the extension before anything is computed (geom::InputError naming --export).
void CheckExportPath(const std::optional<std::string>& path);

// Writes `mesh` to `path` (and glTF's buffer beside it), each file atomically; returns the paths
// written.
std::vector<std::string> WriteMeshFiles(const geom::BodyMesh& mesh, const std::string& path,
                                        const std::string& name);

}  // namespace thrustspace::cli
