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

// Bytes as a scenario file, both kinds: `simulate`'s (thrustspace-scenario) and `simulate-6dof`'s;
// an accepted scenario must pass its own validation (check_scenario, check_six_dof_scenario) or be
// refused by it with geom::InputError.
void scenario_input(const uint8_t* data, std::size_t size);

// Bytes as a `--fail` expression ("1,8") against paper 1's configuration 3 ids and a layout whose
// ids use every allowed character; accepted indices must be valid, distinct and named by the text.
void fail_expression_input(const uint8_t* data, std::size_t size);

// Bytes as a file in every other tool's format (geom/formats.h: SDF, URDF, PX4, ArduPilot,
// Basilisk, 42); an accepted layout is exercised, then written in every format that can express it
// and read back (the same number of thrusters).
void formats_input(const uint8_t* data, std::size_t size);

}  // namespace thrustspace::fuzz
