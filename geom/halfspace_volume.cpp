#include "geom/halfspace_volume.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

namespace thrustspace::geom {

double halfspace_intersection_volume(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                     const Eigen::Ref<const Eigen::VectorXd>& b) {
  using Fast = CGAL::Exact_predicates_inexact_constructions_kernel;
  const int k = static_cast<int>(a.rows());
  const double scale = b.cwiseAbs().maxCoeff();
  std::vector<Fast::Point_3> vertices;
  if ((b.array() > 0.0).all() && k >= 4) {
    // The origin is strictly inside: by polarity the polytope's vertices are the facets of the
    // hull of the dual points a_k / b_k (a vertex x satisfies q . x = 1 for its facet's points q).
    std::vector<Fast::Point_3> dual;
    for (int i = 0; i < k; ++i) dual.emplace_back(a(i, 0) / b[i], a(i, 1) / b[i], a(i, 2) / b[i]);
    CGAL::Surface_mesh<Fast::Point_3> dual_hull;
    CGAL::convex_hull_3(dual.begin(), dual.end(), dual_hull);
    if (dual_hull.number_of_faces() == 0) return 0.0;  // flat dual: unbounded polytope
    for (const auto face : dual_hull.faces()) {
      Eigen::Matrix3d m;
      int row = 0;
      for (const auto v : CGAL::vertices_around_face(dual_hull.halfedge(face), dual_hull)) {
        if (row == 3) break;
        const Fast::Point_3& q = dual_hull.point(v);
        m.row(row++) << q.x(), q.y(), q.z();
      }
      const Eigen::FullPivLU<Eigen::Matrix3d> lu(m);
      if (row < 3 || !lu.isInvertible()) continue;
      const Eigen::Vector3d x = lu.solve(Eigen::Vector3d::Ones());
      vertices.emplace_back(x[0], x[1], x[2]);
    }
  } else {
    // Any three planes meeting inside every half-space (O(k^3 k)).
    for (int i = 0; i < k; ++i) {
      for (int j = i + 1; j < k; ++j) {
        for (int l = j + 1; l < k; ++l) {
          Eigen::Matrix3d m;
          m << a.row(i), a.row(j), a.row(l);
          const Eigen::FullPivLU<Eigen::Matrix3d> lu(m);
          if (!lu.isInvertible()) continue;
          const Eigen::Vector3d x = lu.solve(Eigen::Vector3d(b[i], b[j], b[l]));
          if (((a * x - b).array() <= 1e-9 * scale).all()) vertices.emplace_back(x[0], x[1], x[2]);
        }
      }
    }
  }
  if (vertices.size() < 4) return 0.0;
  // Many plane triples meet at one vertex and give copies that differ in the last bits. CGAL's hull
  // of such clusters (inexact plane constructions) depends on the order it meets them, which
  // follows the heap layout: merge points within 1e-9 of the size on a grid (keeping the smallest
  // of each cluster), hull the separated points, and sum the volume exactly, so that the same
  // half-spaces give the same bits in every run.
  double size = 0.0;
  for (const Fast::Point_3& p : vertices) {
    size = std::max({size, std::abs(p.x()), std::abs(p.y()), std::abs(p.z())});
  }
  const double grid = 1e-9 * size;
  std::sort(vertices.begin(), vertices.end());
  std::map<std::array<long long, 3>, Fast::Point_3> clusters;
  for (const Fast::Point_3& p : vertices) {
    clusters.emplace(std::array<long long, 3>{std::llround(p.x() / grid), std::llround(p.y() / grid),
                                              std::llround(p.z() / grid)},
                     p);
  }
  std::vector<Fast::Point_3> separated;
  for (const auto& [key, p] : clusters) separated.push_back(p);
  if (separated.size() < 4) return 0.0;
  CGAL::Surface_mesh<Fast::Point_3> hull;
  CGAL::convex_hull_3(separated.begin(), separated.end(), hull);
  if (hull.number_of_faces() == 0) return 0.0;
  CGAL::Gmpq six_volume = 0;
  for (const auto face : hull.faces()) {
    std::vector<std::array<CGAL::Gmpq, 3>> corner;
    for (const auto v : CGAL::vertices_around_face(hull.halfedge(face), hull)) {
      const Fast::Point_3& p = hull.point(v);
      corner.push_back({CGAL::Gmpq(p.x()), CGAL::Gmpq(p.y()), CGAL::Gmpq(p.z())});
    }
    for (std::size_t k = 1; k + 1 < corner.size(); ++k) {  // a fan: exact, any triangulation
      const auto& a = corner[0];
      const auto& b = corner[k];
      const auto& c = corner[k + 1];
      six_volume += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                    a[2] * (b[0] * c[1] - b[1] * c[0]);
    }
  }
  return std::abs(CGAL::to_double(six_volume / 6));
}

}  // namespace thrustspace::geom
