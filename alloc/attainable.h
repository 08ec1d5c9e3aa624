#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "alloc/allocator.h"
#include "geom/attainable_set.h"
#include "geom/pure_set.h"

namespace thrustspace::alloc {

// The part of the attainable set an allocator reaches without saturating, with proven bounds:
// each quantity lies in [value, value_upper]; the two are equal unless method is "bracket".
//   "exact (= AMS)"  lp, direct and qp (w only breaking ties) reach every attainable vector: the
//                    exact AMS itself (tests reproduce every AMS vertex and random facet points);
//   "exact"          pinv's polytope (one-sided thrusters; 3-D and 6-D), or rpi's finite union of
//                    polytopes once every saturation pattern inside the AMS is found;
//   "bracket"        certified inner polytopes (the patterns found, each verified by allocating
//                    at a point inside it; at least the ball of the proven radius) and an outer
//                    bound (the AMS minus the unreached patterns found); the radius from the
//                    largest ball proven inside to the nearest demand shown unreached;
//   "finite set"     enum: a finite set of commands reaches a set of zero volume.
struct AllocatorReach {
  std::string allocator;
  std::string method;
  double volume = 0.0;              // [(N·m)^D] proven lower bound (the value when exact)
  double volume_upper = 0.0;        // proven upper bound
  double volume_ratio = 0.0;        // to the AMS volume, in [0, 1]
  double volume_ratio_upper = 0.0;  // in [volume_ratio, 1]
  double inscribed_radius = 0.0;    // largest ball about the origin reached everywhere (lower)
  double inscribed_radius_upper = 0.0;
  // enum ("finite set"), given a required sphere: its covering radius, the farthest a demand on
  // the sphere is from the nearest command enum reaches, in [covering_radius, _upper] (negative:
  // not computed). Proven: the lower end is attained at a net point, the upper adds the net's
  // own covering radius (the distance to the nearest command is 1-Lipschitz).
  double covering_radius = -1.0;
  double covering_radius_upper = -1.0;
  bool covering_exact = false;  // both ends the exact covering radius of the finite set
  int pieces = 0;               // rpi: saturation patterns found (polytopes)
  int samples = 0;              // demands tried to find them, or to bound the radius from above

  bool exact() const {
    return volume == volume_upper && inscribed_radius == inscribed_radius_upper;
  }
};

// Every allocator's set as above. `samples`: demands drawn uniformly in the AMS to discover rpi's
// saturation patterns, and directions along which the radius is bounded from above (brackets).
// Requires the AMS to contain the origin in its interior (else all zero, exact).
AllocatorReach allocator_reach(const std::string& name, const AllocationProblem& problem,
                               const geom::AttainableSet& ams, int samples = 2000,
                               const AllocatorOptions& options = {});

// The same with jets stuck on: the allocator commands the others (`problem`) and is given the
// demand minus `shift`, the stuck jets' wrench, so it reaches shift + its own reach. `ams` is the
// set with the stuck jets at max (shifted; geom::AttainableSetOptions::stuck_on), `controlled`
// the commanded thrusters' own set. Volumes do not change with the shift; the radius about the
// origin does:
//   lp, direct, qp     "exact (= AMS)": the shifted AMS;
//   pinv               "exact": its polytope's half-spaces moved by the shift (3-D);
//   rpi and the rest   "bracket": the volume bracket of their own reach, and the radius within
//                      [r_low - |shift|, min(r_up + |shift|, AMS radius)] (a ball of radius r
//                      about the origin in the own reach holds the ball of radius r - |shift|
//                      about the origin in the shifted one; a demand shown unreached at distance
//                      r_up moves to within r_up + |shift|); [0, AMS] when the own set does
//                      not surround the origin (no own bracket then);
//   enum               "finite set".
AllocatorReach shifted_allocator_reach(const std::string& name, const AllocationProblem& problem,
                                       const geom::AttainableSet& controlled,
                                       const geom::AttainableSet& ams, const Eigen::VectorXd& shift,
                                       int samples = 2000, const AllocatorOptions& options = {});

// rpi given pure demands, the 6-D (0, x) for x in the pure-torque set (or (x, 0) for the
// pure-force set) of geom::pure_set, `problem` the wrench problem of the same failures: its reach
// in that 3-D slice is the union of its 6-D saturation patterns' polytopes cut by the slice,
// found from `samples` demands uniform in the pure set (each verified by allocating at its
// demand), with exact 3-D volumes: "exact" once reached and unreached pieces fill the pure set,
// else a "bracket"; the radius as in allocator_reach. Ratios are to the pure set's volume.
// All zero ("exact") when the pure set has no volume.
AllocatorReach rpi_pure_reach(const AllocationProblem& problem, const geom::PureSet& pure,
                              int samples = 2000);

// enum's covering radius of the sphere of radius `sphere_radius` about the origin (3-D): each
// vertex of an icosphere net (10 x 4^level + 2 points) is allocated, the largest residual is the
// lower bound and the net's covering radius (bounded per triangle) is added for the upper.
// Then, when enum's commands within (sphere + upper bound) of the origin number at most
// kExactCoveringPoints, the exact covering radius of that finite set (geom/covering.h: CGAL's
// Delaunay triangulation, every candidate point), inside the bracket, and `covering_exact` is set.
// Fills covering_radius and covering_radius_upper of `reach`. Throws InputError where enum
// cannot take the problem (make_allocator).
void enum_covering_radius(const AllocationProblem& problem, double sphere_radius,
                          const AllocatorOptions& options, AllocatorReach& reach, int level = 5);
inline constexpr std::size_t kExactCoveringPoints = 200000;
// Without the net (enum's search too large to allocate at each of its points) the commands are
// built from scratch: at most this many near the sphere (and 10 x as many partial sums), which
// keeps `compare` within seconds; beyond it the radius is not computed.
inline constexpr std::size_t kExactCoveringSearchPoints = 25000;

// Distance from the origin to the edge of what the allocator reaches along each unit direction
// (bisection up to the AMS boundary, 1e-12 relative): the radial surface used to draw its set.
// Requires the AMS to contain the origin in its interior (else all zero).
std::vector<double> reach_radii(const Allocator& allocator, const geom::AttainableSet& ams,
                                const std::vector<Eigen::Vector3d>& directions);

// pinv's reach as half-spaces a x <= b (rows), when it is the exact polytope that allocator_reach
// reports as "exact" (3-D, every entry of the positive null vector on one-sided thrusters); empty
// otherwise. For drawing it as what it is (geom::halfspace_intersection_mesh).
std::optional<std::pair<Eigen::MatrixXd, Eigen::VectorXd>> pinv_halfspaces(
    const AllocationProblem& problem);

}  // namespace thrustspace::alloc
