#pragma once

#include <string>
#include <vector>

#include "geom/layout.h"

namespace thrustspace::alloc::sim::internal {

// The layout indices of a scenario's failed ids, sorted, without repeats. Throws geom::InputError
// naming the layout and "failures.ids[k]" for an id the layout does not have.
std::vector<int> failed_thruster_indices(const geom::Layout& layout,
                                         const std::vector<std::string>& ids);

}  // namespace thrustspace::alloc::sim::internal
