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

#include "geom/internal/fast_hull.h"

namespace thrustspace::geom {
namespace {

using Fast = CGAL::Exact_predicates_inexact_constructions_kernel;

internal::FastHull Hull(const std::vector<Fast::Point_3>& points) {
  CGAL::Surface_mesh<Fast::Point_3> mesh;
  CGAL::convex_hull_3(points.begin(), points.end(), mesh);
  internal::FastHull hull;
  std::vector<int> index(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), -1);
  for (const auto v : mesh.vertices()) {
    const Fast::Point_3& p = mesh.point(v);
    index[v.idx()] = static_cast<int>(hull.vertices.size());
    hull.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  std::vector<int> polygon;
  for (const auto face : mesh.faces()) {
    polygon.clear();
    for (const auto v : CGAL::vertices_around_face(mesh.halfedge(face), mesh)) {
      polygon.push_back(index[v.idx()]);
    }
    // CGAL's hull faces are triangles; a larger polygon would enter as a fan.
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
      hull.faces.push_back({polygon[0], polygon[k], polygon[k + 1]});
    }
  }
  return hull;
}

// Six times the signed volume of a closed triangulated hull, exactly (a fan from each face).
CGAL::Gmpq SixVolume(const internal::FastHull& hull) {
  CGAL::Gmpq six_volume = 0;
  for (const std::array<int, 3>& face : hull.faces) {
    std::array<std::array<CGAL::Gmpq, 3>, 3> c;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = hull.vertices[face[k]];
      c[k] = {CGAL::Gmpq(p.x()), CGAL::Gmpq(p.y()), CGAL::Gmpq(p.z())};
    }
    const auto& a = c[0];
    const auto& b = c[1];
    const auto& d = c[2];
    six_volume += a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) +
                  a[2] * (b[0] * d[1] - b[1] * d[0]);
  }
  return six_volume;
}

}  // namespace

namespace internal {
FastHull fast_convex_hull(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Fast::Point_3> cgal;
  cgal.reserve(points.size());
  for (const Eigen::Vector3d& p : points) cgal.emplace_back(p.x(), p.y(), p.z());
  return Hull(cgal);
}
}  // namespace internal

namespace {

// The hull of the half-spaces' intersection (empty faces when it is flat or too small to build).
internal::FastHull HalfspaceHull(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                 const Eigen::Ref<const Eigen::VectorXd>& b) {
  const int k = static_cast<int>(a.rows());
  const double scale = b.cwiseAbs().maxCoeff();
  std::vector<Fast::Point_3> vertices;
  if ((b.array() > 0.0).all() && k >= 4) {
    // The origin is strictly inside: by polarity the polytope's vertices are the facets of the
    // hull of the dual points a_k / b_k (a vertex x satisfies q . x = 1 for its facet's points q).
    std::vector<Fast::Point_3> dual;
    for (int i = 0; i < k; ++i) dual.emplace_back(a(i, 0) / b[i], a(i, 1) / b[i], a(i, 2) / b[i]);
    const internal::FastHull dual_hull = Hull(dual);
    if (dual_hull.faces.empty()) return {};  // flat dual: unbounded polytope
    for (const std::array<int, 3>& face : dual_hull.faces) {
      Eigen::Matrix3d m;
      for (int row = 0; row < 3; ++row) m.row(row) = dual_hull.vertices[face[row]].transpose();
      const Eigen::FullPivLU<Eigen::Matrix3d> lu(m);
      if (!lu.isInvertible()) continue;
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
  if (vertices.size() < 4) return {};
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
    clusters.emplace(
        std::array<long long, 3>{std::llround(p.x() / grid), std::llround(p.y() / grid),
                                 std::llround(p.z() / grid)},
        p);
  }
  std::vector<Fast::Point_3> separated;
  for (const auto& [key, p] : clusters) separated.push_back(p);
  if (separated.size() < 4) return {};
  return Hull(separated);
}

}  // namespace

double halfspace_intersection_volume(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                     const Eigen::Ref<const Eigen::VectorXd>& b) {
  const internal::FastHull hull = HalfspaceHull(a, b);
  if (hull.faces.empty()) return 0.0;
  const CGAL::Gmpq six_volume = SixVolume(hull);
  return std::abs(CGAL::to_double(six_volume / 6));
}

void halfspace_intersection_mesh(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                 const Eigen::Ref<const Eigen::VectorXd>& b,
                                 std::vector<Eigen::Vector3d>& vertices,
                                 std::vector<std::array<int, 3>>& triangles) {
  const internal::FastHull hull = HalfspaceHull(a, b);
  // CGAL lists the hull's vertices and faces in an order that varies between runs: sort them (by
  // the 1e-9 grid that merged the vertices, so that last-bit noise cannot reorder them), so that
  // the same half-spaces give the same mesh file.
  double size = 0.0;
  for (const Eigen::Vector3d& v : hull.vertices) size = std::max(size, v.cwiseAbs().maxCoeff());
  const double grid = 1e-9 * std::max(size, 1e-300);
  const auto key = [&](int i) {
    const Eigen::Vector3d& v = hull.vertices[static_cast<std::size_t>(i)];
    return std::array<long long, 3>{std::llround(v.x() / grid), std::llround(v.y() / grid),
                                    std::llround(v.z() / grid)};
  };
  std::vector<int> order(hull.vertices.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int x, int y) { return key(x) < key(y); });
  std::vector<int> rank(order.size());
  vertices.clear();
  for (std::size_t r = 0; r < order.size(); ++r) {
    rank[static_cast<std::size_t>(order[r])] = static_cast<int>(r);
    vertices.push_back(hull.vertices[static_cast<std::size_t>(order[r])]);
  }
  triangles.clear();
  for (const std::array<int, 3>& face : hull.faces) {
    std::array<int, 3> t{rank[face[0]], rank[face[1]], rank[face[2]]};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());  // same orientation
    triangles.push_back(t);
  }
  std::sort(triangles.begin(), triangles.end());
}

}  // namespace thrustspace::geom
