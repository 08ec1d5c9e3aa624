#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "alloc/compare.h"

namespace thrustspace::cli {

// The comparison's rows as the JSON of `compare --json` and report.json (the comparison itself is
// alloc::compare_allocators, alloc/compare.h): exact rows carry attainable_volume, volume_ratio
// and inscribed_radius; brackets carry null there and their proven *_lower / *_upper bounds.
nlohmann::json AllocatorRowsJson(const std::vector<alloc::AllocatorComparisonRow>& rows);

}  // namespace thrustspace::cli
