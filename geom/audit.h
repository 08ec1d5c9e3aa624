#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "geom/effectiveness.h"
#include "geom/layout.h"

namespace thrustspace::geom {

inline constexpr int kMaxAuditThrusters = 64;            // subsets are 64-bit masks
inline constexpr int kMaxFullEnumerationThrusters = 30;  // beyond: --max-failures is required
// A bounded audit is refused up front when its estimated time exceeds this (AuditOptions::
// allow_long_runs lifts it): the estimate is subsets x n^3 ns, the measured cost of one subset of
// the per-subset path (227 us at n = 64); audit_work_estimate gives it.
inline constexpr double kMaxAuditEstimate_s = 3600.0;

struct AuditOptions {
  Space space = Space::kTorque;
  std::optional<int> max_failures;      // subsets with at most this many failures; all when unset
  std::optional<double> sphere_radius;  // [N·m or N] the required sphere to test per subset
  // Failures to tolerate for the required-thrust sizing; the mission's redundancy level when unset.
  std::optional<int> tolerate;
  double force_scale_m = 1.0;  // wrench space: see AttainableSetOptions
  int threads = 0;             // 0: one per hardware thread
  // Called with consecutive runs of subset records that together cover every subset once, in a
  // deterministic order (by number of failures, then lexicographic, when max_failures is set;
  // otherwise in Gray-code order of the masks, 0, 1, 3, 2, 6, ...), from the calling thread.
  // May be empty.
  std::function<void(const std::vector<struct SubsetRecord>&)> on_records;
  // Called from the calling thread with (done, total) now and then.
  std::function<void(uint64_t, uint64_t)> on_progress;
  const std::atomic<bool>* cancel = nullptr;  // set to stop early; the summary says so
  bool allow_long_runs = false;  // run even when the estimate exceeds kMaxAuditEstimate_s
  // Thruster indices stuck open at max_thrust_N throughout: never in a failure subset; each
  // subset's set is the others' shifted by their wrench (AttainableSetOptions::stuck_on). Such an
  // audit takes the exact per-subset path (exact_subset_record) and at most
  // kMaxStuckAuditSubsets subsets; `active` is then the origin strictly inside the shifted set
  // (failures only shrink it, so activity stays monotone), the redundancy level and minimal cut
  // sets are of that activity over the subsets checked (a level equal to the largest size
  // checked means "at least").
  std::vector<int> stuck_on;
  // A shard: only the subsets of record index [first, last) in the record order above
  // (audit_shard_range). The summary's counts, volumes and worst radii are then of those subsets;
  // its redundancy level, minimal cut sets and required thrust are of the whole layout as always
  // (the same in every shard), so merge_audit_summaries of the shards in order is the whole audit.
  // Not with stuck_on.
  std::optional<std::pair<uint64_t, uint64_t>> record_range;
};
inline constexpr uint64_t kMaxStuckAuditSubsets = 50000;

// How many subsets an audit visits and about how long that takes (one core).
struct AuditWork {
  double subsets = 0.0;            // exact up to double rounding
  double estimated_seconds = 0.0;  // an estimate, not a bound
};
AuditWork audit_work_estimate(int thrusters, std::optional<int> max_failures);

// One failure subset's outcome. Bit i of `failed` is thruster i.
struct SubsetRecord {
  uint64_t failed = 0;
  int failures = 0;
  bool active = false;        // the remaining columns positively span the space
  int redundancy_level = -1;  // of the remainder
  double ams_volume = 0.0;    // of the remainder's attainable set
  double inscribed_radius = 0.0;
  std::optional<bool> covered;  // sphere_radius <= inscribed radius (exact decision)
};

struct WorstRadius {
  int failures = 0;
  double inscribed_radius = 0.0;
  uint64_t failed = 0;  // the first subset (in record order) that attains it
};

struct AuditSummary {
  int thrusters = 0;
  uint64_t subsets_checked = 0;
  int redundancy_level = -1;
  std::vector<uint64_t> active_states_by_failures;  // index k: subsets of k failures left active
  std::vector<uint64_t> subsets_by_failures;        // index k: subsets of k failures checked
  std::vector<std::vector<int>> minimal_cut_sets;
  std::vector<WorstRadius> worst_inscribed_radius_by_failures;
  std::vector<double> smallest_volume_by_failures;  // index k: the least remainder AMS volume
  std::optional<std::vector<uint64_t>> covered_states_by_failures;
  // The smallest common max thrust [N] for which the sphere is covered after every failure subset
  // of at most `tolerate` thrusters (thrust bounds [m_i T, T] with m_i = min_i / max_i); empty when
  // no sphere is given or some such subset is inactive at any thrust.
  std::optional<double> required_thrust_N;
  int tolerate = 0;
  uint64_t exact_fallbacks = 0;  // subsets whose coverage was decided by the exact path
  bool cancelled = false;
};

// The fast path: no polytope per subset. Hyperplane sign patterns and facet supports are
// precomputed per hyperplane of the nominal layout (a superset of every remainder's facet
// normals); each subset updates 64-bit fixed-point supports, weak-side counts and the closed-form
// volume incrementally. Activity and redundancy level are exact (integer counts); coverage is exact
// (subsets within 1e-12 of the sphere radius go through the exact path). Requires
// min_i <= 0 <= max_i for every thruster.
// Throws InputError for more than kMaxAuditThrusters thrusters, a full enumeration beyond
// kMaxFullEnumerationThrusters, or bad options.
AuditSummary audit(const Layout& layout, const AuditOptions& options);

// The exact per-subset path: the exact attainable set and redundancy of the remainder (with
// options.stuck_on: the shifted set; `active` its origin strictly inside, the redundancy level
// that of the thrusters still commanded).
SubsetRecord exact_subset_record(const Layout& layout, const AuditOptions& options,
                                 uint64_t failed);

// How many subsets an audit visits, exactly: 2^n, or sum_{k <= K} C(n, k).
uint64_t audit_subset_count(int thrusters, std::optional<int> max_failures);
// The record indices of shard `shard` (0-based) of `shards`: consecutive ranges of sizes differing
// by at most one (every subset costs about the same on the fast path). Throws InputError naming
// `audit_shard_range(shard)` for shard outside [0, shards) or shards < 1.
std::pair<uint64_t, uint64_t> audit_shard_range(uint64_t total, int shard, int shards);
// The summary of consecutive shards (in shard order) as one audit's: counts summed, the least
// volume, the worst radius the first in record order; the whole-layout fields taken from the first
// part after checking that every part has the same. Throws InputError
// (`merge_audit_summaries(parts)`) for parts that disagree on them (not of one audit).
AuditSummary merge_audit_summaries(const std::vector<AuditSummary>& parts);

// The subsets `audit` visits, in its record order.
std::vector<uint64_t> audit_subsets(int thrusters, std::optional<int> max_failures);

// The thruster indices of a failure mask (bit i: thruster i failed), increasing, below `n`.
std::vector<int> mask_indices(uint64_t mask, int n = 64);

// The k-th subset of at most `max_failures` of `thrusters` in that order (by size, then by
// increasing mask), without listing the ones before it (combinatorial number system).
// Precondition: k < the number of such subsets.
uint64_t limited_subset(int thrusters, int max_failures, uint64_t k);

// Compares a fast record with the exact one; empty when they agree (exact fields equal, volume
// and radius within 1e-9 of the nominal values), else what differs.
std::string compare_records(const SubsetRecord& fast, const SubsetRecord& exact,
                            double nominal_volume, double nominal_radius);

}  // namespace thrustspace::geom
