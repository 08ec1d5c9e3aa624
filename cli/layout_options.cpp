#include "cli/layout_options.h"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "cli/field_flags.h"
#include "geom/failure_events.h"
#include "geom/input_error.h"
#include "geom/json_reader.h"
#include "geom/layout_json.h"

namespace thrustspace::cli {

void AddSceneOptions(CLI::App& command, geom::SceneOptions& scene) {
  command.add_option("--thruster-prefix", scene.thruster_prefix,
                     "scene files: node-name prefix of thruster nodes (default \"thruster\")");
  command
      .add_option("--thrust-axis", scene.thrust_axis,
                  "scene files: local axis a thruster node pushes along (default +z)")
      ->check(CLI::IsMember({"+x", "-x", "+y", "-y", "+z", "-z"}));
  command.add_option("--mesh-scale", scene.mesh_scale,
                     "scene files: metres per scene unit (default 1)");
  command.add_option("--snap-grid", scene.snap_grid_m,
                     "scene files: grid [m] that positions (and, relatively, directions) are "
                     "snapped to, undoing single-precision noise (default 1e-6; 0 = off)");
}

geom::Layout LoadLayout(const std::string& path, const geom::SceneOptions& scene,
                        const std::string& mode) {
  geom::Layout layout = geom::load_layout(path, scene);
  for (const std::string& warning : layout.warnings) {
    std::cerr << "warning: " << path << ": " << AsCommandLineText(warning) << "\n";
  }
  if (!mode.empty()) return geom::layout_in_mode(layout, mode, "--mode");
  return layout;
}

void AddModeOption(CLI::App& command, std::string& mode) {
  command.add_option("--mode", mode,
                     "an inhibit mode of the layout (modes[].id): its inhibited thrusters "
                     "removed, its required_torque_Nm the mission's");
}

void LayoutOptions::AddTo(CLI::App& command) {
  command.add_option("LAYOUT", path, "layout: a thrustspace-layout/1 JSON file or a scene file")
      ->required();
  AddSceneOptions(command, scene);
  AddModeOption(command, mode);
}

// Files named on the command line, with each directory replaced by its layout files, sorted.
std::vector<std::string> ExpandLayoutPaths(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const std::string& path : paths) {
    if (!std::filesystem::is_directory(path)) {
      out.push_back(path);
      continue;
    }
    std::vector<std::string> inside;
    for (const auto& entry : std::filesystem::directory_iterator(path)) {
      const std::string ext = geom::lowercase_extension(entry.path().string());
      if (entry.is_regular_file() &&
          (ext == ".json" || ext == ".gltf" || ext == ".glb" || ext == ".fbx" || ext == ".dae")) {
        inside.push_back(entry.path().string());
      }
    }
    if (inside.empty()) {
      throw geom::InputError(path, "", "a folder with layout files (.json, .gltf, .glb, ...)",
                             "none");
    }
    std::sort(inside.begin(), inside.end());
    out.insert(out.end(), inside.begin(), inside.end());
  }
  return out;
}

geom::Layout LayoutOptions::Load() const { return LoadLayout(path, scene, mode); }

}  // namespace thrustspace::cli
