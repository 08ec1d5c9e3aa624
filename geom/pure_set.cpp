#include "geom/pure_set.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "geom/audit.h"
#include "geom/input_error.h"
#include "geom/internal/exact_attainable_set.h"
#include "geom/internal/exact_polytope3.h"

namespace thrustspace::geom {
namespace {

using internal::RationalPoint;

// An empty slice: no dimension, and a required sphere is not covered.
void MarkEmpty(PureSet& out) {
  out.status = PureStatus::kEmpty;
  out.dimension = -1;
  if (out.sphere_radius) out.sphere_covered = false;
}

void CheckSphere(const Layout& layout, const PureSetOptions& options) {
  if (options.sphere_radius) {
    require(std::isfinite(*options.sphere_radius) && *options.sphere_radius > 0.0, layout.source,
            "PureSetOptions::sphere_radius", "a radius > 0", *options.sphere_radius);
  }
}

// a . x for rationals.
mpq_class Dot(const RationalPoint& a, const RationalPoint& x) {
  return a[0] * x[0] + a[1] * x[1] + a[2] * x[2];
}

// The point y with p_i . y = 1 for the three dual points of a hull face (Cramer's rule).
RationalPoint DualVertex(const RationalPoint& p, const RationalPoint& q, const RationalPoint& r) {
  const auto det = [](const RationalPoint& a, const RationalPoint& b,
                      const RationalPoint& c) -> mpq_class {
    return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
           a[2] * (b[0] * c[1] - b[1] * c[0]);
  };
  const mpq_class d = det(p, q, r);
  RationalPoint y;
  for (int k = 0; k < 3; ++k) {
    RationalPoint pk = p, qk = q, rk = r;
    pk[k] = 1;
    qk[k] = 1;
    rk[k] = 1;
    y[k] = det(pk, qk, rk) / d;
  }
  return y;
}

// One half-space a . x <= b of the slice, a scaled to a primitive integer vector so that the same
// half-space from several facets of W is one key.
struct HalfSpace {
  RationalPoint a;
  mpq_class b;
};

HalfSpace Normalised(const RationalPoint& a, const mpq_class& b) {
  // a is integer here (facet normals of W are); divide by the gcd of its entries.
  mpz_class g = 0;
  for (int k = 0; k < 3; ++k) {
    mpz_class v = a[k].get_num();
    mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), v.get_mpz_t());
  }
  HalfSpace h{a, b};
  for (int k = 0; k < 3; ++k) h.a[k] /= g;
  h.b /= g;
  return h;
}

mpq_class Det(const RationalPoint& a, const RationalPoint& b, const RationalPoint& c) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}

RationalPoint Minus(const RationalPoint& a, const RationalPoint& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

RationalPoint Cross(const RationalPoint& a, const RationalPoint& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

bool IsZero(const RationalPoint& a) { return sgn(a[0]) == 0 && sgn(a[1]) == 0 && sgn(a[2]) == 0; }

// The positive multiple of a non-zero rational vector that is a primitive integer vector: one
// key per direction.
RationalPoint Primitive(const RationalPoint& a) {
  mpz_class l = 1, g = 0;
  for (int k = 0; k < 3; ++k) mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), a[k].get_den_mpz_t());
  RationalPoint out;
  for (int k = 0; k < 3; ++k) {
    out[k] = a[k] * l;
    mpz_class v = out[k].get_num();
    mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), v.get_mpz_t());
  }
  for (int k = 0; k < 3; ++k) out[k] /= g;
  return out;
}

// The 3-D polytope conv(points) (full-dimensional) into `out`: vertices, boundary triangles, the
// exact volume, its facets (coplanar triangles merged) and the exact inscribed ball about 0.
void FromVertices(const std::vector<RationalPoint>& points, PureSet& out) {
  const internal::ExactHull hull = internal::exact_convex_hull(points);
  if (hull.faces.empty()) throw std::logic_error("pure_set: a full slice with a flat hull");
  RationalPoint inside = {0, 0, 0};  // the vertex centroid
  for (const RationalPoint& v : hull.vertices) {
    for (int k = 0; k < 3; ++k) inside[k] += v[k];
  }
  for (int k = 0; k < 3; ++k) inside[k] /= static_cast<long>(hull.vertices.size());
  mpq_class six_volume = 0;
  std::map<RationalPoint, mpq_class> facets;  // primitive outward normal -> n . x on the facet
  std::map<RationalPoint, std::set<std::pair<int, int>>> boundary;  // normal -> edges a -> b
  for (const std::array<int, 3>& t : hull.faces) {
    const RationalPoint& v0 = hull.vertices[t[0]];
    const RationalPoint e1 = Minus(hull.vertices[t[1]], v0), e2 = Minus(hull.vertices[t[2]], v0);
    six_volume += Det(Minus(v0, inside), e1, e2);
    const RationalPoint n = Primitive(Cross(e1, e2));
    facets.emplace(n, Dot(n, v0));
    // The facet's polygon is the boundary of its coplanar triangles: an inner edge comes once
    // each way and cancels.
    std::set<std::pair<int, int>>& edges = boundary[n];
    for (int j = 0; j < 3; ++j) {
      const int a = t[j], b = t[(j + 1) % 3];
      if (!edges.erase({b, a})) edges.insert({a, b});
    }
  }
  out.status = PureStatus::kFull;
  out.dimension = 3;
  out.volume = internal::to_double(mpq_class(six_volume / 6));
  out.measure = out.volume;
  out.vertices.resize(3, static_cast<Eigen::Index>(hull.vertices.size()));
  for (std::size_t v = 0; v < hull.vertices.size(); ++v) {
    for (int k = 0; k < 3; ++k) {
      out.vertices(k, static_cast<Eigen::Index>(v)) = internal::to_double(hull.vertices[v][k]);
    }
  }
  out.triangles = hull.faces;
  out.facets = static_cast<int>(facets.size());
  out.facet_normals.resize(3, out.facets);
  out.facet_offsets.resize(out.facets);
  out.origin_interior = true;
  mpq_class best = -1;  // min offset^2 / |n|^2
  int f = 0;
  for (const auto& [n, offset] : facets) {
    std::map<int, int> next;  // a convex polygon's boundary: one edge out of each vertex
    for (const auto& [a, b] : boundary.at(n)) next[a] = b;
    std::vector<int> polygon{next.begin()->first};
    while (polygon.size() < next.size()) polygon.push_back(next.at(polygon.back()));
    out.facet_polygons.push_back(std::move(polygon));
    const mpq_class nn = Dot(n, n);
    const double norm = std::sqrt(internal::to_double(nn));
    for (int j = 0; j < 3; ++j) out.facet_normals(j, f) = internal::to_double(n[j]) / norm;
    out.facet_offsets[f] = internal::to_double(offset) / norm;
    out.origin_interior = out.origin_interior && sgn(offset) > 0;
    const mpq_class r2 = offset * offset / nn;
    if (sgn(best) < 0 || r2 < best) best = r2;
    ++f;
  }
  out.inscribed_radius = out.origin_interior ? std::sqrt(internal::to_double(best)) : 0.0;
  if (out.sphere_radius) {
    const mpq_class s(*out.sphere_radius);
    out.sphere_covered = out.origin_interior && s * s <= best;
  }
}

// The convex hull of coplanar points (the plane's normal `normal`), counter-clockwise about it,
// without points on edges: Andrew's monotone chain on two coordinates, exactly.
std::vector<RationalPoint> Hull2(std::vector<RationalPoint> points, const RationalPoint& normal) {
  int drop = 0;
  for (int k = 1; k < 3; ++k) {
    if (abs(normal[k]) > abs(normal[drop])) drop = k;
  }
  const int i = (drop + 1) % 3, j = (drop + 2) % 3;  // e_i x e_j = e_drop
  const bool flip = sgn(normal[drop]) < 0;
  std::sort(points.begin(), points.end(), [&](const RationalPoint& a, const RationalPoint& b) {
    return a[i] < b[i] || (a[i] == b[i] && a[j] < b[j]);
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  const auto turn = [&](const RationalPoint& o, const RationalPoint& a, const RationalPoint& b) {
    return sgn(mpq_class((a[i] - o[i]) * (b[j] - o[j]) - (a[j] - o[j]) * (b[i] - o[i])));
  };
  std::vector<RationalPoint> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t n = 0; n < points.size(); ++n) {
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], points[n]) <= 0) --k;
    hull[k++] = points[n];
  }
  for (std::size_t n = points.size() - 1, lower = k + 1; n-- > 0;) {
    while (k >= lower && turn(hull[k - 2], hull[k - 1], points[n]) <= 0) --k;
    hull[k++] = points[n];
  }
  hull.resize(k - 1);
  if (flip) std::reverse(hull.begin(), hull.end());
  return hull;
}

// A flat slice in its affine hull, spanned by the affinely independent p (1 to 3 points): the
// point, the segment between the supports along its direction, or the polygon found as in 3-D,
// asking each edge's outward normal in the plane until none reaches beyond.
template <class Support>
void Flat(const std::vector<RationalPoint>& p, const Support& support, PureSet& out) {
  out.status = PureStatus::kFlat;
  out.dimension = static_cast<int>(p.size()) - 1;
  if (out.sphere_radius) out.sphere_covered = false;
  std::vector<RationalPoint> polygon;
  if (p.size() == 1) {
    polygon = p;
  } else if (p.size() == 2) {
    const RationalPoint d = Minus(p[1], p[0]);
    const RationalPoint a = *support(d), b = *support({-d[0], -d[1], -d[2]});
    polygon = {b, a};
    const RationalPoint e = Minus(a, b);
    out.measure = std::sqrt(internal::to_double(Dot(e, e)));
  } else {
    const RationalPoint normal = Cross(Minus(p[1], p[0]), Minus(p[2], p[0]));
    std::vector<RationalPoint> points = p;
    std::set<RationalPoint> confirmed;
    for (;;) {
      polygon = Hull2(points, normal);
      points = polygon;
      bool grew = false;
      for (std::size_t k = 0; k < polygon.size(); ++k) {
        const RationalPoint& a = polygon[k];
        const RationalPoint& b = polygon[(k + 1) % polygon.size()];
        const RationalPoint outward = Primitive(Cross(Minus(b, a), normal));
        if (confirmed.count(outward)) continue;
        const RationalPoint q = *support(outward);
        if (Dot(outward, q) > Dot(outward, a)) {
          points.push_back(q);
          grew = true;
        } else {
          confirmed.insert(outward);
        }
      }
      if (!grew) break;
    }
    // The exact area.
    RationalPoint twice_area = {0, 0, 0};
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
      const RationalPoint c =
          Cross(Minus(polygon[k], polygon[0]), Minus(polygon[k + 1], polygon[0]));
      for (int j = 0; j < 3; ++j) twice_area[j] += c[j];
    }
    out.measure = std::sqrt(internal::to_double(Dot(twice_area, twice_area))) / 2.0;
    const double norm = std::sqrt(internal::to_double(Dot(normal, normal)));
    out.plane_normal =
        Eigen::Vector3d(internal::to_double(normal[0]), internal::to_double(normal[1]),
                        internal::to_double(normal[2])) /
        norm;
  }
  out.vertices.resize(3, static_cast<Eigen::Index>(polygon.size()));
  for (std::size_t v = 0; v < polygon.size(); ++v) {
    for (int k = 0; k < 3; ++k) {
      out.vertices(k, static_cast<Eigen::Index>(v)) = internal::to_double(polygon[v][k]);
    }
  }
}

// The slice as the image of the zero-force (with `target`: the given-force) (zero-torque) commands,
// { keep u : zero u = 0, u in its bounds }, found by exact LPs: extreme points until four are
// affinely independent, then every hull facet's normal asked until no LP reaches beyond a facet
// (each facet then supports the slice, so the hull is the slice). For any rank of W.
void ByProjection(const Layout& layout, const PureSetOptions& options, PureSet& out,
                  const RationalPoint& target = {0, 0, 0}) {
  const internal::RationalMatrix w = internal::exact_effectiveness(layout, Space::kWrench);
  const int n = w.cols;
  const int first = options.kind == PureKind::kTorque ? 3 : 0, other = 3 - first;
  std::vector<mpq_class> keep(3 * static_cast<std::size_t>(n)), zero(keep.size()), lower(n),
      upper(n);
  for (int r = 0; r < 3; ++r) {
    for (int j = 0; j < n; ++j) {
      keep[static_cast<std::size_t>(r) * n + j] = mpq_class(w(first + r, j).mpq());
      zero[static_cast<std::size_t>(r) * n + j] = mpq_class(w(other + r, j).mpq());
    }
  }
  const auto listed = [](const std::vector<int>& list, int j) {
    return std::find(list.begin(), list.end(), j) != list.end();
  };
  for (int j = 0; j < n; ++j) {
    const Thruster& t = layout.thrusters[j];
    if (listed(options.failed, j)) {
      lower[j] = upper[j] = 0.0;
    } else if (listed(options.stuck_on, j)) {
      lower[j] = upper[j] = t.max_thrust_N;  // held open
    } else {
      lower[j] = t.min_thrust_N;
      upper[j] = t.max_thrust_N;
    }
  }
  const auto support = [&](const RationalPoint& c) {
    return internal::slice_support_point(keep, zero, target, lower, upper, c);
  };
  const std::optional<RationalPoint> start = support({0, 0, 0});
  if (!start) {
    MarkEmpty(out);
    return;
  }
  // Affinely independent points p[0..dim]; `free` spans the directions not yet seen to be flat.
  std::vector<RationalPoint> p{*start};
  std::vector<RationalPoint> points{*start};
  const auto complement = [&]() {
    // Directions orthogonal to the affine hull of p (3 - dim of them).
    std::vector<RationalPoint> out_dirs;
    if (p.size() == 1) return std::vector<RationalPoint>{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const RationalPoint d = Minus(p[1], p[0]);
    if (p.size() == 2) {
      RationalPoint u = Cross(d, {1, 0, 0});
      if (IsZero(u)) u = Cross(d, {0, 1, 0});
      return std::vector<RationalPoint>{u, Cross(d, u)};
    }
    return std::vector<RationalPoint>{Cross(d, Minus(p[2], p[0]))};
  };
  while (p.size() < 4) {
    bool grew = false;
    for (const RationalPoint& u : complement()) {
      for (int side : {1, -1}) {
        const RationalPoint c = {side * u[0], side * u[1], side * u[2]};
        const RationalPoint q = *support(c);
        points.push_back(q);
        if (Dot(c, q) != Dot(c, p[0])) {  // off the affine hull of p
          p.push_back(q);
          grew = true;
          break;
        }
      }
      if (grew) break;
    }
    if (!grew) {  // zero width across every direction off the hull: flat
      Flat(p, support, out);
      return;
    }
  }
  std::set<RationalPoint> confirmed;  // facet normals whose support the LP confirmed
  for (;;) {
    const internal::ExactHull hull = internal::exact_convex_hull(points);
    points = hull.vertices;
    bool grew = false;
    for (const std::array<int, 3>& t : hull.faces) {
      const RationalPoint& v0 = hull.vertices[t[0]];
      const RationalPoint normal =
          Primitive(Cross(Minus(hull.vertices[t[1]], v0), Minus(hull.vertices[t[2]], v0)));
      if (confirmed.count(normal)) continue;
      const RationalPoint q = *support(normal);
      if (Dot(normal, q) > Dot(normal, v0)) {
        points.push_back(q);
        grew = true;
      } else {
        confirmed.insert(normal);
      }
    }
    if (!grew) break;
  }
  FromVertices(points, out);
}

enum class Found { kFull, kEmpty, kFlat };

// The polytope { x : a . x <= b for each (a, b) in `half_spaces` } into `out` when it has an
// interior (kFull); kEmpty (status set) when the half-spaces share no point; kFlat (nothing set)
// when they meet in a flat set only. Duality about a point strictly inside (0 when it is, else the
// LP's deepest point): a facet for each hull vertex of the dual points a / (b - a . x0), a vertex
// for each hull face.
Found FromHalfSpaces(const std::map<RationalPoint, mpq_class>& half_spaces, PureSet& out) {
  std::vector<RationalPoint> a;
  std::vector<mpq_class> b;
  bool origin_inside = true;
  for (const auto& [normal, offset] : half_spaces) {
    a.push_back(normal);
    b.push_back(offset);
    origin_inside = origin_inside && sgn(offset) > 0;
  }
  RationalPoint x0 = {0, 0, 0};
  if (!origin_inside) {
    const std::optional<internal::DeepestPoint> deepest = internal::deepest_point(a, b);
    if (!deepest) throw std::logic_error("pure_set: the deepest-point LP has no solution");
    if (sgn(deepest->t) < 0) {  // no common point (t is free below)
      MarkEmpty(out);
      return Found::kEmpty;
    }
    if (sgn(deepest->t) == 0) return Found::kFlat;
    x0 = deepest->x;
  }
  std::vector<RationalPoint> dual(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    const mpq_class slack = b[k] - Dot(a[k], x0);  // > 0
    for (int j = 0; j < 3; ++j) dual[k][j] = a[k][j] / slack;
  }
  const internal::ExactHull dual_hull = internal::exact_convex_hull(dual);
  std::vector<RationalPoint> primal;
  std::set<RationalPoint> seen;
  for (const std::array<int, 3>& f : dual_hull.faces) {
    RationalPoint y =
        DualVertex(dual_hull.vertices[f[0]], dual_hull.vertices[f[1]], dual_hull.vertices[f[2]]);
    for (int k = 0; k < 3; ++k) y[k] += x0[k];
    if (seen.insert(y).second) primal.push_back(y);
  }
  FromVertices(primal, out);
  return Found::kFull;
}

}  // namespace

const char* pure_kind_name(PureKind kind) { return kind == PureKind::kTorque ? "torque" : "force"; }

PureKind parse_pure_kind(const std::string& text, const std::string& source) {
  if (text == "torque") return PureKind::kTorque;
  if (text == "force") return PureKind::kForce;
  throw InputError(source, "", "\"torque\" or \"force\"", "\"" + text + "\"");
}

const char* pure_status_name(PureStatus status) {
  switch (status) {
    case PureStatus::kFull:
      return "full";
    case PureStatus::kFlat:
      return "flat";
    case PureStatus::kEmpty:
      return "empty";
  }
  return "?";
}

const char* pure_method_name(PureMethod method) {
  return method == PureMethod::kProjection ? "projection" : "facets of W";
}

PureSet pure_set(const Layout& layout, const PureSetOptions& options) {
  CheckSphere(layout, options);
  AttainableSetOptions wrench;
  wrench.space = Space::kWrench;
  wrench.failed = options.failed;
  wrench.stuck_on = options.stuck_on;
  wrench.vertices = false;
  const internal::ExactAttainableSet w = internal::exact_attainable_set(layout, wrench);
  PureSet out;
  out.kind = options.kind;
  out.failed = options.failed;
  std::sort(out.failed.begin(), out.failed.end());
  out.stuck_on = options.stuck_on;
  std::sort(out.stuck_on.begin(), out.stuck_on.end());
  out.wrench_rank = w.dimension;
  out.sphere_radius = options.sphere_radius;
  if (options.method == PureMethod::kFacets) {
    require(w.dimension == 6, layout.source, "PureSetOptions::method",
            "kProjection or kAuto for a flat wrench set (facets need rank 6)", w.dimension);
  }
  if (w.dimension < 6 || options.method == PureMethod::kProjection) {
    // W is flat (its facets do not describe it), or asked: project the zero-force commands.
    out.method = PureMethod::kProjection;
    ByProjection(layout, options, out);
    return out;
  }
  out.method = PureMethod::kFacets;
  out.wrench_facets = static_cast<int>(w.facets.size());
  // The slice's half-spaces: the kept coordinates of each facet normal; the facet plane is
  // n . x = support / (2 D).
  const int first = options.kind == PureKind::kTorque ? 3 : 0;
  const mpq_class two_d(2 * w.zonotope.scale);
  std::map<RationalPoint, mpq_class> tightest;  // primitive normal -> smallest offset
  for (const internal::ExactFacet& f : w.facets) {
    RationalPoint a;
    for (int k = 0; k < 3; ++k) a[k] = mpq_class(f.normal[first + k]);
    const mpq_class b = mpq_class(f.support) / two_d;
    if (sgn(a[0]) == 0 && sgn(a[1]) == 0 && sgn(a[2]) == 0) {
      if (sgn(b) < 0) {  // 0 <= b fails: no point of W has zero force (torque)
        MarkEmpty(out);
        return out;
      }
      continue;
    }
    const HalfSpace h = Normalised(a, b);
    auto [it, fresh] = tightest.emplace(h.a, h.b);
    if (!fresh && h.b < it->second) it->second = h.b;
  }
  if (FromHalfSpaces(tightest, out) == Found::kFlat) {  // described in its plane, by projection
    out.method = PureMethod::kProjection;
    ByProjection(layout, options, out);
  }
  return out;
}

PureSet pinv_pure_set(const Layout& layout, const PureSetOptions& options) {
  CheckSphere(layout, options);
  const internal::RationalMatrix all = internal::exact_effectiveness(layout, Space::kWrench);
  std::vector<int> live;
  std::vector<mpq_class> stuck(6);  // s: the stuck-on jets' wrench
  for (int j = 0; j < all.cols; ++j) {
    const auto listed = [j](const std::vector<int>& list) {
      return std::find(list.begin(), list.end(), j) != list.end();
    };
    if (listed(options.failed)) continue;
    if (listed(options.stuck_on)) {
      const mpq_class max(layout.thrusters[j].max_thrust_N);
      for (int r = 0; r < 6; ++r) stuck[r] += mpq_class(all(r, j).mpq()) * max;
      continue;
    }
    live.push_back(j);
  }
  const int n = static_cast<int>(live.size());
  std::vector<std::vector<mpq_class>> b(6, std::vector<mpq_class>(n));
  internal::RationalMatrix live_matrix(6, n);
  for (int r = 0; r < 6; ++r) {
    for (int j = 0; j < n; ++j) {
      b[r][j] = mpq_class(all(r, live[j]).mpq());
      live_matrix(r, j) = all(r, live[j]);
    }
  }
  const int rank = internal::rank(live_matrix);
  require(rank == 6, layout.source, "thrusters",
          "live wrench columns of rank 6 for the pseudo-inverse's pure reach (B+ = B^T (B B^T)^-1)",
          rank);
  // M = B B^T, then its inverse by Gauss-Jordan, exactly.
  std::vector<std::vector<mpq_class>> m(6, std::vector<mpq_class>(12));
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      for (int j = 0; j < n; ++j) m[r][c] += b[r][j] * b[c][j];
    }
    m[r][6 + r] = 1;
  }
  for (int col = 0; col < 6; ++col) {
    int pivot = col;
    while (sgn(m[pivot][col]) == 0) ++pivot;  // B B^T is positive definite: a pivot exists
    std::swap(m[pivot], m[col]);
    const mpq_class inverse = 1 / m[col][col];
    for (mpq_class& v : m[col]) v *= inverse;
    for (int r = 0; r < 6; ++r) {
      if (r == col || sgn(m[r][col]) == 0) continue;
      const mpq_class f = m[r][col];
      for (int c = 0; c < 12; ++c) m[r][c] -= f * m[col][c];
    }
  }
  // Row i of B+ restricted to the kept coordinates: u_i = a_i . x for the demand (0, x).
  const int first = options.kind == PureKind::kTorque ? 3 : 0;
  PureSet out;
  out.kind = options.kind;
  out.failed = options.failed;
  std::sort(out.failed.begin(), out.failed.end());
  out.stuck_on = options.stuck_on;
  std::sort(out.stuck_on.begin(), out.stuck_on.end());
  out.wrench_rank = rank;
  out.method = PureMethod::kFacets;
  out.sphere_radius = options.sphere_radius;
  std::map<RationalPoint, mpq_class> tightest;
  for (int i = 0; i < n; ++i) {
    RationalPoint a = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      for (int r = 0; r < 6; ++r) a[k] += b[r][i] * m[r][6 + first + k];
    }
    // u_i = a . x - c_i with c = B+ s: the bounds of a . x shift by c_i.
    mpq_class c = 0;
    for (int r = 0; r < 6; ++r) {
      if (sgn(stuck[r]) == 0) continue;
      for (int q = 0; q < 6; ++q) c += b[q][i] * m[q][6 + r] * stuck[r];
    }
    const Thruster& t = layout.thrusters[live[i]];
    const mpq_class low = mpq_class(t.min_thrust_N) + c, high = mpq_class(t.max_thrust_N) + c;
    if (IsZero(a)) {
      if (sgn(low) > 0 || sgn(high) < 0) {  // u_i = 0 for every pure demand, outside its bounds
        MarkEmpty(out);
        return out;
      }
      continue;
    }
    const RationalPoint p = Primitive(a);
    int k = 0;
    while (sgn(a[k]) == 0) ++k;
    const mpq_class scale = p[k] / a[k];  // > 0
    for (const auto& [normal, offset] :
         {std::pair{p, mpq_class(high * scale)},
          std::pair{RationalPoint{-p[0], -p[1], -p[2]}, mpq_class(-low * scale)}}) {
      auto [it, fresh] = tightest.emplace(normal, offset);
      if (!fresh && offset < it->second) it->second = offset;
    }
  }
  if (FromHalfSpaces(tightest, out) == Found::kFlat) {
    out.status = PureStatus::kFlat;
    out.dimension = -1;  // flat; its dimension is not computed
    if (out.sphere_radius) out.sphere_covered = false;
  }
  return out;
}

namespace {

// The distance from 0 to a full 3-D polytope given by its facets (unit normals, offsets) and
// facet polygons: 0 inside, else the nearest point of the nearest facet polygon.
double DistanceFromOrigin(const PureSet& p) {
  if (p.origin_interior) return 0.0;
  bool inside = true;
  for (int f = 0; f < p.facets; ++f) inside = inside && p.facet_offsets[f] >= 0.0;
  if (inside) return 0.0;  // on the boundary
  double best = HUGE_VAL;
  for (int f = 0; f < p.facets; ++f) {
    if (p.facet_offsets[f] >= 0.0) continue;  // 0 is on the inner side of this facet
    const Eigen::Vector3d n = p.facet_normals.col(f);
    const Eigen::Vector3d foot = p.facet_offsets[f] * n;  // 0 projected onto the plane
    const std::vector<int>& polygon = p.facet_polygons[f];
    bool within = true;
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      const Eigen::Vector3d a = p.vertices.col(polygon[k]);
      const Eigen::Vector3d b = p.vertices.col(polygon[(k + 1) % polygon.size()]);
      within = within && (b - a).cross(foot - a).dot(n) >= 0.0;
      // The nearest point of the edge.
      const Eigen::Vector3d e = b - a;
      const double t = std::clamp(-a.dot(e) / e.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * e).norm());
    }
    if (within) best = std::min(best, std::abs(p.facet_offsets[f]));
  }
  return best;
}

// The distance from 0 to a flat slice: its point, its segment or its polygon (in its plane).
double FlatDistanceFromOrigin(const PureSet& p) {
  const auto segment = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d e = b - a;
    const double t =
        e.squaredNorm() > 0.0 ? std::clamp(-a.dot(e) / e.squaredNorm(), 0.0, 1.0) : 0.0;
    return (a + t * e).norm();
  };
  const Eigen::Index v = p.vertices.cols();
  if (v == 1) return p.vertices.col(0).norm();
  if (v == 2) return segment(p.vertices.col(0), p.vertices.col(1));
  const Eigen::Vector3d n = p.plane_normal;
  const Eigen::Vector3d foot = n.dot(p.vertices.col(0)) * n;
  bool within = true;
  double best = HUGE_VAL;
  for (Eigen::Index k = 0; k < v; ++k) {
    const Eigen::Vector3d a = p.vertices.col(k), b = p.vertices.col((k + 1) % v);
    within = within && (b - a).cross(foot - a).dot(n) >= 0.0;
    best = std::min(best, segment(a, b));
  }
  return within ? foot.norm() : best;
}

}  // namespace

std::vector<double> least_parasitic(const Layout& layout, PureKind kind,
                                    const std::vector<int>& failed, double magnitude,
                                    const std::vector<Eigen::Vector3d>& directions,
                                    const std::vector<int>& stuck_on) {
  require(std::isfinite(magnitude) && magnitude > 0.0, layout.source, "least_parasitic(magnitude)",
          "a magnitude > 0", magnitude);
  AttainableSetOptions wrench;
  wrench.space = Space::kWrench;
  wrench.failed = failed;
  wrench.stuck_on = stuck_on;
  wrench.vertices = false;
  const internal::ExactAttainableSet w = internal::exact_attainable_set(layout, wrench);
  if (w.dimension < 6) {
    // W is flat: each { y : (y, x) in W } by projection (exact LPs), then its distance from 0.
    PureSetOptions other;
    other.kind = kind == PureKind::kTorque ? PureKind::kForce : PureKind::kTorque;
    other.failed = failed;
    other.stuck_on = stuck_on;
    std::vector<double> out;
    for (const Eigen::Vector3d& d : directions) {
      const Eigen::Vector3d target = magnitude * d;
      PureSet q;
      ByProjection(layout, other, q,
                   {mpq_class(target[0]), mpq_class(target[1]), mpq_class(target[2])});
      out.push_back(q.status == PureStatus::kEmpty  ? HUGE_VAL
                    : q.status == PureStatus::kFull ? DistanceFromOrigin(q)
                                                    : FlatDistanceFromOrigin(q));
    }
    return out;
  }
  // Fixing the kept part x = magnitude d leaves { y : n_y . y <= h - n_x . x } for the other part.
  const int fixed = kind == PureKind::kTorque ? 3 : 0, other = 3 - fixed;
  const mpq_class two_d(2 * w.zonotope.scale);
  std::vector<RationalPoint> normal_fixed, normal_other;
  std::vector<mpq_class> offset;
  for (const internal::ExactFacet& f : w.facets) {
    RationalPoint x, y;
    for (int k = 0; k < 3; ++k) {
      x[k] = mpq_class(f.normal[fixed + k]);
      y[k] = mpq_class(f.normal[other + k]);
    }
    normal_fixed.push_back(x);
    normal_other.push_back(y);
    offset.push_back(mpq_class(f.support) / two_d);
  }
  std::vector<double> out;
  out.reserve(directions.size());
  for (const Eigen::Vector3d& d : directions) {
    const Eigen::Vector3d target = magnitude * d;
    const RationalPoint x = {mpq_class(target[0]), mpq_class(target[1]), mpq_class(target[2])};
    std::map<RationalPoint, mpq_class> tightest;
    bool empty = false;
    for (std::size_t k = 0; k < offset.size() && !empty; ++k) {
      const mpq_class b = offset[k] - Dot(normal_fixed[k], x);
      if (IsZero(normal_other[k])) {
        empty = sgn(b) < 0;
        continue;
      }
      const RationalPoint p = Primitive(normal_other[k]);
      int j = 0;
      while (sgn(normal_other[k][j]) == 0) ++j;
      const mpq_class bb = b * (p[j] / normal_other[k][j]);
      auto [it, fresh] = tightest.emplace(p, bb);
      if (!fresh && bb < it->second) it->second = bb;
    }
    if (empty) {
      out.push_back(HUGE_VAL);
      continue;
    }
    PureSet q;
    const Found found = FromHalfSpaces(tightest, q);
    out.push_back(found == Found::kEmpty  ? HUGE_VAL
                  : found == Found::kFlat ? std::numeric_limits<double>::quiet_NaN()
                                          : DistanceFromOrigin(q));
  }
  return out;
}

PureAudit pure_audit(const Layout& layout, const PureAuditOptions& options) {
  const int n = layout.size();
  require(n <= kMaxAuditThrusters, layout.source, "thrusters",
          "at most " + std::to_string(kMaxAuditThrusters) + " thrusters for a failure audit", n);
  require(options.tolerate >= 0 && options.tolerate <= options.max_failures.value_or(n),
          layout.source, "PureAuditOptions::tolerate", "a count in [0, max_failures]",
          options.tolerate);
  PureAudit out;
  out.kind = options.kind;
  out.tolerate = options.tolerate;
  out.sphere_radius = options.sphere_radius;
  const Layout unit = unit_thrust_layout(layout);
  std::vector<uint64_t> subsets = audit_subsets(n, options.max_failures);
  if (options.subset_range) {
    const auto [first, last] = *options.subset_range;
    require(first <= last && last <= subsets.size(), layout.source,
            "PureAuditOptions::subset_range",
            "a range within the " + std::to_string(subsets.size()) + " subsets",
            static_cast<double>(last));
    subsets = std::vector<uint64_t>(subsets.begin() + static_cast<std::ptrdiff_t>(first),
                                    subsets.begin() + static_cast<std::ptrdiff_t>(last));
  }
  double worst_unit_radius = HUGE_VAL;
  bool covered = true;
  uint64_t done = 0;
  for (uint64_t mask : subsets) {
    const int k = __builtin_popcountll(mask);
    if (static_cast<int>(out.rows.size()) <= k) out.rows.resize(k + 1);
    PureFailureRow& row = out.rows[k];
    row.failures = k;
    PureSetOptions o;
    o.kind = options.kind;
    o.failed = mask_indices(mask, n);
    o.sphere_radius = options.sphere_radius;
    o.method = options.method;
    const PureSet set = pure_set(layout, o);
    ++row.subsets;
    row.full += set.status == PureStatus::kFull;
    row.flat += set.status == PureStatus::kFlat;
    row.empty += set.status == PureStatus::kEmpty;
    row.covered += set.sphere_covered.value_or(false);
    if (set.inscribed_radius < row.worst_radius) {
      row.worst_radius = set.inscribed_radius;
      row.worst_radius_mask = mask;
    }
    if (set.volume < row.worst_volume) {
      row.worst_volume = set.volume;
      row.worst_volume_mask = mask;
    }
    if (k <= options.tolerate) {
      if (set.inscribed_radius < out.worst_radius) {
        out.worst_radius = set.inscribed_radius;
        out.worst_mask = mask;
      }
      covered = covered && set.sphere_covered.value_or(false);
      if (options.sphere_radius) {
        PureSetOptions u = o;
        u.sphere_radius.reset();
        worst_unit_radius = std::min(worst_unit_radius, pure_set(unit, u).inscribed_radius);
      }
    }
    if (options.on_subset) options.on_subset(mask, set);
    if (options.on_progress) options.on_progress(++done, subsets.size());
  }
  if (options.sphere_radius) {
    out.sphere_covered = covered;
    out.worst_unit_radius = worst_unit_radius;
    out.required_thrust_N =
        worst_unit_radius > 0.0 ? *options.sphere_radius / worst_unit_radius : HUGE_VAL;
  }
  return out;
}

PureAudit merge_pure_audits(const std::vector<PureAudit>& parts) {
  require(!parts.empty(), "merge_pure_audits(parts)", "", "at least one part", 0);
  PureAudit out = parts.front();
  for (std::size_t p = 1; p < parts.size(); ++p) {
    const PureAudit& part = parts[p];
    require(part.kind == out.kind && part.tolerate == out.tolerate &&
                part.sphere_radius == out.sphere_radius,
            "merge_pure_audits(parts)", "[" + std::to_string(p) + "]", "parts of one audit",
            static_cast<double>(p));
    if (part.rows.size() > out.rows.size()) out.rows.resize(part.rows.size());
    for (std::size_t k = 0; k < part.rows.size(); ++k) {
      const PureFailureRow& r = part.rows[k];
      PureFailureRow& row = out.rows[k];
      row.subsets += r.subsets;
      row.full += r.full;
      row.flat += r.flat;
      row.empty += r.empty;
      row.covered += r.covered;
      if (r.worst_radius < row.worst_radius) {
        row.worst_radius = r.worst_radius;
        row.worst_radius_mask = r.worst_radius_mask;
      }
      if (r.worst_volume < row.worst_volume) {
        row.worst_volume = r.worst_volume;
        row.worst_volume_mask = r.worst_volume_mask;
      }
    }
    if (part.worst_radius < out.worst_radius) {
      out.worst_radius = part.worst_radius;
      out.worst_mask = part.worst_mask;
    }
    if (out.sphere_covered) out.sphere_covered = *out.sphere_covered && *part.sphere_covered;
    out.worst_unit_radius = std::min(out.worst_unit_radius, part.worst_unit_radius);
  }
  for (std::size_t k = 0; k < out.rows.size(); ++k) out.rows[k].failures = static_cast<int>(k);
  if (out.sphere_radius) {
    out.required_thrust_N =
        out.worst_unit_radius > 0.0 ? *out.sphere_radius / out.worst_unit_radius : HUGE_VAL;
  }
  return out;
}

}  // namespace thrustspace::geom
