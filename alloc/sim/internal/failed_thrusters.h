#pragma once

#include <string>
#include <vector>

#include "geom/layout.h"

namespace thrustspace::alloc::sim::internal {

// The layout indices of a scenario's failed ids, sorted, without repeats. Throws geom::InputError
// naming the layout and "`field`[k]" (default "failures.ids[k]") for an id the layout does not
// have.
std::vector<int> failed_thruster_indices(const geom::Layout& layout,
                                         const std::vector<std::string>& ids,
                                         const std::string& field = "failures.ids");

// A scenario's failures, as layout indices: off (`failures.ids`), stuck on at max_thrust_N
// (`failures.stuck_on_ids`), degraded to their degraded_fraction (`failures.degraded_ids`). A
// thruster in two lists, or a degraded one without a degraded_fraction, is an error naming the
// field.
struct ScenarioFailures {
  std::vector<int> off;
  std::vector<int> stuck_on;
  std::vector<int> degraded;
  bool empty() const { return off.empty() && stuck_on.empty() && degraded.empty(); }
  // off and stuck on: the thrusters the controller cannot command.
  std::vector<int> uncommanded() const;
};
ScenarioFailures scenario_failures(const geom::Layout& layout,
                                   const std::vector<std::string>& off_ids,
                                   const std::vector<std::string>& stuck_on_ids,
                                   const std::vector<std::string>& degraded_ids);

}  // namespace thrustspace::alloc::sim::internal
