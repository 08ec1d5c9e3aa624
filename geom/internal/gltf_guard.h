#pragma once

#include <string>

namespace thrustspace::geom::internal {

// Checks a glTF 2.0 file (binary by its "glTF" magic, else text when the extension is .gltf)
// before assimp reads it, so that a corrupt or hostile file is a clear InputError rather than a
// multi-gigabyte allocation inside assimp: the binary container's header and chunk lengths must
// match the file, the JSON must parse, every buffer's byteLength must fit the bytes behind it
// (BIN chunk, data URI or external file, all at most kMaxGltfBytes), and accessor counts must fit
// their buffer views. Other formats pass through untouched.
inline constexpr double kMaxGltfBytes = 1e9;
void check_gltf_resources(const std::string& path);

}  // namespace thrustspace::geom::internal
