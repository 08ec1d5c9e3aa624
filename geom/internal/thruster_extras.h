#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "geom/layout.h"

// A scene's thruster node carries its values in node metadata (glTF `extras`), read by the scene
// plugin into JSON and interpreted here, with the layout file's own readers, so that a key means
// the same in a scene as in a layout file (layouts/README.md, "glTF extras").
namespace thrustspace::geom::internal {

// A node's membership of a failure group: `failure_groups` entries are a group id, or an object
// {"id", "kind", "failure_rate_per_s", "isolates"} that also defines the group.
struct ExtrasGroup {
  std::string id;
  std::optional<std::string> kind;
  std::optional<double> failure_rate_per_s;
  std::optional<bool> isolates;
  std::string field;  // node "thruster_3" extras.failure_groups[0]
};

struct NodeExtras {
  std::optional<std::string> id;
  std::vector<ExtrasGroup> groups;
};

// Reads the extras of a thruster node (`node_field`: node "thruster_3") onto `thruster`: the
// values over `defaults`, min_on_time_s, failure_modes, degraded_fraction and uncertainty (over
// `defaults.errors`). Unknown keys are an error when `strict` (glTF), else a warning when they
// look like a misspelt thruster key (other formats add bookkeeping keys). Throws InputError.
NodeExtras read_node_extras(const nlohmann::json& extras, const std::string& source,
                            const std::string& node_field, bool strict,
                            const ThrusterDefaults& defaults, Thruster& thruster,
                            std::vector<std::string>& warnings);

// The failure groups that the nodes' extras name (`memberships[i]` for thruster i), in the order
// they are first named, members increasing; a group's kind, rate and isolation from its object
// entries, which must agree. A group may still lack a kind (a sidecar layout can give it).
std::vector<FailureGroup> scene_failure_groups(
    const std::vector<std::vector<ExtrasGroup>>& memberships, const std::string& source);

// Checks a layout's failure groups once all are known: each has a kind, and a thruster is in at
// most one isolating group. `fields[g]` names group g in messages (failure_groups[g]).
void check_failure_groups(const Layout& layout, const std::vector<std::string>& fields);

}  // namespace thrustspace::geom::internal
