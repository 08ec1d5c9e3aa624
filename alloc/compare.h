#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "alloc/attainable.h"
#include "geom/attainable_set.h"
#include "geom/effectiveness.h"
#include "geom/layout.h"
#include "geom/pure_set.h"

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
// With `stuck_on` (jets held at max_thrust_N, not in `failed`): the AMS is the shifted set and each
// allocator, commanding the others, is given the demand minus the stuck wrench
// (shifted_allocator_reach); enum's covering radius is not computed then (its row says so).
AllocatorComparison compare_allocators(const geom::Layout& layout, geom::Space space,
                                       const std::vector<int>& failed, int samples,
                                       std::optional<double> sphere_radius = std::nullopt,
                                       const std::vector<int>& stuck_on = {});

// A value proven to lie in [lower, upper] (lower == upper: exact).
struct Bracket {
  double lower = HUGE_VAL;
  double upper = HUGE_VAL;
  bool exact() const { return lower == upper; }
};

// An allocator's worst failure subset of one size, by its proven lower volume ratio. For a
// bracketed allocator the worst subset's ratio lies in `ratio` (the smallest lower and the
// smallest upper bound over the subsets); `exact` when every subset's ratio was exact.
struct WorstRatio {
  Bracket ratio;
  uint64_t mask = 0;  // the subset of the smallest lower bound (bits over the layout's thrusters)
  bool exact = true;
};

// The allocators under every failure subset of up to `max_failures` thrusters (on top of
// `failed`), at unit common max thrust (bounds [m_i / max_i, 1]: geom::unit_thrust_layout), so
// that the required thrust is sphere / radius.
struct FailureSweep {
  // failures -> allocator -> worst subset.
  std::map<int, std::map<std::string, WorstRatio>> worst;
  // Per allocator (not enum, whose reach is a finite set), the smallest inscribed radius after
  // any `tolerate` failures or fewer.
  std::map<std::string, Bracket> smallest_radius;
};

// Compares the allocators on each failure subset of up to `max_failures` thrusters
// (compare_allocators with `samples` directions), the subsets spread over the cores (the result
// does not depend on how); `progress(done, total)` after each subset, from any of those threads
// one call at a time.
// Throws InputError for a layout beyond geom::kMaxAuditThrusters.
// `stuck_on` as in compare_allocators (never in a failure subset).
FailureSweep compare_under_failures(
    const geom::Layout& layout, geom::Space space, const std::vector<int>& failed, int max_failures,
    int tolerate, int samples,
    const std::function<void(std::size_t, std::size_t)>& progress = nullptr,
    const std::vector<int>& stuck_on = {});

// The thrust that covers a sphere of `sphere_radius` given the smallest radius at unit thrust:
// sphere / radius, bracketed [sphere / upper, sphere / lower]; +inf where no ball is proven
// (radius 0: no thrust suffices, or none proven to).
Bracket required_thrust(double sphere_radius, const Bracket& radius);

// The allocators against the pure-torque (or pure-force) set, each given the 6-D demand (0, x):
// lp, direct and qp reach exactly the wrench set, so exactly the pure set ("exact (= pure set)");
// pinv reaches geom::pinv_pure_set ("exact"); rpi the union of its saturation patterns cut by the
// slice (alloc::rpi_pure_reach: "exact" or "bracket", in `rpi`); enum is not compared here (the
// row says why), nor rpi with jets stuck on.
struct PureComparisonRow {
  std::string name;
  std::string method;  // "exact (= pure set)", "exact", "bracket", or empty when skipped
  std::optional<geom::PureSet> reach;
  std::optional<AllocatorReach> rpi;  // rpi's reach, volume ratios to the pure set
  std::string skipped;
};
struct PureComparison {
  geom::PureSet set;                    // the exact pure set (geom::pure_set)
  std::vector<PureComparisonRow> rows;  // one per allocator_names(), in that order
};
PureComparison compare_pure(const geom::Layout& layout, const geom::PureSetOptions& options);

}  // namespace thrustspace::alloc
