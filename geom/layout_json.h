#pragma once

#include <string>

#include "geom/layout.h"
#include "geom/scene.h"

namespace thrustspace::geom {

inline constexpr const char* kLayoutFormat = "thrustspace-layout/1";

// Reads a `thrustspace-layout/1` JSON file (see DESIGN.md "Layout file"). Validation is total:
// unknown or duplicate keys, wrong types, missing values, non-finite numbers, zero directions,
// duplicate ids, min >= max and mixed forms in one thruster all throw InputError naming the file
// and the JSON path (e.g. `thrusters[3].max_thrust_N`). Relative paths (spacecraft.mesh,
// import.mesh) are taken from the file's folder. `scene_overrides` (command-line flags) override
// the values of an "import" object.
Layout layout_from_json_file(const std::string& path, const SceneOptions& scene_overrides = {});

// The same from text: `source` names it in messages, `base_dir` resolves relative paths.
Layout layout_from_json_text(const std::string& text, const std::string& source,
                             const std::string& base_dir, const SceneOptions& scene_overrides = {});

// A JSON layout (by extension .json; a Basilisk THRArrayConfigMsgPayload dump is recognised by its
// keys), another tool's format by its extension (.sdf, .urdf, .params, .lua, .py, .42:
// geom/formats.h) or a scene file (anything else assimp reads).
Layout load_layout(const std::string& path, const SceneOptions& scene_options = {});

}  // namespace thrustspace::geom
