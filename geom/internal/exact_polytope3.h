#pragma once

// Exact 3-D polytope tools on rational points and half-spaces (GMP), for sets cut out of the
// attainable zonotopes (geom/pure_set.h). CGAL stays in the .cpp files: the hull shares
// polytope_check.cpp's instantiation, the LP algebraic_feasibility.cpp's.
#include <gmpxx.h>

#include <array>
#include <optional>
#include <vector>

namespace thrustspace::geom::internal {

using RationalPoint = std::array<mpq_class, 3>;

// The convex hull of exact points: the input points that are hull vertices, and triangles as
// indices into `vertices`, counter-clockwise seen from outside. Faces empty when the points are
// not full-dimensional.
struct ExactHull {
  std::vector<RationalPoint> vertices;
  std::vector<std::array<int, 3>> faces;
};
ExactHull exact_convex_hull(const std::vector<RationalPoint>& points);

// The deepest point of { x : a_k . x <= b_k }: max t subject to a_k . x + t <= b_k, t <= 1, by an
// exact rational LP. Empty when the half-spaces have no common point; t = 0 when they meet only in
// a flat set (no interior); otherwise x is strictly inside every half-space.
struct DeepestPoint {
  RationalPoint x;
  mpq_class t;
};
std::optional<DeepestPoint> deepest_point(const std::vector<RationalPoint>& a,
                                          const std::vector<mpq_class>& b);

// A point of { keep u : fixed u = rhs, lower <= u <= upper } maximising c . (keep u), by an exact
// rational LP (keep and fixed: 3 rows each of n entries, row-major); empty when no u in its
// bounds has fixed u = rhs.
std::optional<RationalPoint> slice_support_point(const std::vector<mpq_class>& keep,
                                                 const std::vector<mpq_class>& fixed,
                                                 const RationalPoint& rhs,
                                                 const std::vector<mpq_class>& lower,
                                                 const std::vector<mpq_class>& upper,
                                                 const RationalPoint& c);

}  // namespace thrustspace::geom::internal
