#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "alloc/compare.h"

namespace thrustspace::cli {

// The comparison's rows as the JSON of `compare --json` and report.json (the comparison itself is
// alloc::compare_allocators, alloc/compare.h): exact rows carry attainable_volume, volume_ratio
// and inscribed_radius; brackets carry null there and their proven *_lower / *_upper bounds.
nlohmann::json AllocatorRowsJson(const std::vector<alloc::AllocatorComparisonRow>& rows);

// One reach's values into `entry`: exact, `volume_key`, volume_ratio and inscribed_radius; a
// bracket, null there and volume_lower/_upper, volume_ratio_lower/_upper,
// inscribed_radius_lower/_upper and samples. `ratio` false: volume_ratio null (no set volume).
void AddReachJson(nlohmann::json& entry, const alloc::AllocatorReach& r, const char* volume_key,
                  bool ratio = true);

}  // namespace thrustspace::cli
