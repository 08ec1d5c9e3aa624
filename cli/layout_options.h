#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "geom/layout.h"
#include "geom/scene.h"

namespace thrustspace::cli {

// The scene flags every layout-reading command shares (one help text each).
void AddSceneOptions(CLI::App& command, geom::SceneOptions& scene);
// Loads a layout or scene; prints its load warnings to stderr; with a mode id, the layout as that
// mode leaves it (geom::layout_in_mode). Throws geom::InputError.
geom::Layout LoadLayout(const std::string& path, const geom::SceneOptions& scene,
                        const std::string& mode = "");
// --mode ID: the layout's inhibit mode (layout key modes[]) to analyse.
void AddModeOption(CLI::App& command, std::string& mode);

// The LAYOUT positional and the scene flags.
struct LayoutOptions {
  std::string path;
  geom::SceneOptions scene;
  std::string mode;  // --mode

  void AddTo(CLI::App& command);
  // Loads the layout; prints its load warnings to stderr. Throws geom::InputError.
  geom::Layout Load() const;
};

// Files named on the command line, each folder replaced by its layout files (.json, .gltf, .glb,
// .fbx, .dae), sorted; InputError for a folder without any.
std::vector<std::string> ExpandLayoutPaths(const std::vector<std::string>& paths);

}  // namespace thrustspace::cli
