#pragma once

#include <cstddef>
#include <string>

namespace thrustspace::geom::internal {

// Checks a glTF 2.0 file (binary by its "glTF" magic, else text when the extension is .gltf)
// before assimp reads it, so that a corrupt or hostile file is a clear InputError rather than a
// multi-gigabyte allocation inside assimp: the binary container's header and chunk lengths must
// match the file, the JSON must parse, every buffer's byteLength must fit the bytes behind it
// (BIN chunk, data URI or external file, all at most kMaxGltfBytes), and accessor counts must fit
// their buffer views. Other formats pass through untouched.
// Also: the JSON nested at most kMaxJsonDepth deep, the nodes a tree at most kMaxSceneDepth deep
// with at most kMaxSceneNodes nodes, and every external buffer or image inside the scene's folder.
inline constexpr double kMaxGltfBytes = 1e9;
inline constexpr int kMaxSceneDepth = 256;
inline constexpr std::size_t kMaxSceneNodes = 100000;
void check_gltf_resources(const std::string& path);

// COLLADA (.dae): the <node> hierarchy at most kMaxSceneDepth deep, checked on the text before
// assimp's recursive reader sees it. Other formats pass through.
void check_scene_structure(const std::string& path);

}  // namespace thrustspace::geom::internal
