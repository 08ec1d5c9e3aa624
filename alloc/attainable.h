#pragma once

#include <string>
#include <vector>

#include "alloc/allocator.h"
#include "geom/attainable_set.h"

namespace thrustspace::alloc {

// The part of the attainable set an allocator reaches without saturating, with proven bounds:
// each quantity lies in [value, value_upper]; the two are equal unless method is "bracket".
//   "exact (= AMS)"  lp, direct and qp (w only breaking ties) reach every attainable vector: the
//                    exact AMS itself (tests reproduce every AMS vertex and random facet points);
//   "exact"          pinv's polytope (one-sided thrusters, 3-D), or rpi's finite union of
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
  int pieces = 0;   // rpi: saturation patterns found (polytopes)
  int samples = 0;  // demands tried to find them, or to bound the radius from above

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

// Distance from the origin to the edge of what the allocator reaches along each unit direction
// (bisection up to the AMS boundary, 1e-12 relative): the radial surface used to draw its set.
// Requires the AMS to contain the origin in its interior (else all zero).
std::vector<double> reach_radii(const Allocator& allocator, const geom::AttainableSet& ams,
                                const std::vector<Eigen::Vector3d>& directions);

}  // namespace thrustspace::alloc
