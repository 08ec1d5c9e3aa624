#pragma once

#include <span>
#include <string>
#include <vector>

#include "geom/attainable_set.h"
#include "geom/layout.h"

namespace thrustspace::geom {

// A failure event: one thruster failing in one of its modes, or a failure group's event (every
// member off). Named everywhere (--fail, JSON, reports) as "ID" or "ID:off", "ID:on",
// "ID:degraded", "group:GID"; event_name writes "ID" for off.
struct FailureEvent {
  enum class Kind { kThruster, kGroup };
  Kind kind = Kind::kThruster;
  int index = 0;                         // thruster index, or group index for kGroup
  FailureMode mode = FailureMode::kOff;  // kThruster only
  friend bool operator==(const FailureEvent&, const FailureEvent&) = default;
};

std::string event_name(const Layout& layout, const FailureEvent& event);
std::vector<std::string> event_names(const Layout& layout, std::span<const FailureEvent> events);

// The events named by a comma-separated list ("3:on,group:M2,7"); "" names none. Throws
// InputError naming `source` (the caller's name for the list) for an unknown thruster, group or
// mode, an event named twice, two modes of one thruster, or "ID:degraded" for a thruster without
// degraded_fraction (naming that field of the layout).
std::vector<FailureEvent> parse_failure_events(const Layout& layout, const std::string& text,
                                               const std::string& source);

// The events an audit enumerates: each thruster's failure modes (in the order listed, {off} when
// it lists none), then every failure group, leaving out thrusters in `inhibited` and groups whose
// members are all inhibited.
std::vector<FailureEvent> layout_failure_events(const Layout& layout,
                                                const std::vector<int>& inhibited = {});

// What a set of events leaves of each thruster. Off wins over every mode (a group event, the
// thruster's own off event or an inhibit), stuck on over degraded. Lists are increasing.
struct FailureEffect {
  std::vector<int> failed;    // no thrust
  std::vector<int> stuck_on;  // at max_thrust_N
  std::vector<int> degraded;  // bounds scaled by degraded_fraction
};
FailureEffect failure_effect(const Layout& layout, std::span<const FailureEvent> events,
                             const std::vector<int>& inhibited = {});

// The group whose valve isolates thruster i (failure_groups[g].isolates), or -1.
int isolating_group(const Layout& layout, int thruster);

// The layout with the degraded thrusters' bounds scaled by their degraded_fraction.
Layout degraded_layout(const Layout& layout, const std::vector<int>& degraded);

// The exact attainable set after the effect: `options.failed` and `options.stuck_on` are replaced
// by the effect's, the degraded thrusters' bounds are scaled.
AttainableSet effect_attainable_set(const Layout& layout, const FailureEffect& effect,
                                    AttainableSetOptions options);

// The layout without the thrusters at `indices` (failure groups keep their other members, a group
// left empty is dropped; modes keep their other inhibited thrusters, a mode left empty is kept
// with none).
Layout layout_without_thrusters(const Layout& layout, const std::vector<int>& indices);

// The layout as a mode (Layout::modes) leaves it: the inhibited thrusters removed (failure groups
// keep their other members; a group left empty is dropped), the mode's required_torque_Nm as the
// mission's when it has one, no modes, and the name marked "NAME [mode ID]". Throws InputError
// naming `source` for an unknown mode id.
Layout layout_in_mode(const Layout& layout, const std::string& mode_id, const std::string& source);

}  // namespace thrustspace::geom
