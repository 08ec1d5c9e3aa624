// geom/covering.h with CGAL's 3-D Delaunay triangulation (its own translation unit: CGAL is slow
// to compile).
#include "geom/covering.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace thrustspace::geom {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel>;
using Point = Kernel::Point_3;

Eigen::Vector3d ToVector(const Point& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

std::optional<double> sphere_covering_radius(const std::vector<Eigen::Vector3d>& points, double r) {
  if (points.empty() || !(r >= 0.0) || !std::isfinite(r)) return std::nullopt;
  std::vector<Point> cgal;
  for (const Eigen::Vector3d& p : points) cgal.emplace_back(p.x(), p.y(), p.z());
  const Delaunay delaunay(cgal.begin(), cgal.end());
  if (delaunay.dimension() < 3) return std::nullopt;
  double farthest = 0.0;
  // The distance from s (on the sphere) to the set, at its nearest point; the walk starts at the
  // feature's own cell, near s. A candidate's value is at most its distance to the feature's own
  // point `p`: when that is no more than the largest found, it cannot raise it (no query made).
  const auto evaluate = [&](const Eigen::Vector3d& s, const Eigen::Vector3d& p,
                            Delaunay::Cell_handle start) {
    if (!s.allFinite() || (s - p).norm() <= farthest) return;
    const Delaunay::Vertex_handle nearest =
        delaunay.nearest_vertex(Point(s.x(), s.y(), s.z()), start);
    farthest = std::max(farthest, (s - ToVector(nearest->point())).norm());
  };
  // Inside one cell: the sphere's point farthest from p.
  for (auto v = delaunay.finite_vertices_begin(); v != delaunay.finite_vertices_end(); ++v) {
    const Eigen::Vector3d p = ToVector(v->point());
    const double norm = p.norm();
    evaluate(norm > 0.0 ? Eigen::Vector3d(-r * p / norm) : Eigen::Vector3d(r, 0.0, 0.0), p,
             v->cell());
  }
  // On a bisector: the point of the circle (bisector plane meets sphere) farthest from p and q.
  for (auto e = delaunay.finite_edges_begin(); e != delaunay.finite_edges_end(); ++e) {
    const Eigen::Vector3d p = ToVector(e->first->vertex(e->second)->point());
    const Eigen::Vector3d q = ToVector(e->first->vertex(e->third)->point());
    const Eigen::Vector3d n = (q - p).normalized();
    const double c = n.dot(0.5 * (p + q));
    if (std::abs(c) > r) continue;
    const Eigen::Vector3d centre = c * n;
    const double rho = std::sqrt(std::max(0.0, r * r - c * c));
    const Eigen::Vector3d projected = p - (n.dot(p) - c) * n;  // p's foot in the plane
    Eigen::Vector3d away = projected - centre;
    if (away.norm() <= 1e-15 * (1.0 + r)) {  // p above the centre: the whole circle, any point
      away = n.unitOrthogonal();
    }
    evaluate(centre - rho * away.normalized(), p, e->first);
  }
  // On a Voronoi edge: where the line through a triangle's circumcentre, normal to it, meets the
  // sphere.
  for (auto f = delaunay.finite_facets_begin(); f != delaunay.finite_facets_end(); ++f) {
    Eigen::Vector3d corner[3];
    for (int k = 0, j = 0; k < 4; ++k) {
      if (k != f->second) corner[j++] = ToVector(f->first->vertex(k)->point());
    }
    const Eigen::Vector3d u = corner[1] - corner[0], w = corner[2] - corner[0];
    const Eigen::Vector3d m = u.cross(w);
    const double m2 = m.squaredNorm();
    if (!(m2 > 0.0)) continue;
    const Eigen::Vector3d circumcentre =
        corner[0] + (u.squaredNorm() * w.cross(m) + w.squaredNorm() * m.cross(u)) / (2.0 * m2);
    const Eigen::Vector3d axis = m / std::sqrt(m2);
    const double half_b = circumcentre.dot(axis);
    const double discriminant = half_b * half_b - (circumcentre.squaredNorm() - r * r);
    if (discriminant < 0.0) continue;
    const double root = std::sqrt(discriminant);
    evaluate(circumcentre + (-half_b + root) * axis, corner[0], f->first);
    evaluate(circumcentre + (-half_b - root) * axis, corner[0], f->first);
  }
  return farthest;
}

}  // namespace thrustspace::geom
