#pragma once

#include <CLI/CLI.hpp>

namespace thrustspace::cli {

// `thrustspace render LAYOUT --out F.png [--fail IDS] [--allocator A] [--sphere R] [--space S]
// [--view V] [--size WxH]` and `thrustspace render-layout LAYOUT --out F.png [--view V] [--size
// WxH]`.
void AddRenderCommands(CLI::App& app);

}  // namespace thrustspace::cli
