#pragma once

#include <string>
#include <vector>

#include "alloc/allocator.h"
#include "geom/attainable_set.h"

namespace thrustspace::alloc {

// The part of the attainable set an allocator reaches without saturating.
struct AllocatorReach {
  std::string allocator;
  double volume = 0.0;            // [(N·m)^D]
  double volume_ratio = 0.0;      // to the AMS volume
  double inscribed_radius = 0.0;  // largest ball about the origin it reaches everywhere
  std::string method;             // "exact polytope" or "sampled"
  int samples = 0;                // directions sampled (0 for exact)
  double volume_error = 0.0;      // |V(N) - V(N/2)| for sampled sets
};

// `pinv` exactly when its set is a polytope (one-sided thrusters: an intersection of half-spaces,
// CGAL), otherwise and for the other allocators by sampling `samples` directions (3-D: a
// Fibonacci sphere; 6-D: seeded Gaussian directions) and bisecting the magnitude up to the AMS
// boundary along each. Requires the AMS to contain the origin in its interior (else all zero).
AllocatorReach allocator_reach(const std::string& name, const AllocationProblem& problem,
                               const geom::AttainableSet& ams, int samples = 2000,
                               const AllocatorOptions& options = {});

// The same, sampled, for any allocator (used by allocator_reach and by tests on pinv).
AllocatorReach sampled_reach(const Allocator& allocator, const AllocationProblem& problem,
                             const geom::AttainableSet& ams, int samples);

// Distance from the origin to the edge of what the allocator reaches along each unit direction
// (bisection up to the AMS boundary, 1e-12 relative): the radial surface used to draw its set.
// Requires the AMS to contain the origin in its interior (else all zero).
std::vector<double> reach_radii(const Allocator& allocator, const geom::AttainableSet& ams,
                                const std::vector<Eigen::Vector3d>& directions);

}  // namespace thrustspace::alloc
