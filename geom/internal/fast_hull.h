#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace thrustspace::geom::internal {

// The convex hull of double points by CGAL's exact-predicates, inexact-constructions kernel:
// its vertices (input points that are hull vertices) and triangular faces, counter-clockwise seen
// from outside, as indices into `vertices`. Empty faces when the points are not full-dimensional.
// The library's one instantiation of CGAL's 3-D hull for doubles (halfspace_volume.cpp), shared
// by the half-space volume and the corner-hull baseline of polytope_check.cpp: CGAL's hull is
// among the slowest templates to compile.
struct FastHull {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
};
FastHull fast_convex_hull(const std::vector<Eigen::Vector3d>& points);

}  // namespace thrustspace::geom::internal
