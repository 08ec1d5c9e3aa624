// The d-dimensional half-space intersection volume (geom/halfspace_volume.h): a translation unit of
// its own, as CGAL's d-dimensional triangulation is slow to compile.
#include <CGAL/Epick_d.h>
#include <CGAL/Mpzf.h>
#include <CGAL/Triangulation.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <unordered_map>
#include <vector>

#include "geom/halfspace_volume.h"

namespace thrustspace::geom {
namespace {

using Kernel = CGAL::Epick_d<CGAL::Dynamic_dimension_tag>;
using Triangulation = CGAL::Triangulation<Kernel>;
using Point = Kernel::Point_d;

Point ToPoint(const Eigen::VectorXd& x) {
  return Point(static_cast<int>(x.size()), x.data(), x.data() + x.size());
}

Triangulation Triangulate(const std::vector<Eigen::VectorXd>& points, int d) {
  std::vector<Point> cgal;
  cgal.reserve(points.size());
  for (const Eigen::VectorXd& p : points) cgal.push_back(ToPoint(p));
  Triangulation t(d);
  t.insert(cgal.begin(), cgal.end());
  return t;
}

Eigen::VectorXd Coordinates(const Point& p, int d) {
  Eigen::VectorXd x(d);
  for (int i = 0; i < d; ++i) x[i] = p[i];
  return x;
}

// The exact determinant of a d x d matrix of doubles (d <= 8): Laplace expansion along the
// rows, with the minors on every set of leading columns kept (d 2^(d-1) products), in CGAL's
// Mpzf (exact products and sums of doubles, no division, no gcd).
CGAL::Mpzf Determinant(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  const int d = static_cast<int>(m.rows());
  // minor[mask]: the determinant of the first popcount(mask) rows on the columns in mask.
  std::vector<CGAL::Mpzf> minor(std::size_t{1} << d, CGAL::Mpzf(0));
  minor[0] = CGAL::Mpzf(1);
  for (unsigned mask = 1; mask < (1u << d); ++mask) {
    const int row = __builtin_popcount(mask) - 1;
    CGAL::Mpzf sum(0);
    int sign = 1;  // columns of mask in increasing order, alternating from +
    for (int j = d - 1; j >= 0; --j) {
      if (!(mask & (1u << j))) continue;
      if (m(row, j) != 0.0 && minor[mask ^ (1u << j)].sign() != CGAL::ZERO) {
        const CGAL::Mpzf term = CGAL::Mpzf(m(row, j)) * minor[mask ^ (1u << j)];
        sum = sign > 0 ? sum + term : sum - term;
      }
      sign = -sign;
    }
    minor[mask] = sum;
  }
  return minor[(1u << d) - 1];
}

// The solution of q x = 1 (q: d x d doubles) by Cramer's rule on exact determinants, each
// coordinate then one rounded division; nullopt when q is singular exactly.
std::optional<Eigen::VectorXd> SolveForOnes(const Eigen::MatrixXd& q) {
  const int d = static_cast<int>(q.rows());
  const CGAL::Mpzf det = Determinant(q);
  if (det.sign() == CGAL::ZERO) return std::nullopt;
  const double denominator = det.to_double();
  Eigen::VectorXd x(d);
  Eigen::MatrixXd replaced = q;
  for (int i = 0; i < d; ++i) {
    replaced.col(i).setOnes();
    x[i] = Determinant(replaced).to_double() / denominator;
    replaced.col(i) = q.col(i);
  }
  return x;
}

}  // namespace

double halfspace_intersection_volume_d(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                       const Eigen::Ref<const Eigen::VectorXd>& b) {
  const int d = static_cast<int>(a.cols());
  const int k = static_cast<int>(a.rows());
  if (d < 2 || k <= d || !(b.array() > 0.0).all()) return -1.0;
  std::vector<Eigen::VectorXd> dual;
  dual.reserve(static_cast<std::size_t>(k));
  {
    // Planes repeated up to the last bits (the same bound computed two ways) would only add
    // slivers to the dual hull: one dual point per 1e-12 grid cell of the dual's size.
    double dual_size = 0.0;
    for (int i = 0; i < k; ++i) {
      dual_size = std::max(dual_size, a.row(i).cwiseAbs().maxCoeff() / b[i]);
    }
    if (!(dual_size > 0.0) || !std::isfinite(dual_size)) return -1.0;
    const double dual_grid = 1e-12 * dual_size;
    std::map<std::vector<long long>, Eigen::VectorXd> cells;
    for (int i = 0; i < k; ++i) {
      const Eigen::VectorXd q = a.row(i).transpose() / b[i];
      std::vector<long long> key(static_cast<std::size_t>(d));
      for (int j = 0; j < d; ++j) key[static_cast<std::size_t>(j)] = std::llround(q[j] / dual_grid);
      cells.emplace(key, q);
    }
    for (const auto& [key, q] : cells) dual.push_back(q);
  }
  const Triangulation dual_hull = Triangulate(dual, d);
  if (dual_hull.current_dimension() < d) return -1.0;  // the dual is flat: unbounded
  // Bounded exactly when the origin is strictly inside the dual hull.
  Triangulation::Locate_type where;
  Triangulation::Face face(d);
  Triangulation::Facet facet;
  dual_hull.locate(ToPoint(Eigen::VectorXd::Zero(d)), where, face, facet);
  if (where == Triangulation::OUTSIDE_CONVEX_HULL || where == Triangulation::OUTSIDE_AFFINE_HULL) {
    return -1.0;
  }
  // Each facet of the dual hull (a full cell's face opposite the infinite vertex) is a vertex x
  // of the polytope, with q . x = 1 for its points q; each dual hull vertex q is a facet of the
  // polytope, holding the vertices of the dual facets around q.
  std::vector<Eigen::VectorXd> vertices;
  std::vector<std::vector<int>> around;  // per dual facet: its dual points (indices)
  std::unordered_map<const void*, int> dual_index;
  std::vector<Eigen::VectorXd> dual_points;  // by that index
  for (auto c = dual_hull.full_cells_begin(); c != dual_hull.full_cells_end(); ++c) {
    if (!dual_hull.is_infinite(c)) continue;
    const int at = c->index(dual_hull.infinite_vertex());
    Eigen::MatrixXd q(d, d);
    std::vector<int> points;
    for (int i = 0, row = 0; i <= d; ++i) {
      if (i == at) continue;
      const auto v = c->vertex(i);
      q.row(row++) = Coordinates(v->point(), d).transpose();
      const auto [entry, added] = dual_index.emplace(&*v, static_cast<int>(dual_index.size()));
      if (added) dual_points.push_back(Coordinates(v->point(), d));
      points.push_back(entry->second);
    }
    // Solved exactly: a near-flat cell (planes meeting in more than d at a vertex, perturbed in
    // the last bits) is ill-conditioned in floating point, yet its vertex is a true vertex of
    // the given half-spaces. Singular exactly: a hull facet through the origin, unbounded.
    const std::optional<Eigen::VectorXd> x = SolveForOnes(q);
    if (!x) return -1.0;
    vertices.push_back(*x);
    around.push_back(std::move(points));
  }
  // A vertex where more than d planes meet comes once per simplex of its (split) dual facet, in
  // copies that differ in the last bits: merge them on a 1e-9 grid, keeping the smallest.
  double size = 0.0;
  for (const Eigen::VectorXd& v : vertices) size = std::max(size, v.cwiseAbs().maxCoeff());
  if (!(size > 0.0) || !std::isfinite(size)) return -1.0;
  const double grid = 1e-9 * size;
  std::map<std::vector<long long>, int> clusters;
  std::vector<Eigen::VectorXd> merged;
  std::vector<int> merged_of(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Eigen::VectorXd& v = vertices[i];
    std::vector<long long> key(static_cast<std::size_t>(d));
    for (int j = 0; j < d; ++j) key[static_cast<std::size_t>(j)] = std::llround(v[j] / grid);
    const auto [it, added] = clusters.emplace(key, static_cast<int>(merged.size()));
    if (added) {
      merged.push_back(v);
    } else if (std::lexicographical_compare(v.data(), v.data() + d, merged[it->second].data(),
                                            merged[it->second].data() + d)) {
      merged[it->second] = v;
    }
    merged_of[i] = it->second;
  }
  // The polytope is the union of the pyramids from the origin over its facets, their simplices'
  // determinants summed exactly: small triangulations (a facet holds tens of vertices), where
  // one of all the vertices grows without bound in six dimensions.
  std::vector<std::set<int>> facet_vertices(dual_index.size());
  for (std::size_t i = 0; i < around.size(); ++i) {
    for (int q : around[i]) facet_vertices[static_cast<std::size_t>(q)].insert(merged_of[i]);
  }
  // d! times the volume: each simplex (the origin and d vertices, rows in vertex order, so the
  // rounding does not depend on the order the triangulation lists them) by a pivoted elimination
  // in doubles (relative error ~1e-15 per simplex), the sum accumulated exactly (Mpzf adds
  // doubles without rounding), so the total does not depend on the order they come in.
  CGAL::Mpzf sum(0);
  Eigen::MatrixXd m(d, d);
  std::vector<int> cell(static_cast<std::size_t>(d));
  const auto add_simplex = [&](std::vector<int>& ids) {
    std::sort(ids.begin(), ids.end());
    for (int i = 0; i < d; ++i) m.row(i) = merged[static_cast<std::size_t>(ids[i])].transpose();
    double det = 1.0;
    for (int c = 0; c < d; ++c) {
      int pivot = c;
      for (int r = c + 1; r < d; ++r) {
        if (std::abs(m(r, c)) > std::abs(m(pivot, c))) pivot = r;
      }
      if (m(pivot, c) == 0.0) return;
      if (pivot != c) m.row(pivot).swap(m.row(c));
      det *= m(c, c);
      for (int r = c + 1; r < d; ++r) {
        const double f = m(r, c) / m(c, c);
        for (int k = c + 1; k < d; ++k) m(r, k) -= f * m(c, k);
      }
    }
    sum = sum + CGAL::Mpzf(std::abs(det));
  };
  // Each facet is triangulated in its own d - 1 coordinates (the hyperplane q . x = 1 projected
  // along the axis q leans on most: an affine bijection), where its points are in general
  // position; each of those simplices with the origin is a simplex of the pyramid.
  for (std::size_t f = 0; f < facet_vertices.size(); ++f) {
    const std::set<int>& facet = facet_vertices[f];
    if (facet.size() < static_cast<std::size_t>(d)) continue;  // lower-dimensional: no volume
    std::vector<int> ids(facet.begin(), facet.end());
    if (ids.size() == static_cast<std::size_t>(d)) {
      add_simplex(ids);
      continue;
    }
    int axis = 0;
    dual_points[f].cwiseAbs().maxCoeff(&axis);
    std::vector<Eigen::VectorXd> projected;
    projected.reserve(ids.size());
    for (int v : ids) {
      const Eigen::VectorXd& x = merged[static_cast<std::size_t>(v)];
      Eigen::VectorXd y(d - 1);
      for (int j = 0, r = 0; j < d; ++j) {
        if (j != axis) y[r++] = x[j];
      }
      projected.push_back(y);
    }
    // Jiggled by 1e-10 of the size (a fixed seed per facet): a facet's points are as degenerate
    // as the polytope (a cube's square faces), where the triangulation's filtered predicates
    // fall back to exact arithmetic at every step. The simplices it finds are then used on the
    // unmoved points: a triangulation of the jiggled points is one of the points themselves but
    // for slivers of volume O(1e-10), inside the 1e-9 that vertices are merged at.
    std::mt19937_64 jiggle(0x5eed + f);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::vector<Point> cgal;
    for (Eigen::VectorXd y : projected) {
      for (int j = 0; j < d - 1; ++j) y[j] += 1e-10 * size * unit(jiggle);
      cgal.push_back(ToPoint(y));
    }
    Triangulation face(d - 1);
    std::map<const void*, int> vertex_id;
    for (std::size_t i = 0; i < cgal.size(); ++i) {
      const auto h = face.insert(cgal[i]);
      vertex_id.emplace(&*h, ids[i]);
    }
    if (face.current_dimension() < d - 1) continue;
    for (auto c = face.finite_full_cells_begin(); c != face.finite_full_cells_end(); ++c) {
      for (int i = 0; i < d; ++i) {
        cell[static_cast<std::size_t>(i)] = vertex_id.at(&*c->vertex(i));
      }
      add_simplex(cell);
    }
  }
  double factorial = 1.0;
  for (int i = 2; i <= d; ++i) factorial *= i;
  return sum.to_double() / factorial;
}

}  // namespace thrustspace::geom
