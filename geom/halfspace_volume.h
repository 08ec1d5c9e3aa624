#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace thrustspace::geom {

// The volume of { x in R^3 : a_k . x <= b_k for every row k }. With every b_k > 0 (origin strictly
// inside) its vertices come from the hull of the dual points a_k / b_k (O(k log k)); otherwise from
// every three planes meeting inside all half-spaces (to 1e-9; O(k^4), for tens of planes). Vertices
// within 1e-9 of the size are merged and the volume is summed exactly, so the result does not
// depend on the order CGAL visits them. Precondition: bounded.
double halfspace_intersection_volume(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                     const Eigen::Ref<const Eigen::VectorXd>& b);

// The volume of { x in R^d : a_k . x <= b_k } in any dimension d >= 2 (the rows' length), for a
// polytope with the origin strictly inside (every b_k > 0; else -1). By polarity its vertices are
// the facets of the hull of the dual points a_k / b_k (CGAL's d-dimensional triangulation, exact
// predicates; each vertex solved by Cramer's rule on exact determinants, so a near-flat cell
// where more than d planes meet still gives its true vertex); vertices within 1e-9 of the size
// are merged. The volume is the sum of the pyramids from the origin over the facets (each facet
// triangulated in its own d - 1 coordinates), accumulated exactly, so the result does not
// depend on the order of the simplices; accurate to ~1e-9 relative. -1 when unbounded (the
// origin not strictly inside the dual hull). d = 3 agrees with halfspace_intersection_volume.
double halfspace_intersection_volume_d(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                       const Eigen::Ref<const Eigen::VectorXd>& b);

// The same polytope's boundary (the vertices and triangles counter-clockwise seen from outside,
// as the volume above uses them), for drawing it; empty when it is flat.
void halfspace_intersection_mesh(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                 const Eigen::Ref<const Eigen::VectorXd>& b,
                                 std::vector<Eigen::Vector3d>& vertices,
                                 std::vector<std::array<int, 3>>& triangles);

}  // namespace thrustspace::geom
