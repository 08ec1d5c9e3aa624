#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "alloc/attainable.h"
#include "geom/attainable_set.h"
#include "geom/layout.h"

namespace thrustspace::cli {

// `thrustspace alloc LAYOUT --allocator A --torque X,Y,Z [--fail IDS] [--json]`.
void AddAllocCommand(CLI::App& app);

// `thrustspace compare LAYOUT [--fail IDS] [--max-failures K] [--samples N] [--json]`.
void AddCompareCommand(CLI::App& app);

// One allocator's reach, or why it does not apply.
struct AllocatorRow {
  std::string name;
  std::optional<alloc::AllocatorReach> reach;
  std::string skipped;
};

// Every allocator's reach on the layout minus `failed` (`samples` directions where sampled); the
// AMS (without vertices) into ams_out when given.
std::vector<AllocatorRow> AllocatorReaches(const geom::Layout& layout, geom::Space space,
                                           const std::vector<int>& failed, int samples,
                                           geom::AttainableSet* ams_out);
nlohmann::json AllocatorRowsJson(const std::vector<AllocatorRow>& rows);

}  // namespace thrustspace::cli
