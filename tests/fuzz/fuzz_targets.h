#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace thrustspace::fuzz {

// The fuzzed entry points, shared by the libFuzzer executables and the regression test that
// replays every saved input. Each returns normally when the input is accepted (and the layout then
// survives the exact geometry) or rejected with geom::InputError; anything else - another
// exception, a non-finite matrix, a sanitizer report - is a bug.

// Bytes as a thrustspace-layout/1 JSON text.
void layout_json_input(const uint8_t* data, std::size_t size);

// Bytes as a glTF scene: binary (.glb) when they start with "glTF", text (.gltf) otherwise; written
// to a file in `scratch_dir` for assimp.
void scene_input(const uint8_t* data, std::size_t size, const std::string& scratch_dir);

}  // namespace thrustspace::fuzz
