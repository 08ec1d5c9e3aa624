#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geom/effectiveness.h"
#include "geom/failure_events.h"
#include "geom/layout.h"

namespace thrustspace::geom {

// An audit over failure events (geom/failure_events.h): every combination of at most K events.
// Thrusters are no longer limited to 64 (no subset masks); the work is combinations x hyperplanes.
inline constexpr int kMaxEventAuditThrusters = 192;
inline constexpr int kMaxEventAuditEvents = 4096;

struct EventRecord;

struct EventAuditOptions {
  Space space = Space::kTorque;         // torque or force (3-D)
  int max_events = 1;                   // K: combinations of at most K events
  std::optional<double> sphere_radius;  // [N·m or N] the required sphere to test
  // Events the required-thrust sizing must survive (at most max_events); when unset, the
  // mission's fault_tolerance, else its redundancy_level, else 0.
  std::optional<int> tolerate;
  std::optional<int> mode;  // index into Layout::modes: its thrusters inhibited throughout
  // A thruster stuck on whose group isolates (FailureGroup::isolates) may be isolated: the group's
  // event replaces its stuck-on failure when that leaves the larger inscribed radius.
  bool isolation = true;
  int threads = 0;  // 0: one per hardware thread
  // Called with consecutive runs of records covering every combination once, by number of
  // events then colexicographically (by largest event index, then the next largest, ...; for
  // thruster-off events alone the order of geom/audit.h), from the calling thread. May be empty.
  std::function<void(const std::vector<EventRecord>&)> on_records;
  std::function<void(uint64_t, uint64_t)> on_progress;  // (done, total), calling thread
  const std::atomic<bool>* cancel = nullptr;
  bool allow_long_runs = false;  // run even when the estimate exceeds an hour
  // A part: only the tasks [first, last) of the record order (event_audit_part_range); the
  // summary is then the part's (EventAuditSummary::part), and merge_event_audit_summaries of the
  // parts in order is the whole audit's, field for field.
  std::optional<std::pair<uint64_t, uint64_t>> task_range;
};

// One combination's outcome, after the best isolation response.
struct EventRecord {
  std::vector<int> events;  // indices into EventAuditSummary::events, increasing
  // The origin is strictly inside the attainable set (for a stuck-on jet: the others can cancel
  // it with room to spare).
  bool active = false;
  // Of the thrusters still controlled (neither off nor stuck): the failures they survive.
  int redundancy_level = -1;
  double ams_volume = 0.0;  // of the attainable set (a stuck jet shifts it, keeping its volume)
  double inscribed_radius = 0.0;            // of the origin-centred ball inside it; 0 unless active
  std::optional<bool> covered;              // sphere_radius <= inscribed radius (exact decision)
  std::vector<int> isolated;                // groups closed by the response (indices), increasing
  std::optional<double> unisolated_radius;  // with `isolated`: the radius without closing them
};

// "Is the layout K-fault tolerant?": the largest level such that every combination of at most
// that many events keeps the criterion (the sphere covered when one is given, else the origin
// interior), up to the K checked.
struct FaultTolerance {
  int level = -1;  // -1: the event-free layout already fails; checked_up_to: no combination fails
  // The worst combination (least inscribed radius) of level + 1 events; empty when none fails.
  std::optional<std::vector<int>> counterexample;
  int checked_up_to = 0;
  bool by_sphere = false;
};

struct EventAuditSummary {
  int thrusters = 0;
  std::vector<FailureEvent> events;
  std::vector<int> inhibited;  // the mode's
  std::optional<std::string> mode_id;
  int max_events = 0;
  uint64_t combinations_checked = 0;
  std::vector<uint64_t> combinations_by_size;  // index k: combinations of k events
  std::vector<uint64_t> active_by_size;
  std::optional<std::vector<uint64_t>> covered_by_size;
  std::vector<EventRecord> worst_by_size;  // least inscribed radius, first in record order
  std::vector<double> smallest_volume_by_size;
  FaultTolerance fault_tolerance;
  // The smallest common max thrust [N] (bounds [m_i T, T], m_i = min_i / max_i) for which the
  // sphere is covered after every combination of at most `tolerate` events; empty without a
  // sphere or when such a combination is inactive at any thrust.
  std::optional<double> required_thrust_N;
  int tolerate = 0;
  uint64_t exact_fallbacks = 0;  // combinations decided by the exact path
  bool cancelled = false;
  std::optional<double> sphere_radius;  // the options'
  // Sizing: the least fast-path radius of at most `tolerate` events on the unit-thrust layout
  // (HUGE_VAL: none seen; 0: some combination inactive, no thrust suffices), and for the
  // combinations within 1e-9 of it, (fast radius, exact radius).
  double least_sizing_radius = HUGE_VAL;
  std::vector<std::pair<double, double>> sizing_candidates;
  // A part's summary (EventAuditOptions::task_range): counts, worst records and sizing of its
  // combinations only; fault_tolerance and required_thrust_N unset, smallest volumes +inf where
  // it has no combination of that size.
  bool part = false;
};

// The number of tasks of an audit (runs of consecutive records; split for balance), and the
// tasks of part `part` (0-based) of `parts`: consecutive ranges of about equal estimated cost.
// Both check the options as event_audit does (InputError).
uint64_t event_audit_task_count(const Layout& layout, const EventAuditOptions& options);
std::pair<uint64_t, uint64_t> event_audit_part_range(const Layout& layout,
                                                     const EventAuditOptions& options, int part,
                                                     int parts);
// The tasks from fraction `from` to `to` (0 <= from <= to <= 1) of the estimated cost: consecutive
// fractions give consecutive ranges, 1 the end (parts of unequal sizes, e.g. MPI pieces that
// shrink towards the end).
std::pair<uint64_t, uint64_t> event_audit_fraction_range(const Layout& layout,
                                                         const EventAuditOptions& options,
                                                         double from, double to);

// The whole audit's summary from its parts' in record order (counts summed, the first least
// radius per size kept, the sizing from the least candidates, the verdicts recomputed).
// InputError for parts of different audits.
EventAuditSummary merge_event_audit_summaries(const std::vector<EventAuditSummary>& parts);

// The names of a combination's events (indices into `events`, e.g. EventAuditSummary::events).
std::vector<std::string> combination_names(const Layout& layout,
                                           const std::vector<FailureEvent>& events,
                                           const std::vector<int>& combination);

// The number of combinations of at most `max_events` of `events` (two modes of one thruster never
// combine), by size.
std::vector<uint64_t> event_combination_counts(const std::vector<FailureEvent>& events,
                                               int max_events);

// The fast path: hyperplane supports of the nominal arrangement in 64-bit fixed point, updated per
// combination by rows per thruster state (off, stuck on, degraded); the closed-form volume by
// inclusion-exclusion over the changed thrusters. Activity and redundancy exact (integer counts;
// with a stuck jet, supports within 1e-12 of 0 go to the exact path), coverage exact (radii within
// 1e-12 of the sphere go to the exact path). Requires min_i <= 0 <= max_i.
// Throws InputError for a wrench space, more than kMaxEventAuditThrusters thrusters or
// kMaxEventAuditEvents events, a mode out of range or bad options.
EventAuditSummary event_audit(const Layout& layout, const EventAuditOptions& options);

// The exact path for one combination (indices into `events`): the exact attainable set of every
// isolation response, the best kept.
EventRecord exact_event_record(const Layout& layout, const EventAuditOptions& options,
                               const std::vector<FailureEvent>& events,
                               const std::vector<int>& combination);

// Empty when a fast and an exact record agree (exact fields equal; volume and radius within 1e-9
// of the nominal values; the responses equal unless their radii tie), else what differs.
std::string compare_event_records(const EventRecord& fast, const EventRecord& exact,
                                  double nominal_volume, double nominal_radius);

}  // namespace thrustspace::geom
