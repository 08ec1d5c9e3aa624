#include "geom/failure_events.h"

#include <algorithm>

#include "geom/input_error.h"

namespace thrustspace::geom {
namespace {

std::string Trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(' ');
  const auto last = text.find_last_not_of(' ');
  return first == std::string::npos ? "" : text.substr(first, last - first + 1);
}

std::string KnownIds(const Layout& layout) {
  std::string known;
  for (const Thruster& t : layout.thrusters) known += (known.empty() ? "" : " ") + t.id;
  return known;
}

std::string KnownGroups(const Layout& layout) {
  std::string known;
  for (const FailureGroup& g : layout.failure_groups) known += (known.empty() ? "" : " ") + g.id;
  return known.empty() ? "none in this layout" : known;
}

}  // namespace

std::string event_name(const Layout& layout, const FailureEvent& event) {
  if (event.kind == FailureEvent::Kind::kGroup) {
    return "group:" + layout.failure_groups.at(event.index).id;
  }
  const std::string& id = layout.thrusters.at(event.index).id;
  return event.mode == FailureMode::kOff ? id : id + ":" + failure_mode_name(event.mode);
}

std::vector<std::string> event_names(const Layout& layout, std::span<const FailureEvent> events) {
  std::vector<std::string> out;
  out.reserve(events.size());
  for (const FailureEvent& e : events) out.push_back(event_name(layout, e));
  return out;
}

std::vector<FailureEvent> parse_failure_events(const Layout& layout, const std::string& text,
                                               const std::string& source) {
  std::vector<FailureEvent> out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t comma = text.find(',', start);
    if (comma == std::string::npos) comma = text.size();
    const std::string name = Trimmed(text.substr(start, comma - start));
    start = comma + 1;
    FailureEvent event;
    const std::size_t colon = name.find(':');
    const std::string head = name.substr(0, colon);
    const std::string tail = colon == std::string::npos ? "" : name.substr(colon + 1);
    if (colon != std::string::npos && head == "group") {
      event.kind = FailureEvent::Kind::kGroup;
      event.index = layout.group_index(tail);
      if (event.index < 0) {
        throw InputError(source, "",
                         "a failure group of " + layout.name + " (" + KnownGroups(layout) + ")",
                         "\"" + name + "\"");
      }
    } else {
      event.index = layout.index_of(head);
      if (event.index < 0) {
        throw InputError(source, "",
                         "thruster ids of " + layout.name + " (" + KnownIds(layout) +
                             "), each optionally with :off, :on or :degraded, or group:ID",
                         "\"" + name + "\"");
      }
      if (colon == std::string::npos || tail == "off") {
        event.mode = FailureMode::kOff;
      } else if (tail == "on") {
        event.mode = FailureMode::kOn;
      } else if (tail == "degraded") {
        event.mode = FailureMode::kDegraded;
        if (!layout.thrusters[event.index].degraded_fraction) {
          throw InputError(layout.source,
                           "thrusters[" + std::to_string(event.index) + "].degraded_fraction",
                           "the degraded thrust fraction of thruster \"" + head + "\" (for " +
                               source + " " + name + ")",
                           "nothing");
        }
      } else {
        throw InputError(source, "", "a failure mode off, on or degraded after \"" + head + ":\"",
                         "\"" + name + "\"");
      }
    }
    for (const FailureEvent& before : out) {
      if (before == event)
        throw InputError(source, "", "each event once", "\"" + name + "\" twice");
      if (before.kind == FailureEvent::Kind::kThruster && event.kind == before.kind &&
          before.index == event.index) {
        throw InputError(source, "", "one failure mode per thruster",
                         "\"" + event_name(layout, before) + "\" and \"" + name + "\"");
      }
    }
    out.push_back(event);
  }
  return out;
}

std::vector<FailureEvent> layout_failure_events(const Layout& layout,
                                                const std::vector<int>& inhibited) {
  std::vector<bool> off(layout.size(), false);
  for (int i : inhibited) off.at(i) = true;
  std::vector<FailureEvent> out;
  for (int i = 0; i < layout.size(); ++i) {
    if (off[i]) continue;
    for (const ThrusterFailureMode& m : layout.failure_modes_of(i)) {
      out.push_back({FailureEvent::Kind::kThruster, i, m.mode});
    }
  }
  for (int g = 0; g < static_cast<int>(layout.failure_groups.size()); ++g) {
    const std::vector<int>& members = layout.failure_groups[g].thrusters;
    if (std::all_of(members.begin(), members.end(), [&](int i) { return off[i]; })) continue;
    out.push_back({FailureEvent::Kind::kGroup, g, FailureMode::kOff});
  }
  return out;
}

FailureEffect failure_effect(const Layout& layout, std::span<const FailureEvent> events,
                             const std::vector<int>& inhibited) {
  // 0 nominal, 1 degraded, 2 stuck on, 3 off: a thruster takes the strongest it is given.
  std::vector<int> state(layout.size(), 0);
  const auto raise = [&](int i, int s) { state.at(i) = std::max(state.at(i), s); };
  for (int i : inhibited) raise(i, 3);
  for (const FailureEvent& e : events) {
    if (e.kind == FailureEvent::Kind::kGroup) {
      for (int i : layout.failure_groups.at(e.index).thrusters) raise(i, 3);
    } else {
      raise(e.index, e.mode == FailureMode::kOff ? 3 : e.mode == FailureMode::kOn ? 2 : 1);
    }
  }
  FailureEffect effect;
  for (int i = 0; i < layout.size(); ++i) {
    if (state[i] == 3) effect.failed.push_back(i);
    if (state[i] == 2) effect.stuck_on.push_back(i);
    if (state[i] == 1) effect.degraded.push_back(i);
  }
  return effect;
}

int isolating_group(const Layout& layout, int thruster) {
  for (int g = 0; g < static_cast<int>(layout.failure_groups.size()); ++g) {
    const FailureGroup& group = layout.failure_groups[g];
    if (group.isolates &&
        std::binary_search(group.thrusters.begin(), group.thrusters.end(), thruster)) {
      return g;
    }
  }
  return -1;
}

Layout degraded_layout(const Layout& layout, const std::vector<int>& degraded) {
  Layout out = layout;
  for (int i : degraded) {
    Thruster& t = out.thrusters.at(i);
    if (!t.degraded_fraction) {
      throw InputError(layout.source, "thrusters[" + std::to_string(i) + "].degraded_fraction",
                       "the degraded thrust fraction of a degraded thruster", "nothing");
    }
    t.max_thrust_N *= *t.degraded_fraction;
    t.min_thrust_N *= *t.degraded_fraction;
  }
  return out;
}

AttainableSet effect_attainable_set(const Layout& layout, const FailureEffect& effect,
                                    AttainableSetOptions options) {
  options.failed = effect.failed;
  options.stuck_on = effect.stuck_on;
  if (effect.degraded.empty()) return attainable_set(layout, options);
  return attainable_set(degraded_layout(layout, effect.degraded), options);
}

Layout layout_without_thrusters(const Layout& layout, const std::vector<int>& indices) {
  if (indices.empty()) return layout;
  std::vector<bool> gone(layout.size(), false);
  for (int i : indices) gone.at(i) = true;
  Layout out = layout;
  out.thrusters.clear();
  std::vector<int> renumber(layout.size(), -1);
  for (int i = 0; i < layout.size(); ++i) {
    if (gone[i]) continue;
    renumber[i] = static_cast<int>(out.thrusters.size());
    out.thrusters.push_back(layout.thrusters[i]);
  }
  const auto remap = [&](const std::vector<int>& list) {
    std::vector<int> kept;
    for (int i : list) {
      if (renumber[i] >= 0) kept.push_back(renumber[i]);
    }
    return kept;
  };
  out.failure_groups.clear();
  for (const FailureGroup& g : layout.failure_groups) {
    FailureGroup kept = g;
    kept.thrusters = remap(g.thrusters);
    if (!kept.thrusters.empty()) out.failure_groups.push_back(std::move(kept));
  }
  for (InhibitMode& mode : out.modes) mode.inhibited = remap(mode.inhibited);
  return out;
}

Layout layout_in_mode(const Layout& layout, const std::string& mode_id, const std::string& source) {
  const int m = layout.mode_index(mode_id);
  if (m < 0) {
    std::string known;
    for (const InhibitMode& mode : layout.modes) known += (known.empty() ? "" : " ") + mode.id;
    throw InputError(source, "",
                     "a mode of " + layout.name + " (" +
                         (known.empty() ? std::string("it has none: layout key modes[]") : known) +
                         ")",
                     "\"" + mode_id + "\"");
  }
  const InhibitMode& mode = layout.modes[m];
  if (static_cast<int>(mode.inhibited.size()) == layout.size()) {
    throw InputError(layout.source, "modes[" + std::to_string(m) + "].inhibited",
                     "a mode that leaves some thruster", "every thruster inhibited");
  }
  Layout out = layout_without_thrusters(layout, mode.inhibited);
  out.modes.clear();
  if (mode.required_torque_Nm) out.mission.required_torque_Nm = mode.required_torque_Nm;
  out.name = layout.name + " [mode " + mode.id + "]";
  return out;
}

}  // namespace thrustspace::geom
