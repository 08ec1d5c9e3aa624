#include "cli/present/allocators.h"

namespace thrustspace::cli {

void AddReachJson(nlohmann::json& entry, const alloc::AllocatorReach& r, const char* volume_key,
                  bool ratio) {
  using nlohmann::json;
  if (r.exact()) {
    entry[volume_key] = r.volume;
    entry["volume_ratio"] = ratio ? json(r.volume_ratio) : json(nullptr);
    entry["inscribed_radius"] = r.inscribed_radius;
    return;
  }
  // A bracket: no point value, the proven bounds.
  entry[volume_key] = nullptr;
  entry["volume_ratio"] = nullptr;
  entry["inscribed_radius"] = nullptr;
  entry["volume_lower"] = r.volume;
  entry["volume_upper"] = r.volume_upper;
  entry["volume_ratio_lower"] = r.volume_ratio;
  entry["volume_ratio_upper"] = r.volume_ratio_upper;
  entry["inscribed_radius_lower"] = r.inscribed_radius;
  entry["inscribed_radius_upper"] = r.inscribed_radius_upper;
  entry["samples"] = r.samples;
}

nlohmann::json AllocatorRowsJson(const std::vector<alloc::AllocatorComparisonRow>& rows) {
  using nlohmann::json;
  json out = json::array();
  for (const alloc::AllocatorComparisonRow& row : rows) {
    if (!row.reach) {
      out.push_back({{"name", row.name}, {"skipped", row.skipped}});
      continue;
    }
    const alloc::AllocatorReach& r = *row.reach;
    json entry = {{"name", row.name}, {"method", r.method}};
    AddReachJson(entry, r, "attainable_volume");
    if (r.pieces > 0) entry["pieces"] = r.pieces;
    if (r.covering_radius >= 0.0) {
      entry["covering_radius_lower"] = r.covering_radius;
      entry["covering_radius_upper"] = r.covering_radius_upper;
      if (r.covering_exact) entry["covering_radius"] = r.covering_radius;
      entry["samples"] = r.samples;
    }
    if (!row.skipped.empty()) entry["note"] = row.skipped;
    out.push_back(entry);
  }
  return out;
}

}  // namespace thrustspace::cli
