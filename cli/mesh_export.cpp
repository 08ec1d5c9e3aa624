#include "cli/mesh_export.h"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>

#include "cli/atomic_file.h"
#include "cli/json_util.h"
#include "geom/mesh_file.h"

namespace thrustspace::cli {

void AddExportOption(CLI::App* command, std::optional<std::string>& path) {
  command->add_option("--export", path,
                      "also write the exact set as a mesh file: .gltf (+ .bin), .glb, .ply, .stl "
                      "or .obj (single-precision coordinates), for Blender, ParaView or CAD");
}

std::string ExportName(const std::string& set, const geom::Layout& layout,
                       const std::vector<int>& failed) {
  return set + (failed.empty() ? "" : " after failing " + IdList(layout, failed));
}

void CheckExportPath(const std::optional<std::string>& path) {
  if (path) geom::mesh_file_format(*path, "--export", "");
}

std::vector<std::string> WriteMeshFiles(const geom::BodyMesh& mesh, const std::string& path,
                                        const std::string& name) {
  const std::vector<geom::MeshFileBytes> files =
      geom::mesh_file_bytes(mesh, path, name, "--export", "");
  std::vector<std::unique_ptr<AtomicFile>> outputs;
  std::vector<std::string> written;
  for (const geom::MeshFileBytes& file : files) {
    const std::string target =
        file.suffix.empty() ? path
                            : (std::filesystem::path(path).replace_extension(file.suffix)).string();
    outputs.push_back(std::make_unique<AtomicFile>(target));
    outputs.back()->stream().write(file.bytes.data(),
                                   static_cast<std::streamsize>(file.bytes.size()));
    written.push_back(target);
  }
  // The buffer first, so that a .gltf is never in place without its .bin.
  for (auto it = outputs.rbegin(); it != outputs.rend(); ++it) (*it)->Commit();
  return written;
}

}  // namespace thrustspace::cli
