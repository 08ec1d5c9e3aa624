#include "geom/robust.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <queue>
#include <tuple>

#include "geom/attainable_set.h"
#include "geom/input_error.h"
#include "geom/parallel.h"

namespace thrustspace::geom {
namespace {

using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

double Radians(double deg) { return deg * kPi / 180.0; }

double Angle(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

std::string Text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

// A unit vector perpendicular to a unit `v`.
Vector3d Perpendicular(const Vector3d& v) {
  const Vector3d axis = std::abs(v.x()) < 0.6 ? Vector3d::UnitX() : Vector3d::UnitY();
  return v.cross(axis).normalized();
}

// --- the centre of mass's regions ------------------------------------------------------------

// The centre of mass over a region: { p(t) + b : t in [ta, tb], blo <= b <= bhi }, where p is
// one straight piece of the path (constant without a path). Its bounding box over-approximates it
// (exact without a path).
struct Region {
  double ta = 0.0, tb = 0.0;
  Vector3d pa = Vector3d::Zero(), pb = Vector3d::Zero();  // p(ta), p(tb)
  Vector3d blo = Vector3d::Zero(), bhi = Vector3d::Zero();
  bool on_path = false;

  Vector3d lo() const { return pa.cwiseMin(pb) + blo; }
  Vector3d hi() const { return pa.cwiseMax(pb) + bhi; }
  Vector3d centre() const { return 0.5 * (lo() + hi()); }
  Vector3d half() const { return 0.5 * (hi() - lo()); }
};

std::vector<Region> InitialRegions(const Layout& layout) {
  const Vector3d box = layout.uncertainty.center_of_mass_box_m;
  const auto& path = layout.uncertainty.center_of_mass_path_m;
  std::vector<Region> regions;
  if (path.empty()) {
    Region r;
    r.pa = r.pb = layout.center_of_mass_m;
    r.blo = -box;
    r.bhi = box;
    regions.push_back(r);
    return regions;
  }
  if (path.size() == 1) {
    Region r;
    r.ta = r.tb = path[0].t_s;
    r.pa = r.pb = path[0].position_m;
    r.blo = -box;
    r.bhi = box;
    r.on_path = true;
    regions.push_back(r);
    return regions;
  }
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    Region r;
    r.ta = path[k].t_s;
    r.tb = path[k + 1].t_s;
    r.pa = path[k].position_m;
    r.pb = path[k + 1].position_m;
    r.blo = -box;
    r.bhi = box;
    r.on_path = true;
    regions.push_back(r);
  }
  return regions;
}

// Halves the region's largest extent: the path piece (by time) or a box axis.
std::pair<Region, Region> Split(const Region& r) {
  const double path_extent = (r.pb - r.pa).cwiseAbs().maxCoeff();
  Eigen::Index axis = 0;
  const double box_extent = (r.bhi - r.blo).maxCoeff(&axis);
  Region a = r, b = r;
  if (path_extent >= box_extent) {
    const double tm = 0.5 * (r.ta + r.tb);
    const Vector3d pm = 0.5 * (r.pa + r.pb);
    a.tb = tm;
    a.pb = pm;
    b.ta = tm;
    b.pa = pm;
  } else {
    const double mid = 0.5 * (r.blo[axis] + r.bhi[axis]);
    a.bhi[axis] = mid;
    b.blo[axis] = mid;
  }
  return {a, b};
}

double Extent(const Region& r) {
  return std::max((r.pb - r.pa).cwiseAbs().maxCoeff(), (r.bhi - r.blo).maxCoeff());
}

// --- one live thruster's term of the support function ----------------------------------------

struct Term {
  int index = 0;
  enum Kind { kForce, kGeometric, kMatrix } kind = kGeometric;
  Vector3d d = Vector3d::UnitZ();     // drawn direction
  Vector3d a0 = Vector3d::Zero();     // geometric: r - c_mid
  Vector3d axis = Vector3d::UnitX();  // matrix: the drawn torque column's direction
  double arm = 0.0;                   // matrix: its length
  Vector3d shift = Vector3d::Zero();  // matrix: -(c_mid - c) x d, the region centre's move
  Vector3d w = Vector3d::Zero();      // half-widths of the arm's offset (position box + region)
  Vector3d h = Vector3d::Zero();      // the region's half-widths (the shared centre-of-mass move)
  double p = 0.0;                     // position error half-width
  double alpha = 0.0;                 // [rad]
  double chord = 0.0;                 // 2 sin(alpha / 2) >= |d' - d|
  double s_lo = 1.0, s_hi = 1.0;      // thrust scale
  double t_min = 0.0, t_max = 1.0;    // thrust bounds
  double g_max = 1.0;                 // >= |g| for every admissible column
};

std::vector<Term> Terms(const Layout& layout, const std::vector<bool>& off, Space space,
                        const Region& region) {
  const Vector3d c_mid = region.centre();
  const Vector3d h = region.half();
  std::vector<Term> terms;
  for (int i = 0; i < layout.size(); ++i) {
    if (off[i]) continue;
    const Thruster& th = layout.thrusters[i];
    Term t;
    t.index = i;
    t.alpha = Radians(th.errors.direction_error_deg);
    t.chord = 2.0 * std::sin(0.5 * t.alpha);
    t.s_lo = 1.0 - th.errors.thrust_error_fraction;
    t.s_hi = 1.0 + th.errors.thrust_error_fraction;
    t.t_min = th.min_thrust_N;
    t.t_max = th.max_thrust_N;
    if (th.u_T_B) t.d = *th.u_T_B;
    if (space == Space::kForce) {
      t.kind = Term::kForce;
      t.g_max = t.s_hi;
    } else if (th.is_geometric()) {
      t.kind = Term::kGeometric;
      t.a0 = *th.r_TB_B_m - c_mid;
      t.w = h + Vector3d::Constant(th.errors.position_error_m);
      t.h = h;
      t.p = th.errors.position_error_m;
      t.g_max = t.s_hi * (t.a0.norm() + t.w.norm());
    } else {
      t.kind = Term::kMatrix;
      t.arm = th.torque_arm_m->norm();
      if (t.arm > 0.0) t.axis = *th.torque_arm_m / t.arm;
      if (th.u_T_B) t.shift = -(c_mid - layout.center_of_mass_m).cross(t.d);
      t.w = h;
      t.h = h;
      t.g_max = t.s_hi * (t.arm + t.shift.norm() + t.w.norm());
    }
    terms.push_back(t);
  }
  return terms;
}

// The least and largest v.d' over the cone of half-angle alpha about `axis` (a spherical cap):
// |v| cos(theta +- alpha), theta the angle of v to the axis; exact.
std::pair<double, double> ConeRange(const Vector3d& v, const Vector3d& axis, double alpha) {
  const double nv = v.norm();
  if (nv == 0.0) return {0.0, 0.0};
  const double theta = Angle(v, axis);
  return {nv * std::cos(std::min(theta + alpha, kPi)), nv * std::cos(std::max(theta - alpha, 0.0))};
}

// [lo, hi] contains u.g / s for every admissible column g = s col of the term (thrust scale s),
// u unit.
std::pair<double, double> Interval(const Term& t, const Vector3d& u) {
  double lo = 0.0, hi = 0.0;
  const auto cone = [&](const Vector3d& v, const Vector3d& axis) {
    std::tie(lo, hi) = ConeRange(v, axis, t.alpha);
  };
  if (t.kind == Term::kForce) {
    cone(u, t.d);
  } else {
    const Vector3d q = t.d.cross(u);
    double spread = 0.0;
    if (t.kind == Term::kGeometric) {
      for (int j = 0; j < 3; ++j) spread += t.w[j] * (std::abs(q[j]) + t.chord);
      cone(u.cross(t.a0), t.d);
    } else {
      // The force direction of a matrix-form thruster is the drawn one in its centre-of-mass
      // term (its cone acts in the force space only).
      for (int j = 0; j < 3; ++j) spread += t.w[j] * std::abs(q[j]);
      cone(t.arm * u, t.axis);
      const double moved = u.dot(t.shift);
      lo += moved;
      hi += moved;
    }
    lo -= spread;
    hi += spread;
  }
  return {lo, hi};
}

// The interval of u.g from that of u.g / s.
std::pair<double, double> Scaled(const Term& t, double lo, double hi) {
  return {std::min(t.s_lo * lo, t.s_hi * lo), std::max(t.s_lo * hi, t.s_hi * hi)};
}

// min over t in [lo, hi] of max(t_min t, t_max t): convex, least at 0 when t_min <= 0.
double LeastSupport(const Term& t, double lo, double hi) {
  const double x = t.t_min <= 0.0 ? std::clamp(0.0, lo, hi) : lo;
  return std::max(t.t_min * x, t.t_max * x);
}

// The bound at u (widen = 0) or over a cap of chord `widen` about u, each term bounded alone
// (the centre of mass's move taken against each thruster separately).
double IndependentBound(const std::vector<Term>& terms, const Vector3d& u, double widen) {
  double sum = 0.0;
  for (const Term& t : terms) {
    const auto [lo, hi] = Interval(t, u);
    const double reach = widen * t.g_max / t.s_hi;  // |col| <= g_max / s_hi
    const auto [slo, shi] = Scaled(t, lo - reach, hi + reach);
    sum += LeastSupport(t, slo, shi);
  }
  return sum;
}

// coef * max(0, y - dc . q) over the region's moves dc (|dc_j| <= h_j).
struct Hinge {
  double coef = 0.0;
  double y = 0.0;
  Vector3d q = Vector3d::Zero();
};

// The same bound with the centre of mass's move shared by every thruster. With t_min <= 0 a
// term is at least t_max s_lo max(0, X_lo - c) + |t_min| s_lo max(0, -X_hi - c), where
// [X_lo, X_hi] = [L, U] - dc . (d x u) bounds u.g / s for the move dc (affine in dc; the cone's
// tilt of d and the position box go into L and U), and c = widen G covers the cell (|col| <= G).
// The sum of these hinges is convex in dc; its minimum over the region's box is bounded below by
// the minimum of an affine minorant (each hinge that may cross zero replaced by lambda times its
// argument, 0 <= lambda <= 1), which is exact for a box: sum - sum_j h_j |slope_j|.
double SharedBound(const std::vector<Term>& terms, const Vector3d& u, double widen,
                   std::vector<Hinge>& hinges) {
  hinges.clear();
  double constant = 0.0;
  Vector3d h = Vector3d::Zero();
  for (const Term& t : terms) {
    if (t.kind == Term::kForce || t.t_min > 0.0) {
      const auto [lo, hi] = Interval(t, u);
      const double reach = widen * t.g_max / t.s_hi;
      const auto [slo, shi] = Scaled(t, lo - reach, hi + reach);
      constant += LeastSupport(t, slo, shi);
      continue;
    }
    h = t.h;
    const Vector3d q = t.d.cross(u);
    double lo = 0.0, hi = 0.0, rho = 0.0;
    const auto cone = [&](const Vector3d& v, const Vector3d& axis) {
      std::tie(lo, hi) = ConeRange(v, axis, t.alpha);
    };
    if (t.kind == Term::kGeometric) {
      cone(u.cross(t.a0), t.d);
      // The position box against d' x u, and the move against the tilt (d' - d) x u.
      for (int j = 0; j < 3; ++j) rho += t.p * (std::abs(q[j]) + t.chord);
      rho += t.h.norm() * t.chord;
    } else {
      cone(t.arm * u, t.axis);
      lo += u.dot(t.shift);
      hi += u.dot(t.shift);
    }
    const double c = widen * t.g_max / t.s_hi;
    hinges.push_back({t.t_max * t.s_lo, lo - rho - c, q});
    if (t.t_min < 0.0) hinges.push_back({-t.t_min * t.s_lo, -(hi + rho) - c, -q});
  }
  // Two choices of lambda for the hinges that may cross zero: 0, and the secant's share.
  double best = -std::numeric_limits<double>::infinity();
  for (int choice = 0; choice < 2; ++choice) {
    double sum = constant;
    Vector3d slope = Vector3d::Zero();
    for (const Hinge& k : hinges) {
      const double reach = h.cwiseProduct(k.q).cwiseAbs().sum();
      const double ylo = k.y - reach, yhi = k.y + reach;
      double lambda = ylo >= 0.0 ? 1.0 : 0.0;
      if (ylo < 0.0 && yhi > 0.0 && choice == 1) lambda = yhi / (yhi - ylo);
      if (lambda == 0.0) continue;
      sum += k.coef * lambda * k.y;
      slope += k.coef * lambda * k.q;
    }
    best = std::max(best, sum - h.cwiseProduct(slope).cwiseAbs().sum());
  }
  return best;
}

double Bound(const std::vector<Term>& terms, const Vector3d& u, double widen) {
  thread_local std::vector<Hinge> hinges;
  const double independent = IndependentBound(terms, u, widen);
  bool moves = false;
  for (const Term& t : terms) moves = moves || t.h.maxCoeff() > 0.0;
  if (!moves) return independent;
  return std::max(independent, SharedBound(terms, u, widen, hinges));
}

double RoundingSlack(const std::vector<Term>& terms) {
  double sum = 0.0;
  for (const Term& t : terms) sum += std::max(std::abs(t.t_min), std::abs(t.t_max)) * t.g_max;
  return 1e-12 * sum + 1e-300;
}

// --- branch and bound over the unit sphere ---------------------------------------------------

struct Cell {
  int face = 0;
  double a0 = 0, a1 = 0, b0 = 0, b1 = 0;
  double lower = 0.0;
};

Vector3d FacePoint(int face, double a, double b) {
  const int k = face / 2;
  Vector3d p;
  p[k] = face % 2 == 0 ? 1.0 : -1.0;
  p[(k + 1) % 3] = a;
  p[(k + 2) % 3] = b;
  return p.normalized();
}

struct SphereResult {
  double lower = 0.0;  // proven: the bound's minimum over the sphere is >= it
  double best = 0.0;   // the bound at best_u
  Vector3d best_u = Vector3d::UnitX();
  long long cells = 0;
};

// Stops when the least cell bound is within `tolerance` of the best point value, when it reaches
// `decided_at` (the sphere is certified), or after `budget` cells.
SphereResult MinimiseOverSphere(const std::vector<Term>& terms, double relative_tolerance,
                                std::optional<double> decided_at, long long budget) {
  SphereResult out;
  out.best = std::numeric_limits<double>::infinity();
  const auto worse = [](const Cell& x, const Cell& y) { return x.lower > y.lower; };
  std::priority_queue<Cell, std::vector<Cell>, decltype(worse)> queue(worse);
  const auto evaluate = [&](Cell c) {
    const Vector3d uc = FacePoint(c.face, 0.5 * (c.a0 + c.a1), 0.5 * (c.b0 + c.b1));
    double rho = 0.0;
    for (double a : {c.a0, c.a1}) {
      for (double b : {c.b0, c.b1}) rho = std::max(rho, Angle(uc, FacePoint(c.face, a, b)));
    }
    rho = rho * (1.0 + 1e-9) + 1e-15;
    const double value = Bound(terms, uc, 0.0);
    if (value < out.best) {
      out.best = value;
      out.best_u = uc;
    }
    c.lower = Bound(terms, uc, 2.0 * std::sin(0.5 * std::min(rho, kPi)));
    ++out.cells;
    queue.push(c);
  };
  const int start = 4;
  for (int face = 0; face < 6; ++face) {
    for (int i = 0; i < start; ++i) {
      for (int j = 0; j < start; ++j) {
        const double a0 = -1.0 + 2.0 * i / start, b0 = -1.0 + 2.0 * j / start;
        evaluate({face, a0, a0 + 2.0 / start, b0, b0 + 2.0 / start, 0.0});
      }
    }
  }
  const double slack = RoundingSlack(terms);
  while (true) {
    const Cell top = queue.top();
    if (out.best <= 0.0) break;
    if (top.lower >= out.best - relative_tolerance * out.best) break;
    if (decided_at && top.lower - slack >= *decided_at) break;
    if (out.cells >= budget) break;
    queue.pop();
    const double am = 0.5 * (top.a0 + top.a1), bm = 0.5 * (top.b0 + top.b1);
    evaluate({top.face, top.a0, am, top.b0, bm, 0.0});
    evaluate({top.face, am, top.a1, top.b0, bm, 0.0});
    evaluate({top.face, top.a0, am, bm, top.b1, 0.0});
    evaluate({top.face, am, top.a1, bm, top.b1, 0.0});
  }
  out.lower = std::max(0.0, std::min(queue.top().lower, out.best) - slack);
  return out;
}

// --- witnesses -------------------------------------------------------------------------------

// The admissible realisation that makes each live term small at u (exactly least for a cone and
// a thrust error; the position, then the centre of mass, chosen against the linearised sum).
Realisation BuildWitness(const Layout& layout, const std::vector<Term>& terms, const Region& region,
                         Space space, const Vector3d& u) {
  Realisation w = drawn_realisation(layout);
  const Vector3d c_mid = region.centre();
  Vector3d pull = Vector3d::Zero();  // sum of slope_i * s_i (d'_i x u)
  for (const Term& t : terms) {
    const Thruster& th = layout.thrusters[t.index];
    Vector3d d = t.d;
    const bool two_sided = t.t_min < 0.0;
    Vector3d v = u;  // force and matrix-form torque: the cone's axis against u
    if (t.kind == Term::kGeometric) v = u.cross(t.a0);
    // The direction in the cone about `axis` whose angle to v is the term's least.
    const auto tilt = [&](const Vector3d& axis) {
      if (!(t.alpha > 0.0) || v.norm() == 0.0) return axis;
      const Vector3d vh = v.normalized();
      const double theta = Angle(vh, axis);
      const double target = two_sided ? std::clamp(0.5 * kPi, theta - t.alpha, theta + t.alpha)
                                      : std::min(theta + t.alpha, kPi);
      Vector3d n = axis - axis.dot(vh) * vh;
      n = n.norm() > 1e-12 ? n.normalized() : Perpendicular(vh);
      return Vector3d((std::cos(target) * vh + std::sin(target) * n).normalized());
    };
    Vector3d torque_axis = t.axis;
    if (t.kind == Term::kMatrix) {
      torque_axis = tilt(t.axis);
    } else {
      d = tilt(t.d);
    }
    Vector3d r = th.r_TB_B_m.value_or(Vector3d::Zero());
    double along = 0.0;  // u . g / s
    if (t.kind == Term::kForce) along = u.dot(d);
    if (t.kind == Term::kMatrix) along = t.arm * u.dot(torque_axis) + u.dot(t.shift);
    if (t.kind == Term::kGeometric) {
      const double p = th.errors.position_error_m;
      const double t0 = u.dot(t.a0.cross(d));
      const Vector3d q = d.cross(u);
      const double reach = p * q.cwiseAbs().sum();
      Vector3d e = Vector3d::Zero();
      if (reach > 0.0) {
        const double shift = two_sided ? std::clamp(-t0, -reach, reach) : -reach;
        for (int j = 0; j < 3; ++j) e[j] = (shift / reach) * p * (q[j] >= 0 ? 1.0 : -1.0);
      }
      r += e;
      along = u.dot((r - c_mid).cross(d));
    }
    const double eps = th.errors.thrust_error_fraction;
    double best_s = 1.0, best_value = std::max(t.t_min * along, t.t_max * along);
    for (double s : {1.0 - eps, 1.0 + eps}) {
      const double value = std::max(t.t_min * s * along, t.t_max * s * along);
      if (value < best_value) {
        best_value = value;
        best_s = s;
      }
    }
    const double ti = best_s * along;
    const double slope = ti > 0.0 ? t.t_max : (ti < 0.0 ? t.t_min : 0.0);
    pull += slope * best_s * d.cross(u);
    if (th.u_T_B) w.directions[t.index] = d;
    if (th.is_geometric()) w.positions_m[t.index] = r;
    if (t.kind == Term::kMatrix) w.torque_axes[t.index] = torque_axis;
    w.thrust_scale[t.index] = best_s;
  }
  // The centre of mass: maximise c . pull over the region (a path end, a box corner).
  Vector3d b;
  for (int j = 0; j < 3; ++j) b[j] = pull[j] >= 0.0 ? region.bhi[j] : region.blo[j];
  if (space == Space::kForce) b = Vector3d::Zero().cwiseMax(region.blo).cwiseMin(region.bhi);
  const bool end_b = space != Space::kForce && region.pb.dot(pull) > region.pa.dot(pull);
  w.center_of_mass_m = (end_b ? region.pb : region.pa) + b;
  if (region.on_path) w.time_s = end_b ? region.tb : region.ta;
  return w;
}

struct Exact {
  double radius = 0.0;
  bool covered = false;
  Vector3d nearest = Vector3d::UnitX();  // normal of the nearest facet
};

Exact ExactRadius(const Layout& layout, const Realisation& w, const RobustOptions& options) {
  AttainableSetOptions o;
  o.space = options.space;
  o.failed = options.failed;
  o.vertices = false;
  o.sphere_radius = options.sphere_radius;
  const AttainableSet set = attainable_set(realised_layout(layout, w), o);
  Exact out;
  out.radius = set.inscribed_radius;
  out.covered = set.sphere_covered.value_or(false);
  double least = std::numeric_limits<double>::infinity();
  for (const AttainableFacet f : set.facets) {
    if (f.offset < least) {
      least = f.offset;
      out.nearest = Vector3d(f.normal[0], f.normal[1], f.normal[2]);
    }
  }
  return out;
}

struct RegionState {
  Region region;
  SphereResult sphere;
  double tolerance = 0.0;
  Realisation witness;  // in the least-witness record only
  Exact exact;
};

// The region's bound, minimised until it is within its tolerance or reaches `target` (enough for
// the bracket), and a witness against its worst direction (then against the witness's own nearest
// facet, while that lowers it); `best` keeps the least witness seen.
void Evaluate(const Layout& layout, const std::vector<bool>& off, const RobustOptions& options,
              RegionState& state, double target, long long& cells, RegionState& best) {
  const std::vector<Term> terms = Terms(layout, off, options.space, state.region);
  // A yes/no question is bounded against the sphere, the bracket against the witness.
  if (options.stop_when_decided && options.sphere_radius) target = *options.sphere_radius;
  const std::optional<double> stop = target;
  state.sphere = MinimiseOverSphere(terms, state.tolerance, stop,
                                    std::max<long long>(1000, options.max_cells - cells));
  cells += state.sphere.cells;
  if (state.sphere.lower >= target) return;  // no witness needed: the region is bounded enough
  Vector3d u = state.sphere.best_u;
  const Region& r = state.region;
  for (int round = 0; round < 3; ++round) {
    Realisation w = BuildWitness(layout, terms, r, options.space, u);
    bool better = false;
    const auto consider = [&](const Realisation& candidate) {
      Exact exact = ExactRadius(layout, candidate, options);
      if (exact.radius < best.exact.radius) {
        best.witness = candidate;
        best.exact = exact;
        better = true;
      }
    };
    consider(w);
    // The centre of mass at every corner of the region (path ends x box corners) as well: the
    // linearised choice is not always the worst.
    if (options.space == Space::kTorque && Extent(r) > 0.0) {
      for (int end = 0; end < 2; ++end) {
        if (end == 1 && r.pb == r.pa) break;
        for (int corner = 0; corner < 8; ++corner) {
          Realisation c = w;
          for (int j = 0; j < 3; ++j) {
            c.center_of_mass_m[j] = (end ? r.pb : r.pa)[j] + ((corner >> j) & 1 ? r.bhi : r.blo)[j];
          }
          if (r.on_path) c.time_s = end ? r.tb : r.ta;
          consider(c);
        }
      }
    }
    if (!better && round > 0) break;
    if (best.exact.radius <= 0.0) break;
    u = best.exact.nearest;
  }
}

void CheckSpace(const Layout& layout, const RobustOptions& options) {
  if (options.space != Space::kTorque && options.space != Space::kForce) {
    throw InputError(layout.source, "RobustOptions::space",
                     "torque or force (the guarantee is not computed in the wrench space)",
                     space_name(options.space));
  }
  if (!has_space(layout, options.space)) {
    throw InputError(layout.source, "thrusters",
                     "force directions on every thruster (for the force space)",
                     "matrix-form thrusters without force_direction");
  }
  failure_mask(layout, options.failed);
}

// Every failure subset of at most `max_failures` thrusters besides `failed` (always off), by size
// then lexicographic: by_size[k] lists those with k more.
std::vector<std::vector<std::vector<int>>> SubsetsBySize(const Layout& layout,
                                                         const std::vector<int>& failed,
                                                         int max_failures) {
  const std::vector<bool> base = failure_mask(layout, failed);
  std::vector<int> live;
  for (int i = 0; i < layout.size(); ++i) {
    if (!base[i]) live.push_back(i);
  }
  const int top = std::min<int>(std::max(0, max_failures), static_cast<int>(live.size()));
  std::vector<std::vector<std::vector<int>>> by_size(top + 1);
  std::size_t total = 0;
  for (int k = 0; k <= top; ++k) {
    std::vector<int> pick(k);
    for (int j = 0; j < k; ++j) pick[j] = j;
    while (true) {
      std::vector<int> subset = failed;
      for (int j : pick) subset.push_back(live[j]);
      std::sort(subset.begin(), subset.end());
      by_size[k].push_back(std::move(subset));
      if (++total > 5'000'000) {
        throw InputError(layout.source, "certified_radius_by_subset(max_failures)",
                         "at most 5,000,000 failure subsets",
                         "more at " + std::to_string(max_failures) + " failures");
      }
      int j = k - 1;
      while (j >= 0 && pick[j] == static_cast<int>(live.size()) - k + j) --j;
      if (j < 0) break;
      ++pick[j];
      for (int m = j + 1; m < k; ++m) pick[m] = pick[m - 1] + 1;
    }
  }
  return by_size;
}

}  // namespace

const char* robust_verdict_name(RobustVerdict verdict) {
  switch (verdict) {
    case RobustVerdict::kGuaranteed:
      return "guaranteed";
    case RobustVerdict::kViolated:
      return "violated";
    case RobustVerdict::kUndecided:
      return "undecided";
  }
  return "undecided";
}

Realisation drawn_realisation(const Layout& layout) {
  Realisation r;
  const int n = layout.size();
  r.directions.assign(n, Vector3d::Zero());
  r.positions_m.assign(n, Vector3d::Zero());
  r.torque_axes.assign(n, Vector3d::Zero());
  r.thrust_scale.assign(n, 1.0);
  for (int i = 0; i < n; ++i) {
    const Thruster& t = layout.thrusters[i];
    if (t.u_T_B) r.directions[i] = *t.u_T_B;
    if (t.r_TB_B_m) r.positions_m[i] = *t.r_TB_B_m;
    if (t.torque_arm_m && t.torque_arm_m->norm() > 0.0) {
      r.torque_axes[i] = t.torque_arm_m->normalized();
    }
  }
  r.center_of_mass_m = layout.center_of_mass_m;
  const auto& path = layout.uncertainty.center_of_mass_path_m;
  if (!path.empty()) {
    r.center_of_mass_m = path[0].position_m;
    r.time_s = path[0].t_s;
  }
  return r;
}

Eigen::Vector3d center_of_mass_at(const Layout& layout, double t_s) {
  const auto& path = layout.uncertainty.center_of_mass_path_m;
  if (path.empty()) return layout.center_of_mass_m;
  if (t_s <= path.front().t_s) return path.front().position_m;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    if (t_s <= path[k + 1].t_s) {
      const double f = (t_s - path[k].t_s) / (path[k + 1].t_s - path[k].t_s);
      return path[k].position_m + f * (path[k + 1].position_m - path[k].position_m);
    }
  }
  return path.back().position_m;
}

Layout realised_layout(const Layout& layout, const Realisation& realisation) {
  Layout out = layout;
  const Vector3d dc = realisation.center_of_mass_m - layout.center_of_mass_m;
  for (int i = 0; i < out.size(); ++i) {
    Thruster& t = out.thrusters[i];
    if (t.is_geometric()) {
      t.r_TB_B_m = realisation.positions_m[i];
      t.u_T_B = realisation.directions[i];
    } else {
      const double arm = t.torque_arm_m->norm();
      if (arm > 0.0) *t.torque_arm_m = arm * realisation.torque_axes[i];
      if (t.u_T_B) {
        *t.torque_arm_m -= dc.cross(*t.u_T_B);
        t.u_T_B = realisation.directions[i];
      }
    }
    t.max_thrust_N *= realisation.thrust_scale[i];
    t.min_thrust_N *= realisation.thrust_scale[i];
    t.errors = {};
  }
  out.center_of_mass_m = realisation.center_of_mass_m;
  out.uncertainty = {};
  return out;
}

std::string admissibility(const Layout& layout, const Realisation& w) {
  const int n = layout.size();
  if (static_cast<int>(w.directions.size()) != n || static_cast<int>(w.positions_m.size()) != n ||
      static_cast<int>(w.thrust_scale.size()) != n || static_cast<int>(w.torque_axes.size()) != n) {
    return "a realisation of " + std::to_string(n) + " thrusters";
  }
  const auto loose = [](double limit) { return limit * (1.0 + 1e-9) + 1e-12; };
  for (int i = 0; i < n; ++i) {
    const Thruster& t = layout.thrusters[i];
    const std::string who = "thrusters[" + std::to_string(i) + "]";
    if (t.u_T_B) {
      if (std::abs(w.directions[i].norm() - 1.0) > 1e-9) return who + " direction not unit";
      const double angle = Angle(w.directions[i], *t.u_T_B) * 180.0 / kPi;
      if (angle > loose(t.errors.direction_error_deg)) {
        return who + " direction " + Text(angle) + " deg from u_T_B, cone " +
               Text(t.errors.direction_error_deg) + " deg";
      }
    }
    if (t.torque_arm_m && t.torque_arm_m->norm() > 0.0) {
      if (std::abs(w.torque_axes[i].norm() - 1.0) > 1e-9) return who + " torque axis not unit";
      const double angle = Angle(w.torque_axes[i], *t.torque_arm_m) * 180.0 / kPi;
      if (angle > loose(t.errors.direction_error_deg)) {
        return who + " torque column " + Text(angle) + " deg from torque_arm_m, cone " +
               Text(t.errors.direction_error_deg) + " deg";
      }
    }
    if (t.r_TB_B_m) {
      const double off = (w.positions_m[i] - *t.r_TB_B_m).cwiseAbs().maxCoeff();
      if (off > loose(t.errors.position_error_m)) {
        return who + " position " + Text(off) + " m from r_TB_B_m, box " +
               Text(t.errors.position_error_m) + " m";
      }
    }
    const double e = std::abs(w.thrust_scale[i] - 1.0);
    if (e > loose(t.errors.thrust_error_fraction)) {
      return who + " thrust error " + Text(e) + ", allowed " + Text(t.errors.thrust_error_fraction);
    }
  }
  const auto& path = layout.uncertainty.center_of_mass_path_m;
  Vector3d centre = layout.center_of_mass_m;
  if (!path.empty()) {
    if (!w.time_s || *w.time_s < path.front().t_s - 1e-9 || *w.time_s > path.back().t_s + 1e-9) {
      return "the centre of mass's path time outside the path";
    }
    centre = center_of_mass_at(layout, *w.time_s);
  }
  const Vector3d box = layout.uncertainty.center_of_mass_box_m;
  for (int j = 0; j < 3; ++j) {
    const double off = std::abs(w.center_of_mass_m[j] - centre[j]);
    if (off > loose(box[j]) + 1e-12 * centre.cwiseAbs().maxCoeff()) {
      return "the centre of mass " + Text(off) + " m from its path or drawn point on axis " +
             std::to_string(j) + ", box " + Text(box[j]) + " m";
    }
  }
  return "";
}

RobustBracket certified_radius(const Layout& layout, const RobustOptions& options) {
  CheckSpace(layout, options);
  RobustBracket out;
  if (!layout.has_uncertainty()) {
    out.witness = drawn_realisation(layout);
    const Exact exact = ExactRadius(layout, out.witness, options);
    out.guaranteed_lower = out.witness_upper = exact.radius;
    out.worst_direction = exact.nearest;
    out.exact = out.converged = true;
    out.regions = 1;
    if (options.sphere_radius) {
      out.verdict = exact.covered ? RobustVerdict::kGuaranteed : RobustVerdict::kViolated;
    }
    return out;
  }
  const std::vector<bool> off = failure_mask(layout, options.failed);
  // A yes/no question refines until it is decided (or the caps), not to a gap.
  const double gap =
      options.stop_when_decided && options.sphere_radius ? 0.0 : options.relative_gap;
  long long cells = 0;
  // The first witness: the drawn layout (with a path, at its first point), admissible.
  RegionState best;
  best.witness = drawn_realisation(layout);
  best.exact = ExactRadius(layout, best.witness, options);
  const auto target = [&] { return (1.0 - 0.5 * options.relative_gap) * best.exact.radius; };
  std::vector<RegionState> states;
  for (const Region& region : InitialRegions(layout)) {
    RegionState s;
    s.region = region;
    s.tolerance = 0.25 * options.relative_gap;
    Evaluate(layout, off, options, s, target(), cells, best);
    states.push_back(std::move(s));
  }
  const auto least_lower = [&] {
    return std::min_element(states.begin(), states.end(), [](const auto& a, const auto& b) {
      return a.sphere.lower < b.sphere.lower;
    });
  };
  while (true) {
    const double lower = std::min(least_lower()->sphere.lower, best.exact.radius);
    const double upper = best.exact.radius;
    if (upper - lower <= gap * upper) break;
    if (options.stop_when_decided && options.sphere_radius &&
        (lower >= *options.sphere_radius || !best.exact.covered)) {
      break;  // decided
    }
    if (cells >= options.max_cells) break;
    auto weakest = least_lower();
    if (weakest->sphere.lower >= target() && gap > 0.0) {
      // Bounded against an older, larger witness: bound it again against the current one.
      Evaluate(layout, off, options, *weakest, target(), cells, best);
      continue;
    }
    const double own_gap = weakest->sphere.best - weakest->sphere.lower;
    if (own_gap > 0.2 * (upper - lower) && weakest->tolerance > 1e-7) {
      weakest->tolerance *= 0.25;
      Evaluate(layout, off, options, *weakest, target(), cells, best);
      continue;
    }
    if (static_cast<int>(states.size()) >= options.max_regions ||
        Extent(weakest->region) <= 1e-12) {
      break;  // the bound's own looseness (position errors) remains
    }
    auto [a, b] = Split(weakest->region);
    RegionState sa, sb;
    sa.region = a;
    sb.region = b;
    sa.tolerance = sb.tolerance = weakest->tolerance;
    states.erase(weakest);
    Evaluate(layout, off, options, sa, target(), cells, best);
    Evaluate(layout, off, options, sb, target(), cells, best);
    states.push_back(std::move(sa));
    states.push_back(std::move(sb));
  }
  const RegionState& low = *least_lower();
  out.guaranteed_lower = std::min(low.sphere.lower, best.exact.radius);
  out.witness_upper = best.exact.radius;
  out.witness = best.witness;
  out.worst_direction = best.exact.radius > 0.0 ? best.exact.nearest : low.sphere.best_u;
  out.relative_gap = out.witness_upper > 0.0
                         ? (out.witness_upper - out.guaranteed_lower) / out.witness_upper
                         : 0.0;
  out.converged = out.relative_gap <= gap;
  out.cells = cells;
  out.regions = static_cast<int>(states.size());
  if (options.sphere_radius) {
    out.verdict = out.guaranteed_lower >= *options.sphere_radius ? RobustVerdict::kGuaranteed
                  : !best.exact.covered                          ? RobustVerdict::kViolated
                                                                 : RobustVerdict::kUndecided;
  }
  return out;
}

std::size_t certified_subset_count(const Layout& layout, const RobustOptions& options,
                                   int max_failures) {
  CheckSpace(layout, options);
  std::size_t count = 0;
  for (const auto& size : SubsetsBySize(layout, options.failed, max_failures)) count += size.size();
  return count;
}

std::vector<RobustSubset> certified_radius_by_subset(
    const Layout& layout, const RobustOptions& options, int max_failures, int threads,
    const std::function<void(std::size_t, std::size_t)>& progress,
    std::optional<std::pair<std::size_t, std::size_t>> range) {
  CheckSpace(layout, options);
  std::vector<std::vector<int>> subsets;
  for (auto& size : SubsetsBySize(layout, options.failed, max_failures)) {
    for (auto& subset : size) subsets.push_back(std::move(subset));
  }
  if (range) {
    if (range->first > range->second || range->second > subsets.size()) {
      throw InputError(
          "certified_radius_by_subset(range)", "",
          "a range within the " + std::to_string(subsets.size()) + " subsets",
          "[" + std::to_string(range->first) + ", " + std::to_string(range->second) + ")");
    }
    subsets =
        std::vector<std::vector<int>>(subsets.begin() + static_cast<std::ptrdiff_t>(range->first),
                                      subsets.begin() + static_cast<std::ptrdiff_t>(range->second));
  }
  std::vector<RobustSubset> out(subsets.size());
  parallel_for(
      subsets.size(), threads,
      [&](std::size_t s) {
        RobustOptions o = options;
        o.failed = subsets[s];
        out[s] = {subsets[s], certified_radius(layout, o)};
      },
      progress);
  return out;
}

const char* margin_parameter_name(MarginParameter parameter) {
  switch (parameter) {
    case MarginParameter::kDirectionError:
      return "direction_error_deg";
    case MarginParameter::kThrustError:
      return "thrust_error_fraction";
    case MarginParameter::kCenterOfMassOffset:
      return "center_of_mass_offset_m";
  }
  return "";
}

Layout with_uniform_error(const Layout& layout, MarginParameter parameter, double value) {
  Layout out = layout;
  out.uncertainty = {};
  for (Thruster& t : out.thrusters) {
    t.errors = {};
    if (parameter == MarginParameter::kDirectionError) t.errors.direction_error_deg = value;
    if (parameter == MarginParameter::kThrustError) t.errors.thrust_error_fraction = value;
  }
  if (parameter == MarginParameter::kCenterOfMassOffset) {
    out.uncertainty.center_of_mass_box_m = Vector3d::Constant(value);
  }
  return out;
}

namespace {

// The search cap of a parameter: a cone short of 90 deg, a thrust error short of 100 %, a centre
// of mass offset of twice the longest torque arm.
double MarginCap(const Layout& layout, MarginParameter parameter) {
  if (parameter == MarginParameter::kDirectionError) return 89.0;
  if (parameter == MarginParameter::kThrustError) return 0.99;
  double arm = 0.0;
  for (const Thruster& t : layout.thrusters) {
    arm = std::max(arm, t.is_geometric() ? (*t.r_TB_B_m - layout.center_of_mass_m).norm()
                                         : t.torque_arm_m->norm());
  }
  return 2.0 * std::max(arm, 1e-6);
}

struct Probe {
  bool certified = false;
  bool violated = false;
};

Probe Certify(const Layout& layout, const MarginOptions& options, MarginParameter parameter,
              double value, const std::vector<int>& failed) {
  RobustOptions o;
  o.space = options.space;
  o.failed = failed;
  o.sphere_radius = options.sphere_radius;
  o.stop_when_decided = true;
  // A yes/no question near the margin's edge straddles the sphere: a bounded effort, after which
  // the value counts as not certified (the bisection's tolerated value stays proven).
  o.max_cells = 50'000;
  o.max_regions = 8;
  const RobustBracket b = certified_radius(with_uniform_error(layout, parameter, value), o);
  return {*b.verdict == RobustVerdict::kGuaranteed, *b.verdict == RobustVerdict::kViolated};
}

// Bisection on [lo, hi]: lo certified, hi not.
void Bisect(const Layout& layout, const MarginOptions& options, Margin& m,
            const std::vector<int>& failed, double lo, double hi, bool hi_violated) {
  // To a relative precision, or down to 1e-9 of the cap (a margin of nothing).
  while (hi - lo > options.relative_precision * hi && hi > 1e-9 * m.cap) {
    const double mid = 0.5 * (lo + hi);
    const Probe p = Certify(layout, options, m.parameter, mid, failed);
    if (p.certified) {
      lo = mid;
    } else {
      hi = mid;
      hi_violated = p.violated;
    }
  }
  m.tolerated = lo;
  m.not_tolerated = hi;
  m.violation_proven = hi_violated;
  m.limiting_failed = failed;
}

}  // namespace

std::vector<Margin> tolerance_margins(const Layout& layout, const MarginOptions& options) {
  if (!(options.sphere_radius > 0.0)) {
    throw InputError(layout.source, "MarginOptions::sphere_radius",
                     "a sphere radius > 0 for the tolerance margins", Text(options.sphere_radius));
  }
  RobustOptions check;
  check.space = options.space;
  check.failed = options.failed;
  CheckSpace(layout, check);
  // Every subset, by size, as certified_radius_by_subset lists them (no bracket computed here).
  const auto by_size = SubsetsBySize(layout, options.failed, options.max_failures);
  const int top = static_cast<int>(by_size.size()) - 1;
  const std::size_t parameters = options.parameters.size();
  std::vector<std::vector<Margin>> results(parameters);
  parallel_for(
      parameters, options.threads,
      [&](std::size_t p) {
        const MarginParameter parameter = options.parameters[p];
        Margin m;
        m.parameter = parameter;
        m.cap = MarginCap(layout, parameter);
        if (parameter == MarginParameter::kCenterOfMassOffset && !layout.has_force_directions()) {
          m.not_applicable =
              "matrix-form thrusters without force_direction: the torque columns' change with "
              "the centre of mass is unknown";
          for (int k = 0; k <= top; ++k) {
            m.failures = k;
            results[p].push_back(m);
          }
          return;
        }
        for (int k = 0; k <= top; ++k) {
          m.failures = k;
          for (const std::vector<int>& failed : by_size[k]) {
            if (!m.covered_as_drawn) break;
            if (!Certify(layout, options, parameter, 0.0, failed).certified) {
              m.covered_as_drawn = false;
              m.tolerated = 0.0;
              m.not_tolerated = 0.0;
              m.violation_proven = true;
              m.limiting_failed = failed;
              break;
            }
            if (m.not_tolerated) {
              // Certified at the margin so far: this subset does not lower it.
              const Probe at = Certify(layout, options, parameter, m.tolerated, failed);
              if (at.certified) continue;
              Bisect(layout, options, m, failed, 0.0, m.tolerated, at.violated);
              continue;
            }
            const Probe at_cap = Certify(layout, options, parameter, m.cap, failed);
            if (at_cap.certified) continue;
            Bisect(layout, options, m, failed, 0.0, m.cap, at_cap.violated);
          }
          if (!m.not_tolerated) m.tolerated = m.cap;
          results[p].push_back(m);
        }
      },
      options.progress);
  std::vector<Margin> out;
  for (auto& r : results) out.insert(out.end(), r.begin(), r.end());
  return out;
}

}  // namespace thrustspace::geom
