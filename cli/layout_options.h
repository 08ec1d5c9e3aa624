#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "geom/layout.h"
#include "geom/scene.h"

namespace thrustspace::cli {

// The LAYOUT positional and the scene flags every layout-reading command shares.
struct LayoutOptions {
  std::string path;
  geom::SceneOptions scene;

  void AddTo(CLI::App& command);
  // Loads the layout; prints its load warnings to stderr. Throws geom::InputError.
  geom::Layout Load() const;
};

}  // namespace thrustspace::cli
