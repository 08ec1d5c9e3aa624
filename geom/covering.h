#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace thrustspace::geom {

// The covering radius of the sphere |s| = r by a finite set of points: the largest distance from a
// point of the sphere to its nearest point of the set, max_{|s| = r} min_p |s - p|.
//
// Exact, not sampled: on the sphere the distance to the set is |s - p| inside p's Voronoi cell, so
// its maximum is at a point farthest from p (-r p/|p|), at the point of a bisector circle farthest
// from its two points, or where a Voronoi edge (the line through a Delaunay triangle's
// circumcentre, normal to it) pierces the sphere. Every such candidate of CGAL's Delaunay
// triangulation (exact predicates) is evaluated at its nearest point; the largest value is the
// radius, to the rounding of those constructions (double). Empty for an empty set or a set that
// spans less than 3-D (its Delaunay triangulation has no cells).
std::optional<double> sphere_covering_radius(const std::vector<Eigen::Vector3d>& points, double r);

}  // namespace thrustspace::geom
