#include "geom/polytope_check.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cstring>
#include <map>
#include <set>
#include <stdexcept>

#include "geom/internal/exact_attainable_set.h"
#include "geom/internal/exact_polytope3.h"
#include "geom/internal/fast_attainable_set.h"
#include "geom/internal/fast_hull.h"

namespace thrustspace::geom {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Exact = CGAL::Exact_rational;
using internal::IntegerVector;
using Triple = std::array<mpq_class, 3>;

[[maybe_unused]] mpq_class ToMpq(const CGAL::Gmpq& q) { return mpq_class(q.mpq()); }
[[maybe_unused]] mpq_class ToMpq(const mpq_class& q) { return q; }

Kernel::FT ToFt(const mpq_class& q) { return Kernel::FT(Exact(q.get_mpq_t())); }

Point ToPoint(const Triple& t) { return Point(ToFt(t[0]), ToFt(t[1]), ToFt(t[2])); }

Triple FromPoint(const Point& p) {
  return {ToMpq(CGAL::exact(p.x())), ToMpq(CGAL::exact(p.y())), ToMpq(CGAL::exact(p.z()))};
}

Triple Scaled(const IntegerVector& v, const internal::Integer& scale) {
  Triple t;
  for (int k = 0; k < 3; ++k) {
    t[k] = mpq_class(v[k], scale);
    t[k].canonicalize();
  }
  return t;
}

// All 2^n corner images sum_i T_i col_i, T_i in {min_i, max_i}, exactly (Gray code order).
// Thrusters in `stuck` stay at max_thrust_N in every corner.
std::vector<Triple> Corners(const internal::RationalMatrix& columns, const Layout& layout,
                            const std::vector<int>& live, const std::vector<int>& stuck = {}) {
  Triple point = {0, 0, 0};
  for (int i : stuck) {
    const mpq_class max(layout.thrusters[i].max_thrust_N);
    for (int k = 0; k < 3; ++k) point[k] += max * internal::to_mpq(columns(k, i));
  }
  std::vector<Triple> step(live.size());
  for (std::size_t j = 0; j < live.size(); ++j) {
    const int i = live[j];
    const mpq_class low(layout.thrusters[i].min_thrust_N);
    const mpq_class width = mpq_class(layout.thrusters[i].max_thrust_N) - low;
    for (int k = 0; k < 3; ++k) {
      const mpq_class c = internal::to_mpq(columns(k, i));
      point[k] += low * c;
      step[j][k] = width * c;
    }
  }
  std::vector<Triple> corners;
  const uint64_t count = uint64_t{1} << live.size();
  corners.reserve(count);
  uint64_t gray = 0;
  corners.push_back(point);
  for (uint64_t k = 1; k < count; ++k) {
    const int bit = __builtin_ctzll(k);
    const bool up = !((gray >> bit) & 1);
    gray ^= uint64_t{1} << bit;
    for (int c = 0; c < 3; ++c) point[c] += up ? step[bit][c] : -step[bit][c];
    corners.push_back(point);
  }
  return corners;
}

std::set<Triple> HullVertices(const std::vector<Triple>& corners, int dimension,
                              const IntegerVector& plane_normal) {
  std::set<Triple> unique(corners.begin(), corners.end());
  if (dimension == 0) return unique;
  if (dimension == 1) {
    // The extreme points along the segment (lexicographic order is monotone along a line).
    return {*unique.begin(), *unique.rbegin()};
  }
  if (dimension == 2) {
    // Project onto the two coordinates that the plane normal's largest component leaves out.
    int drop = 0;
    for (int k = 1; k < 3; ++k) {
      if (abs(plane_normal[k]) > abs(plane_normal[drop])) drop = k;
    }
    const int a = drop == 0 ? 1 : 0, b = drop == 2 ? 1 : 2;
    using Point2 = Kernel::Point_2;
    std::vector<Point2> projected;
    std::map<std::pair<mpq_class, mpq_class>, Triple> lift;
    for (const Triple& t : unique) {
      projected.emplace_back(ToFt(t[a]), ToFt(t[b]));
      lift[{t[a], t[b]}] = t;
    }
    std::vector<Point2> hull;
    CGAL::convex_hull_2(projected.begin(), projected.end(), std::back_inserter(hull));
    std::set<Triple> out;
    for (const Point2& p : hull)
      out.insert(lift.at({ToMpq(CGAL::exact(p.x())), ToMpq(CGAL::exact(p.y()))}));
    return out;
  }
  std::vector<Point> points;
  points.reserve(unique.size());
  for (const Triple& t : unique) points.push_back(ToPoint(t));
  Mesh hull;
  CGAL::convex_hull_3(points.begin(), points.end(), hull);
  // convex_hull_3 keeps no point in the interior of a face or edge of the hull: every hull
  // vertex is a vertex of the polytope.
  std::set<Triple> out;
  for (Mesh::Vertex_index v : hull.vertices()) out.insert(FromPoint(hull.point(v)));
  return out;
}

}  // namespace

int corner_hull_vertex_count(const Layout& layout, const AttainableSetOptions& options,
                             bool exact) {
  if (exact) {
    const internal::RationalMatrix columns = internal::exact_effectiveness(layout, options.space);
    std::vector<int> live;
    for (int i = 0; i < layout.size(); ++i) {
      if (std::find(options.failed.begin(), options.failed.end(), i) == options.failed.end()) {
        live.push_back(i);
      }
    }
    if (live.size() > 24) throw std::invalid_argument("corner_hull_vertex_count: n > 24");
    std::vector<Point> points;
    for (const Triple& t : Corners(columns, layout, live)) points.push_back(ToPoint(t));
    Mesh hull;
    CGAL::convex_hull_3(points.begin(), points.end(), hull);
    return static_cast<int>(hull.number_of_vertices());
  }
  const Eigen::MatrixXd columns = effectiveness_matrix(layout, options.space);
  if (columns.rows() != 3) throw std::invalid_argument("corner_hull_vertex_count: 3-D only");
  std::vector<int> live;
  for (int i = 0; i < layout.size(); ++i) {
    if (std::find(options.failed.begin(), options.failed.end(), i) == options.failed.end()) {
      live.push_back(i);
    }
  }
  if (live.size() > 24) throw std::invalid_argument("corner_hull_vertex_count: n > 24");
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> step;
  for (int i : live) {
    point += layout.thrusters[i].min_thrust_N * columns.col(i);
    step.push_back((layout.thrusters[i].max_thrust_N - layout.thrusters[i].min_thrust_N) *
                   columns.col(i));
  }
  const uint64_t count = uint64_t{1} << live.size();
  std::vector<Eigen::Vector3d> points;
  points.reserve(count);
  points.push_back(point);
  uint64_t gray = 0;
  for (uint64_t k = 1; k < count; ++k) {
    const int bit = __builtin_ctzll(k);
    const bool up = !((gray >> bit) & 1);
    gray ^= uint64_t{1} << bit;
    point += up ? step[bit] : Eigen::Vector3d(-step[bit]);
    points.push_back(point);
  }
  return static_cast<int>(internal::fast_convex_hull(points).vertices.size());
}

PolytopeCheck check_attainable_set(const Layout& layout, const AttainableSetOptions& options,
                                   int max_hull_thrusters) {
  const internal::ExactAttainableSet exact = internal::exact_attainable_set(layout, options);
  const internal::IntegerZonotope& z = exact.zonotope;
  PolytopeCheck check;
  const auto fail = [&](const std::string& what) {
    check.message += (check.message.empty() ? "" : "; ") + what;
  };

  std::vector<bool> failed = failure_mask(layout, options.failed);
  for (int i : options.stuck_on) failed.at(i) = true;  // no generator: a shift
  const mpq_class closed_form = internal::closed_form_volume(exact.columns, layout, failed);
  check.closed_form_matches = closed_form == exact.volume;
  if (!check.closed_form_matches) {
    fail("closed-form volume " + closed_form.get_str() + " != " + exact.volume.get_str());
  }
  if (z.dimension != 3) return check;

  std::vector<Triple> vertices;
  for (const IntegerVector& v : exact.vertices) vertices.push_back(Scaled(v, z.scale));

  if (exact.dimension == 3 && options.vertices) {
    Mesh mesh;
    std::vector<Mesh::Vertex_index> index;
    for (const Triple& v : vertices) index.push_back(mesh.add_vertex(ToPoint(v)));
    bool planar_convex = true;
    for (const internal::ExactFacet& f : exact.facets) {
      std::vector<Mesh::Vertex_index> face;
      for (int v : f.vertices) face.push_back(index[v]);
      const std::size_t k = face.size();
      const Kernel::Vector_3 outward(ToFt(mpq_class(f.normal[0])), ToFt(mpq_class(f.normal[1])),
                                     ToFt(mpq_class(f.normal[2])));
      for (std::size_t t = 3; t < k && planar_convex; ++t) {
        planar_convex = CGAL::coplanar(mesh.point(face[0]), mesh.point(face[1]),
                                       mesh.point(face[2]), mesh.point(face[t]));
      }
      // Every turn strictly counter-clockwise seen from outside: convex, no vertex inside an edge.
      for (std::size_t j = 0; j < k && planar_convex; ++j) {
        const Point& p = mesh.point(face[j]);
        const Point& q = mesh.point(face[(j + 1) % k]);
        const Point& r = mesh.point(face[(j + 2) % k]);
        planar_convex = CGAL::orientation(p, q, r, p + outward) == CGAL::POSITIVE;
      }
      // The facet enters the mesh as a fan of triangles (valid for the convex polygon checked
      // just above): PMP::volume needs triangles, and a fan needs no triangulation package.
      bool fits = true;
      for (std::size_t t = 1; t + 1 < k && fits; ++t) {
        fits = mesh.add_face(face[0], face[t], face[t + 1]) != Mesh::null_face();
      }
      if (!fits) {
        fail("a facet polygon does not fit the mesh (non-manifold)");
        break;
      }
    }
    check.facets_planar_convex = planar_convex;
    if (!planar_convex) fail("a facet polygon is not planar and convex");
    check.mesh_closed = CGAL::is_closed(mesh);
    if (!*check.mesh_closed) fail("facet polygons do not close");
    if (*check.mesh_closed) {
      const mpq_class volume = ToMpq(CGAL::exact(CGAL::Polygon_mesh_processing::volume(mesh)));
      check.mesh_volume_matches = volume == exact.volume;
      if (!*check.mesh_volume_matches) {
        fail("CGAL mesh volume " + volume.get_str() + " != " + exact.volume.get_str());
      }
    }
  }

  std::vector<int> live;
  for (int i = 0; i < layout.size(); ++i) {
    if (!failed[i]) live.push_back(i);
  }
  if (static_cast<int>(live.size()) <= max_hull_thrusters && options.vertices) {
    IntegerVector plane_normal(3, 0);
    if (exact.dimension == 2) {
      plane_normal = internal::normal_of({&z.direction[0], &z.direction[1]}, 3);
    }
    const std::set<Triple> hull = HullVertices(
        Corners(exact.columns, layout, live, options.stuck_on), exact.dimension, plane_normal);
    const std::set<Triple> ours(vertices.begin(), vertices.end());
    check.hull_vertices = static_cast<int>(hull.size());
    check.hull_matches = hull == ours && ours.size() == vertices.size();
    if (!*check.hull_matches) {
      fail("hull of corner images has " + std::to_string(hull.size()) + " vertices, zonotope " +
           std::to_string(vertices.size()));
    }
  }
  return check;
}

namespace {

std::string CompareSets(const AttainableSet& x, const AttainableSet& y) {
  const auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  if (x.space != y.space || x.ambient_dimension != y.ambient_dimension ||
      x.dimension != y.dimension || x.generators != y.generators || x.failed != y.failed ||
      !same_bits(x.force_scale_m, y.force_scale_m)) {
    return "header (space, dimensions, generators, failed)";
  }
  if (!same_bits(x.volume, y.volume)) return "volume";
  if (!same_bits(x.measure, y.measure)) return "measure";
  if (x.origin_interior != y.origin_interior) return "origin_interior";
  if (!same_bits(x.inscribed_radius, y.inscribed_radius)) return "inscribed_radius";
  if (x.sphere_radius != y.sphere_radius || x.sphere_covered != y.sphere_covered) return "sphere";
  if (x.vertices.rows() != y.vertices.rows() || x.vertices.cols() != y.vertices.cols()) {
    return "vertex count";
  }
  for (Eigen::Index k = 0; k < x.vertices.size(); ++k) {
    if (!same_bits(x.vertices.data()[k], y.vertices.data()[k])) {
      return "vertex " + std::to_string(k / x.vertices.rows());
    }
  }
  if (x.facets.size() != y.facets.size()) return "facet count";
  const auto same_ids = [](std::span<const int> a, std::span<const int> b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  };
  for (std::size_t k = 0; k < x.facets.size(); ++k) {
    const AttainableFacet a = x.facets[k];
    const AttainableFacet b = y.facets[k];
    const std::string where = "facet " + std::to_string(k) + " ";
    if (a.normal.size() != b.normal.size()) return where + "normal size";
    for (Eigen::Index r = 0; r < a.normal.size(); ++r) {
      if (!same_bits(a.normal[r], b.normal[r])) return where + "normal";
    }
    if (!same_bits(a.offset, b.offset)) return where + "offset";
    if (!same_ids(a.at_max, b.at_max)) return where + "at_max";
    if (!same_ids(a.at_min, b.at_min)) return where + "at_min";
    if (!same_ids(a.free, b.free)) return where + "free";
    if (!same_ids(a.vertices, b.vertices)) return where + "vertices";
  }
  return "";
}

}  // namespace

AttainableSet gmp_attainable_set(const Layout& layout, const AttainableSetOptions& options) {
  return internal::exact_attainable_set(layout, options).result;
}

FastPathCheck check_fast_attainable_set(const Layout& layout, const AttainableSetOptions& options) {
  FastPathCheck check;
  AttainableSet fast;
  check.taken = internal::fast_attainable_set(layout, options, fast, &check.limbs);
  const AttainableSet exact = internal::exact_attainable_set(layout, options).result;
  if (check.taken) {
    check.difference = CompareSets(fast, exact);
  } else {
    check.difference = CompareSets(attainable_set(layout, options), exact);
  }
  check.identical = check.difference.empty();
  return check;
}

namespace internal {

ExactHull exact_convex_hull(const std::vector<RationalPoint>& points) {
  ExactHull out;
  std::vector<Point> input;
  input.reserve(points.size());
  for (const RationalPoint& p : points) input.push_back(ToPoint(p));
  Mesh hull;
  CGAL::convex_hull_3(input.begin(), input.end(), hull);
  if (hull.number_of_faces() == 0) return out;
  std::map<Mesh::Vertex_index, int> index;
  for (Mesh::Vertex_index v : hull.vertices()) {
    index[v] = static_cast<int>(out.vertices.size());
    out.vertices.push_back(FromPoint(hull.point(v)));
  }
  for (Mesh::Face_index f : hull.faces()) {
    std::array<int, 3> face{};
    int k = 0;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(hull.halfedge(f), hull)) {
      if (k < 3) face[k] = index.at(v);
      ++k;
    }
    if (k != 3) throw std::logic_error("exact_convex_hull: a face that is not a triangle");
    out.faces.push_back(face);
  }
  return out;
}

}  // namespace internal

}  // namespace thrustspace::geom
