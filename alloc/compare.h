#pragma once

#include <optional>
#include <string>
#include <vector>

#include "alloc/attainable.h"
#include "geom/attainable_set.h"
#include "geom/effectiveness.h"
#include "geom/layout.h"

namespace thrustspace::alloc {

// One allocator's reach in a comparison, or why it does not apply (in the allocator's own words:
// "expected ..., found ...").
struct AllocatorComparisonRow {
  std::string name;
  std::optional<AllocatorReach> reach;
  std::string skipped;  // why there is no reach, or (with one) what of it was not computed
};

// The most commands per enum call a comparison searches for the covering radius.
inline constexpr double kCoveringMaxCombinations = 20000;

struct AllocatorComparison {
  geom::AttainableSet ams;  // the layout's attainable set minus `failed` (no vertex list)
  std::vector<AllocatorComparisonRow> rows;  // one per allocator_names(), in that order
};

// Every allocator's reach on the layout minus `failed` (`samples` directions where sampled),
// against the exact attainable set. Sampling calls an allocator ~40 times per direction, so the
// enumeration allocator's search is kept to 5,000 combinations here; where it (or any allocator)
// cannot take the problem, its row says why instead of failing the comparison.
// With `sphere_radius` (3-D), enum's row also gets its covering radius of that sphere.
AllocatorComparison compare_allocators(const geom::Layout& layout, geom::Space space,
                                       const std::vector<int>& failed, int samples,
                                       std::optional<double> sphere_radius = std::nullopt);

}  // namespace thrustspace::alloc
