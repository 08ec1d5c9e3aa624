#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "alloc/compare.h"
#include "geom/attainable_set.h"
#include "geom/layout.h"

namespace thrustspace::cli {

// `thrustspace alloc LAYOUT --allocator A --torque X,Y,Z [--fail IDS] [--json]`.
void AddAllocCommand(CLI::App& app);

// `thrustspace compare LAYOUT [--fail IDS] [--max-failures K] [--samples N] [--json]`.
void AddCompareCommand(CLI::App& app);

}  // namespace thrustspace::cli
