#pragma once

#include <CLI/CLI.hpp>

namespace thrustspace::cli {

// `thrustspace alloc LAYOUT --allocator A --torque X,Y,Z [--fail IDS] [--json]`.
void AddAllocCommand(CLI::App& app);

// `thrustspace compare LAYOUT [--fail IDS] [--max-failures K] [--samples N] [--json]`.
void AddCompareCommand(CLI::App& app);

}  // namespace thrustspace::cli
