#include "alloc/attainable.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <stdexcept>

#include "alloc/internal/allocators.h"
#include "geom/algebraic_feasibility.h"
#include "geom/covering.h"
#include "geom/halfspace_volume.h"
#include "geom/icosphere.h"
#include "geom/input_error.h"

namespace thrustspace::alloc {
namespace {

std::vector<Eigen::VectorXd> Directions(int dimension, int count) {
  std::vector<Eigen::VectorXd> out;
  if (dimension == 3) {
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < count; ++k) {
      const double z = 1.0 - (2.0 * k + 1.0) / count;
      const double r = std::sqrt(1.0 - z * z);
      out.push_back(Eigen::Vector3d(r * std::cos(golden * k), r * std::sin(golden * k), z));
    }
    return out;
  }
  std::mt19937 rng(12345);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd v(dimension);
    for (int i = 0; i < dimension; ++i) v[i] = normal(rng);
    out.push_back(v.normalized());
  }
  return out;
}

// Distance from the origin to the AMS boundary along d.
double AmsRadius(const geom::AttainableSet& ams, const Eigen::VectorXd& d) {
  double best = HUGE_VAL;
  for (const geom::AttainableFacet& f : ams.facets) {
    const double along = f.normal.dot(d);
    if (along > 0.0) best = std::min(best, f.offset / along);
  }
  return best;
}

bool Reaches(const Allocator& allocator, const Eigen::VectorXd& m) {
  return allocator.allocate(m).status == AllocationStatus::kExact;
}

// Along d: `low` reached (or 0), `high` shown not reached (or the AMS boundary, beyond which
// nothing is attainable). Bisection to `steps` halvings.
struct Radial {
  double low = 0.0, high = 0.0;
};
// The bisection along one ray: `reaches(r)` says whether the demand at radius r is reached;
// `outer` is where the set ends.
Radial Bisect(const std::function<bool(double)>& reaches, double outer, int steps) {
  if (reaches(outer * (1.0 - 1e-9))) return {outer * (1.0 - 1e-9), outer};
  Radial r{0.0, outer * (1.0 - 1e-9)};
  for (int k = 0; k < steps && r.high - r.low > 1e-12 * outer; ++k) {
    const double mid = 0.5 * (r.low + r.high);
    (reaches(mid) ? r.low : r.high) = mid;
  }
  return r;
}

Radial RadialReach(const Allocator& allocator, const geom::AttainableSet& ams,
                   const Eigen::VectorXd& d, int steps) {
  return Bisect([&](double r) { return Reaches(allocator, r * d); }, AmsRadius(ams, d), steps);
}

// Directions along which a bracket's radius is bounded from above: a tenth of the samples.
int RadiusDirections(int samples) { return std::clamp(samples / 10, 20, 200); }

double BallVolume(int dimension, double radius) {
  // 3-D: 4/3 pi r^3; 6-D: pi^3/6 r^6.
  return (dimension == 3 ? 4.0 * M_PI / 3.0 : std::pow(M_PI, 3) / 6.0) *
         std::pow(radius, dimension);
}

AllocatorReach Exact(const std::string& name, const std::string& method, double volume,
                     double radius, const geom::AttainableSet& ams) {
  AllocatorReach out;
  out.allocator = name;
  out.method = method;
  out.volume = out.volume_upper = std::min(volume, ams.volume);
  out.volume_ratio = out.volume_ratio_upper =
      ams.volume > 0.0 ? std::min(1.0, out.volume / ams.volume) : 0.0;
  out.inscribed_radius = out.inscribed_radius_upper = std::min(radius, ams.inscribed_radius);
  return out;
}

// A bracket from proven parts: `inner` volume of certified reached polytopes, `outer` the AMS
// minus certified unreached ones, `radius_lower` a proven ball; the radius's upper bound from
// demands shown unreached along sampled directions.
AllocatorReach Bracket(const std::string& name, const Allocator& allocator,
                       const geom::AttainableSet& ams, int dimension, double inner, double outer,
                       double radius_lower, int directions) {
  AllocatorReach out;
  out.allocator = name;
  out.method = "bracket";
  out.samples = directions;
  double radius_upper = ams.inscribed_radius;
  for (const Eigen::VectorXd& d : Directions(dimension, directions)) {
    radius_upper = std::min(radius_upper, RadialReach(allocator, ams, d, 30).high);
  }
  out.inscribed_radius = std::min(radius_lower, radius_upper);
  out.inscribed_radius_upper = radius_upper;
  out.volume = std::min(std::max(inner, BallVolume(dimension, out.inscribed_radius)), ams.volume);
  out.volume_upper = std::clamp(outer, out.volume, ams.volume);
  if (ams.volume > 0.0) {
    out.volume_ratio = std::min(1.0, out.volume / ams.volume);
    out.volume_ratio_upper = std::clamp(out.volume_upper / ams.volume, out.volume_ratio, 1.0);
  }
  return out;
}

// Half-spaces a . M <= b, for a set that is their intersection; rows that vanish are dropped
// (their bound holds or fails for every M alike).
struct Halfspaces {
  int dimension = 0;
  std::vector<double> entries;  // row-major, `dimension` per row
  std::vector<double> bounds;
  std::vector<double> norms;

  std::size_t size() const { return bounds.size(); }
  Eigen::Map<const Eigen::VectorXd> Row(std::size_t k) const {
    return Eigen::Map<const Eigen::VectorXd>(entries.data() + k * dimension, dimension);
  }
  void Add(const Eigen::VectorXd& a, double b, double scale) {
    const double norm = a.norm();
    if (norm <= 1e-13 * scale) return;
    dimension = static_cast<int>(a.size());
    entries.insert(entries.end(), a.data(), a.data() + a.size());
    bounds.push_back(b);
    norms.push_back(norm);
  }
  bool Contains(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    for (std::size_t k = 0; k < size(); ++k) {
      if (Row(k).dot(x) > bounds[k]) return false;
    }
    return true;
  }
  double BallRadius() const {  // of the largest ball about the origin inside (<= 0: none)
    double r = HUGE_VAL;
    for (std::size_t k = 0; k < size(); ++k) r = std::min(r, bounds[k] / norms[k]);
    return r;
  }
  double DistanceLowerBound() const {  // from the origin, when outside: the farthest violated
    double d = 0.0;
    for (std::size_t k = 0; k < size(); ++k) d = std::max(d, -bounds[k] / norms[k]);
    return d;
  }
  // The volume (3-D by the dual hull, higher dimensions by geom's d-dimensional routine), with
  // `inside` strictly inside every half-space (shifted there, so the dual hull applies); -1 when
  // `inside` is not strictly inside or the set is unbounded.
  double Volume(const Eigen::Ref<const Eigen::VectorXd>& inside) const {
    Eigen::MatrixXd a(size(), dimension);
    Eigen::VectorXd b(size());
    for (std::size_t k = 0; k < size(); ++k) {
      a.row(k) = Row(k).transpose();
      b[k] = bounds[k] - Row(k).dot(inside);
      if (!(b[k] > 1e-12 * norms[k] * (1.0 + inside.norm()))) return -1.0;
    }
    return dimension == 3 ? geom::halfspace_intersection_volume(a, b)
                          : geom::halfspace_intersection_volume_d(a, b);
  }
};

// pinv's set { M : exists alpha >= 0, min <= P M + alpha N <= max } as half-spaces, when every
// entry of N is >= 0 and positive only on one-sided thrusters (then it is that intersection).
bool PinvHalfspaces(const AllocationProblem& problem, Halfspaces& out) {
  const internal::LiveColumns live = internal::live_columns(problem);
  const int d = problem.dimension();
  if (geom::exact_rank(live.columns) < d) return false;
  const Eigen::MatrixXd p = internal::pseudo_inverse(live.columns, d);
  std::vector<bool> two_sided;
  for (int k = 0; k < live.min.size(); ++k) two_sided.push_back(live.min[k] < 0.0);
  const auto null = geom::positive_null_vector(live.columns, two_sided);
  const int m = static_cast<int>(live.index.size());
  Eigen::VectorXd n = null ? *null : Eigen::VectorXd::Zero(m);
  for (int k = 0; k < m; ++k) {
    if (n[k] < 0.0 || (n[k] > 0.0 && live.min[k] < 0.0)) return false;
  }
  const double scale = 1.0 + p.norm();
  for (int j = 0; j < m; ++j) {
    const Eigen::VectorXd pj = p.row(j).transpose();
    if (n[j] == 0.0) {
      out.Add(pj, live.max[j], scale);    // P_j M <= max_j
      out.Add(-pj, -live.min[j], scale);  // P_j M >= min_j
      continue;
    }
    out.Add(pj, live.max[j], scale);  // alpha = 0 keeps T_j <= max_j
    for (int i = 0; i < m; ++i) {
      if (i == j || n[i] <= 0.0) continue;
      // (min_i - P_i M) / N_i <= (max_j - P_j M) / N_j
      out.Add(pj / n[j] - p.row(i).transpose() / n[i], live.max[j] / n[j] - live.min[i] / n[i],
              scale);
    }
  }
  return out.size() > 0 && out.BallRadius() > 0.0;
}

// rpi's saturation pattern at M (which thrusters each round saturates, and at which bound), the
// polytope of every demand with that pattern, and whether it ends reached: the same decisions
// as the allocator (alloc/rpi.cpp) with each round's solution affine in M.
struct RpiPiece {
  std::string key;
  Halfspaces region;
  bool reached = false;
};
struct FreeInverse {
  int rank = 0;
  Eigen::MatrixXd inverse;
};
using InverseCache = std::map<std::vector<bool>, FreeInverse>;
RpiPiece TraceRpi(const internal::LiveColumns& live, const Eigen::VectorXd& demand,
                  InverseCache& cache) {
  const int m = static_cast<int>(live.index.size());
  const int d = static_cast<int>(live.columns.rows());
  RpiPiece piece;
  Eigen::VectorXd t = Eigen::VectorXd::Zero(m);
  std::vector<bool> fixed(m, false);
  for (int round = 0; round <= m; ++round) {
    std::vector<int> free;
    Eigen::VectorXd offset = Eigen::VectorXd::Zero(d);  // sum of the fixed columns' thrust
    for (int k = 0; k < m; ++k) {
      if (fixed[k]) {
        offset += live.columns.col(k) * t[k];
      } else {
        free.push_back(k);
      }
    }
    if (free.empty()) break;
    auto entry = cache.find(fixed);
    if (entry == cache.end()) {
      Eigen::MatrixXd b(d, free.size());
      for (std::size_t j = 0; j < free.size(); ++j) b.col(j) = live.columns.col(free[j]);
      const int r = geom::exact_rank(b);
      entry = cache.emplace(fixed, FreeInverse{r, internal::pseudo_inverse(b, r)}).first;
    }
    const int rank = entry->second.rank;
    const Eigen::MatrixXd& p = entry->second.inverse;
    const Eigen::VectorXd solution = p * (demand - offset);
    const double scale = 1.0 + p.norm();
    bool violated = false;
    for (std::size_t j = 0; j < free.size(); ++j) {
      const int k = free[j];
      const Eigen::VectorXd a = p.row(j).transpose();
      const double shift = a.dot(offset);  // T_k = a . M - shift
      if (solution[j] < live.min[k]) {
        piece.region.Add(a, live.min[k] + shift, scale);
        t[k] = live.min[k];
        piece.key += "-" + std::to_string(k);
      } else if (solution[j] > live.max[k]) {
        piece.region.Add(-a, -(live.max[k] + shift), scale);
        t[k] = live.max[k];
        piece.key += "+" + std::to_string(k);
      } else {
        piece.region.Add(a, live.max[k] + shift, scale);
        piece.region.Add(-a, -(live.min[k] + shift), scale);
        t[k] = solution[j];
        continue;
      }
      fixed[k] = true;
      violated = true;
    }
    piece.key += "|";
    if (!violated) {
      piece.reached = rank == d;
      return piece;
    }
  }
  piece.reached = false;  // every thruster saturated: a residual except on a null set
  return piece;
}

// rpi in 3-D: the finite union of pattern polytopes, found from `samples` demands uniform in the
// AMS. Each piece found is verified by the allocator at the demand that found it; their volumes
// are exact (up to round-off). Complete when reached + unreached pieces fill the AMS.
// rpi pieces whose volume is computed above three dimensions (each a 6-D polytope volume).
constexpr int kRpiPiecesHighDimension = 300;

// The 3-D polytope rpi's demands are drawn from, { x : normals x < offsets } (the AMS itself, or
// a pure-torque / pure-force slice of the wrench set), with the map of its points to the
// allocator's demands (`embed`, D x 3; empty for the identity) and a bounding box.
struct Container3 {
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
  double volume = 0.0;
  double inscribed_radius = 0.0;
  Eigen::Vector3d low = Eigen::Vector3d::Zero(), high = Eigen::Vector3d::Zero();
  Eigen::MatrixXd embed;

  bool Inside(const Eigen::Vector3d& x) const {
    for (std::size_t k = 0; k < normals.size(); ++k) {
      if (!(normals[k].dot(x) < offsets[k])) return false;
    }
    return true;
  }
  Eigen::VectorXd Demand(const Eigen::Vector3d& x) const {
    return embed.size() == 0 ? Eigen::VectorXd(x) : Eigen::VectorXd(embed * x);
  }
  // A piece's half-spaces in the allocator's space, restricted to the container's points.
  Halfspaces Restrict(const Halfspaces& h) const {
    if (embed.size() == 0) return h;
    Halfspaces out;
    for (std::size_t k = 0; k < h.size(); ++k) {
      out.Add(embed.transpose() * h.Row(k), h.bounds[k], h.norms[k]);
    }
    return out;
  }
};

// Every lower bound 0 (one-sided jets): rpi is then positively homogeneous below the upper bounds.
bool FromZero(const internal::LiveColumns& live) { return (live.min.array() == 0.0).all(); }

// What the patterns found inside a 3-D container prove.
struct RpiFound {
  double inner = 0.0, unreached = 0.0, radius_lower = HUGE_VAL, origin_ball = 0.0;
  // Every lower bound 0: the reached lower-saturation cones at the origin (volume in the cube
  // [-1, 1]^3) and the nearest half-space cutting them.
  double origin_cones = 0.0, origin_cut = HUGE_VAL;
  bool zero_radius = false;
  int pieces = 0;
};

// rpi's saturation-pattern polytopes found from `samples` demands uniform in the container
// (by rejection from its box). Each piece found is verified by the allocator at the demand that
// found it; their volumes are exact (up to round-off).
RpiFound RpiPieces3(const Allocator& rpi, const internal::LiveColumns& live, const Container3& c,
                    int samples) {
  RpiFound f;
  // With every lower bound 0, rpi is positively homogeneous below the upper bounds: a demand
  // left unreached by lower-bound saturations alone is unreached all the way down its ray, so
  // no ball about the origin is reached (radius exactly 0).
  const bool from_zero = FromZero(live);
  std::set<std::string> seen;  // the patterns found
  InverseCache inverses;
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Demands inside a piece already found are skipped before tracing, so the budget goes to
  // the part not yet covered; it stops once the pieces fill the container.
  // (Largest first: a uniform demand most likely falls in a large piece.)
  std::vector<std::pair<double, Halfspaces>> found;
  const auto covered = [&](const Eigen::Vector3d& x) {
    for (const auto& entry : found) {
      if (entry.second.Contains(x)) return true;
    }
    return false;
  };
  for (int drawn = 0, tries = 0; drawn < samples && tries < 100 * samples; ++tries) {
    if (f.inner + f.unreached >= c.volume * (1.0 - 1e-9)) break;
    Eigen::Vector3d x;
    for (int r = 0; r < 3; ++r) x[r] = c.low[r] + (c.high[r] - c.low[r]) * unit(rng);
    if (!c.Inside(x) || covered(x)) continue;
    ++drawn;
    const Eigen::VectorXd demand = c.Demand(x);
    const RpiPiece traced = TraceRpi(live, demand, inverses);
    if (seen.count(traced.key)) continue;
    if (traced.reached != Reaches(rpi, demand)) continue;  // not as modelled: left undiscovered
    Halfspaces region = c.Restrict(traced.region);
    if (!traced.reached) {
      for (std::size_t k = 0; k < c.normals.size(); ++k) {
        region.Add(Eigen::VectorXd(c.normals[k]), c.offsets[k], 1.0);
      }
    }
    const bool lower_only = traced.key.find('+') == std::string::npos;
    if (from_zero && !traced.reached && lower_only) f.zero_radius = true;
    const double volume = region.Volume(x);
    if (volume < 0.0) continue;
    seen.insert(traced.key);
    const auto at = std::upper_bound(
        found.begin(), found.end(), volume,
        [](double v, const std::pair<double, Halfspaces>& entry) { return v > entry.first; });
    found.insert(at, {volume, region});
    ++f.pieces;
    if (!traced.reached) {
      f.unreached += volume;
      f.radius_lower = std::min(f.radius_lower, region.DistanceLowerBound());
      continue;
    }
    f.inner += volume;
    if (region.BallRadius() > 0.0) f.origin_ball = std::max(f.origin_ball, region.BallRadius());
    if (from_zero && lower_only) {
      // Lower-bound saturations only: near the origin the piece is the cone of its half-spaces
      // through the origin (bound 0), cut by the others (bound > 0).
      Halfspaces cone;
      double cut = HUGE_VAL;
      for (std::size_t k = 0; k < region.size(); ++k) {
        if (region.bounds[k] == 0.0) {
          cone.Add(Eigen::VectorXd(region.Row(k)), 0.0, 1.0);
        } else {
          cut = std::min(cut, region.bounds[k] / region.norms[k]);
        }
      }
      for (int r = 0; r < 3; ++r) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(3);
        e[r] = 1.0;
        cone.Add(e, 1.0, 1.0);
        cone.Add(-e, 1.0, 1.0);
      }
      const double solid = cone.Volume(0.5 * x / x.cwiseAbs().maxCoeff());
      if (solid > 0.0 && cut > 0.0) {
        f.origin_cones += solid;
        f.origin_cut = std::min(f.origin_cut, cut);
      }
    }
  }
  return f;
}

// The ball about the origin the pieces prove: it avoids every unreached piece (complete), lies
// in one reached piece around the origin, or in the union of the reached cones at the origin
// once they fill every direction (their volumes in the cube [-1, 1]^3 sum to its 8, to 1e-9).
double ProvenBall(const RpiFound& f, bool complete, double container_radius) {
  double ball = complete ? std::max(f.origin_ball, std::min(f.radius_lower, container_radius))
                         : f.origin_ball;
  if (!f.zero_radius && f.origin_cones >= 8.0 * (1.0 - 1e-9)) {
    ball = std::max(ball, std::min(f.origin_cut, container_radius));
  }
  return ball;
}

AllocatorReach RpiReach(const AllocationProblem& problem, const geom::AttainableSet& ams,
                        int samples) {
  const std::unique_ptr<Allocator> rpi = make_allocator("rpi", problem);
  const internal::LiveColumns live = internal::live_columns(problem);
  const int d = problem.dimension();
  RpiFound found;
  std::set<std::string> seen;  // the patterns found (6-D)
  if (d == 3) {
    // The AMS with its bounding box, for uniform demands by rejection.
    Container3 c;
    for (const geom::AttainableFacet& f : ams.facets) {
      c.normals.emplace_back(f.normal[0], f.normal[1], f.normal[2]);
      c.offsets.push_back(f.offset);
    }
    c.volume = ams.volume;
    c.inscribed_radius = ams.inscribed_radius;
    for (int k = 0; k < live.columns.cols(); ++k) {
      for (int r = 0; r < 3; ++r) {
        const double a = live.columns(r, k) * live.min[k], b = live.columns(r, k) * live.max[k];
        c.low[r] += std::min(a, b);
        c.high[r] += std::max(a, b);
      }
    }
    found = RpiPieces3(*rpi, live, c, samples);
  } else {
    // Higher dimensions (the 6-D wrench space): demands are thrust combinations B u, u in the
    // thrust box, uniform or pulled towards a random corner of it (so the AMS's rim is reached
    // too): not uniform in the AMS, which the certificates below do not need. Each new reached
    // pattern's polytope is verified at its demand and its volume computed in 6-D: they are
    // disjoint, so their sum is a proven lower bound. Unreached patterns are only recorded (their
    // volume would need the AMS's thousands of facets in each polytope): the outer bound stays
    // the AMS. At most kRpiPiecesHighDimension volumes are computed (the largest pieces come
    // first, as a random demand most likely falls in one), and only for patterns of at most
    // 2 (m + d) half-spaces (m thrusters).
    InverseCache inverses;
    std::mt19937_64 rng(20261218);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const bool from_zero = FromZero(live);
    std::vector<Halfspaces> pieces_found;
    const int m = static_cast<int>(live.index.size());
    Eigen::VectorXd u(m);
    for (int drawn = 0; drawn < samples && found.pieces < kRpiPiecesHighDimension; ++drawn) {
      const double pull = drawn % 2 == 0 ? 0.0 : unit(rng);
      for (int k = 0; k < m; ++k) {
        const double corner = unit(rng) < 0.5 ? live.min[k] : live.max[k];
        const double uniform = live.min[k] + (live.max[k] - live.min[k]) * unit(rng);
        u[k] = pull * corner + (1.0 - pull) * uniform;
      }
      const Eigen::VectorXd x = live.columns * u;
      bool covered = false;
      for (const Halfspaces& h : pieces_found) covered = covered || h.Contains(x);
      if (covered) continue;
      RpiPiece piece = TraceRpi(live, x, inverses);
      if (seen.count(piece.key)) continue;
      if (piece.reached != Reaches(*rpi, x)) continue;  // not as modelled: left undiscovered
      seen.insert(piece.key);
      if (!piece.reached) {
        if (from_zero && piece.key.find('+') == std::string::npos) found.zero_radius = true;
        continue;
      }
      // A 6-D volume costs ~0.05 s for a polytope of ~2m half-spaces (the first rounds' patterns)
      // and ~1 s for the later, more degenerate ones: only the former count, within the cap.
      if (piece.region.size() > static_cast<std::size_t>(2 * m + 2 * d)) continue;
      const double volume = piece.region.Volume(x);
      if (volume < 0.0) continue;
      ++found.pieces;
      found.inner += volume;
      pieces_found.push_back(piece.region);
      if (piece.region.BallRadius() > 0.0) {
        found.origin_ball = std::max(found.origin_ball, piece.region.BallRadius());
      }
    }
  }
  const bool complete = found.inner + found.unreached >= ams.volume * (1.0 - 1e-9);
  const double ball = ProvenBall(found, complete, ams.inscribed_radius);
  AllocatorReach out = Bracket("rpi", *rpi, ams, d, found.inner, ams.volume - found.unreached, ball,
                               RadiusDirections(samples));
  out.pieces = found.pieces;
  if (found.zero_radius) {
    out.inscribed_radius = out.inscribed_radius_upper = 0.0;
    out.volume = std::min(found.inner, ams.volume);  // the ball bound no longer applies
  }
  if (complete) {
    out.method = "exact";
    // Reached pieces alone filling the AMS (nothing unreached found): the AMS itself.
    out.volume = out.volume_upper =
        found.unreached == 0.0 ? ams.volume : std::min(found.inner, ams.volume);
    out.volume_ratio = out.volume_ratio_upper = ams.volume > 0 ? out.volume / ams.volume : 0.0;
    if (out.inscribed_radius_upper - out.inscribed_radius <= 1e-9 * ams.inscribed_radius) {
      out.inscribed_radius_upper = out.inscribed_radius;
    }
    // The radius stays a bracket where the nearest unreached point is closer than the bound.
    if (!out.exact()) out.method = "bracket";
  }
  return out;
}

}  // namespace

namespace {

// A bound on the distance from any point of the unit sphere to the nearest net vertex: a point x
// of the sphere in the cone of triangle T lies |x - y| <= 1 - h_T from its radial projection y
// onto T's plane (h_T: the plane's distance from the centre), and y is within T's circumradius
// of a vertex of T. Rounded up by a relative 1e-12 for the arithmetic.
double NetCoveringRadius(const std::vector<Eigen::Vector3d>& v,
                         const std::vector<std::array<int, 3>>& triangles) {
  double worst = 0.0;
  for (const auto& [a, b, c] : triangles) {
    const Eigen::Vector3d ab = v[b] - v[a], ac = v[c] - v[a];
    const Eigen::Vector3d n = ab.cross(ac);
    const double h = std::abs(n.normalized().dot(v[a]));
    const double circumradius = ab.norm() * ac.norm() * (v[c] - v[b]).norm() / (2.0 * n.norm());
    worst = std::max(worst, 1.0 - h + circumradius);
  }
  return worst * (1.0 + 1e-12);
}

}  // namespace

namespace {

// The exact covering radius from enum's commands alone (no net): those within r + U of the origin
// for a guess U, doubled until the radius they give is at most U (then no command farther out can
// be nearer to a point of the sphere, and the value is the whole set's). False when too many
// commands lie near (kExactCoveringPoints; the search keeps at most 10 x that many partial sums).
bool ExactCoveringRadius(const AllocationProblem& problem, const AllocatorOptions& options,
                         double r, AllocatorReach& reach) {
  AllocatorOptions o = options;
  // The search below builds distinct sums near the sphere: its own limit, not the allocator's.
  o.enum_max_combinations = HUGE_VAL;
  double step = 0.0;  // one quantisation step of the largest column
  for (int i : problem.live()) {
    step = std::max(step, problem.columns.col(i).norm() * problem.max_thrust_N[i] /
                              std::max(1, options.enum_levels));
  }
  for (double u = std::max(step, 1e-12 * r); u < 1e6 * (r + step); u *= 2.0) {
    std::optional<std::vector<Eigen::VectorXd>> nearby;
    try {
      nearby = internal::enum_commands_within(problem, o, r + u, kExactCoveringSearchPoints);
    } catch (const geom::InputError&) {
      return false;  // too many commands to enumerate
    }
    if (!nearby) return false;
    std::vector<Eigen::Vector3d> points;
    for (const Eigen::VectorXd& v : *nearby) {
      if (v.norm() >= r - u) points.emplace_back(v[0], v[1], v[2]);
    }
    const std::optional<double> exact = geom::sphere_covering_radius(points, r);
    if (exact && *exact <= u) {
      reach.covering_radius = reach.covering_radius_upper = *exact;
      reach.covering_exact = true;
      reach.samples = 0;
      return true;
    }
  }
  return false;
}

}  // namespace

void enum_covering_radius(const AllocationProblem& problem, double sphere_radius,
                          const AllocatorOptions& options, AllocatorReach& reach, int level) {
  if (problem.dimension() != 3 || !(sphere_radius > 0.0)) return;
  AllocatorOptions o = options;
  o.enum_axis_weights = Eigen::VectorXd();  // the Euclidean nearest command
  std::unique_ptr<Allocator> allocator;
  try {
    allocator = make_allocator("enum", problem, o);
  } catch (const geom::InputError&) {
    // Too many commands to allocate at every net point: the exact path alone, if it can.
    if (ExactCoveringRadius(problem, o, sphere_radius, reach)) return;
    throw;
  }
  const geom::Icosphere sphere = geom::icosphere(level);
  const std::vector<Eigen::Vector3d>& net = sphere.vertices;
  double farthest = 0.0;
  for (const Eigen::Vector3d& u : net) {
    farthest = std::max(farthest, allocator->allocate(sphere_radius * u).residual.norm());
  }
  reach.covering_radius = farthest;
  reach.covering_radius_upper = farthest + sphere_radius * NetCoveringRadius(net, sphere.triangles);
  reach.samples = static_cast<int>(net.size());
  // The exact value: the sphere's nearest commands are within its radius plus the covering radius
  // of the origin, so the commands in that ball decide it.
  const std::optional<std::vector<Eigen::VectorXd>> near = internal::enum_commands_within(
      problem, o, (sphere_radius + reach.covering_radius_upper) * (1.0 + 1e-9),
      kExactCoveringPoints);
  if (!near) return;
  // Commands deeper inside than the radius less that bound are nobody's nearest on the sphere.
  const double inner = sphere_radius - reach.covering_radius_upper * (1.0 + 1e-9);
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::VectorXd& v : *near) {
    if (v.norm() >= inner) points.emplace_back(v[0], v[1], v[2]);
  }
  const std::optional<double> exact = geom::sphere_covering_radius(points, sphere_radius);
  if (!exact) return;
  // It lies in the bracket up to the rounding of both (a point of the net is a point of the
  // sphere): anything else is a defect, not a result.
  if (*exact < reach.covering_radius * (1.0 - 1e-9) - 1e-15 ||
      *exact > reach.covering_radius_upper * (1.0 + 1e-9) + 1e-15) {
    throw std::logic_error("enum covering radius " + std::to_string(*exact) +
                           " outside its bracket [" + std::to_string(reach.covering_radius) + ", " +
                           std::to_string(reach.covering_radius_upper) + "]");
  }
  reach.covering_radius = reach.covering_radius_upper =
      std::clamp(*exact, reach.covering_radius, reach.covering_radius_upper);
  reach.covering_exact = true;
}

std::vector<double> reach_radii(const Allocator& allocator, const geom::AttainableSet& ams,
                                const std::vector<Eigen::Vector3d>& directions) {
  std::vector<double> radii(directions.size(), 0.0);
  if (!ams.origin_interior) return radii;
  for (std::size_t k = 0; k < directions.size(); ++k) {
    radii[k] = RadialReach(allocator, ams, Eigen::VectorXd(directions[k]), 40).low;
  }
  return radii;
}

AllocatorReach allocator_reach(const std::string& name, const AllocationProblem& problem,
                               const geom::AttainableSet& ams, int samples,
                               const AllocatorOptions& options) {
  if (name == "enum") return Exact(name, "finite set", 0.0, 0.0, ams);
  const std::unique_ptr<Allocator> allocator = make_allocator(name, problem, options);
  if (problem.live().empty() || !ams.origin_interior || ams.dimension < problem.dimension()) {
    // Nothing, or a set that does not surround the origin: no ball and (flat) no volume.
    AllocatorReach out = Exact(name, "exact", 0.0, 0.0, ams);
    out.volume = out.volume_upper = out.volume_ratio = out.volume_ratio_upper = 0.0;
    return out;
  }
  const int d = problem.dimension();
  if (name == "lp" || name == "direct" ||
      (name == "qp" && options.qp_thrust_weight <= kLexicographicThrustWeight)) {
    return Exact(name, "exact (= AMS)", ams.volume, ams.inscribed_radius, ams);
  }
  if (name == "pinv") {
    Halfspaces h;
    if (PinvHalfspaces(problem, h)) {
      const double radius = h.BallRadius();
      const double volume = h.Volume(Eigen::VectorXd::Zero(d));
      if (volume >= 0.0) return Exact(name, "exact", volume, radius, ams);
      AllocatorReach out = Bracket(name, *allocator, ams, d, 0.0, ams.volume, radius, 0);
      out.inscribed_radius = out.inscribed_radius_upper = std::min(radius, ams.inscribed_radius);
      return out;
    }
  }
  if (name == "rpi") return RpiReach(problem, ams, samples);
  return Bracket(name, *allocator, ams, d, 0.0, ams.volume, 0.0, RadiusDirections(samples));
}

AllocatorReach rpi_pure_reach(const AllocationProblem& problem, const geom::PureSet& pure,
                              int samples) {
  AllocatorReach out;
  out.allocator = "rpi";
  out.method = "exact";
  if (problem.dimension() != 6 || pure.status != geom::PureStatus::kFull || !(pure.volume > 0.0) ||
      problem.live().empty()) {
    return out;  // nothing of volume to reach: all zero, exact
  }
  const std::unique_ptr<Allocator> rpi = make_allocator("rpi", problem);
  const internal::LiveColumns live = internal::live_columns(problem);
  Container3 c;
  for (int k = 0; k < pure.facet_normals.cols(); ++k) {
    c.normals.emplace_back(pure.facet_normals.col(k));
    c.offsets.push_back(pure.facet_offsets[k]);
  }
  c.volume = pure.volume;
  c.inscribed_radius = pure.origin_interior ? pure.inscribed_radius : 0.0;
  c.low = pure.vertices.rowwise().minCoeff();
  c.high = pure.vertices.rowwise().maxCoeff();
  c.embed = Eigen::MatrixXd::Zero(6, 3);
  c.embed.block<3, 3>(pure.kind == geom::PureKind::kTorque ? 3 : 0, 0).setIdentity();
  const RpiFound found = RpiPieces3(*rpi, live, c, samples);
  const bool complete = found.inner + found.unreached >= c.volume * (1.0 - 1e-9);
  double ball = pure.origin_interior ? ProvenBall(found, complete, c.inscribed_radius) : 0.0;
  // The radius's upper bound: the nearest demand shown unreached along sampled directions, by
  // bisection up to the slice's boundary.
  double upper = c.inscribed_radius;
  if (pure.origin_interior) {
    for (const Eigen::VectorXd& d : Directions(3, RadiusDirections(samples))) {
      double outer = HUGE_VAL;
      for (std::size_t k = 0; k < c.normals.size(); ++k) {
        const double along = c.normals[k].dot(d);
        if (along > 0.0) outer = std::min(outer, c.offsets[k] / along);
      }
      const Eigen::Vector3d dir = d;
      const auto reaches = [&](double r) { return Reaches(*rpi, c.Demand(r * dir)); };
      upper = std::min(upper, Bisect(reaches, outer, 30).high);
    }
  }
  if (found.zero_radius) ball = upper = 0.0;
  ball = std::min(ball, upper);
  out.pieces = found.pieces;
  out.samples = RadiusDirections(samples);
  out.inscribed_radius = ball;
  out.inscribed_radius_upper = upper;
  const double inner = found.zero_radius ? found.inner : std::max(found.inner, BallVolume(3, ball));
  // Reached pieces alone filling the set (nothing unreached found): the set itself.
  out.volume = complete && found.unreached == 0.0 ? c.volume : std::min(inner, c.volume);
  out.volume_upper =
      complete ? out.volume : std::clamp(c.volume - found.unreached, out.volume, c.volume);
  out.volume_ratio = out.volume / c.volume;
  out.volume_ratio_upper = std::clamp(out.volume_upper / c.volume, out.volume_ratio, 1.0);
  if (complete && upper - ball <= 1e-9 * std::max(c.inscribed_radius, 1e-300)) {
    out.inscribed_radius_upper = out.inscribed_radius;
  }
  out.method = out.exact() ? "exact" : "bracket";
  return out;
}

AllocatorReach shifted_allocator_reach(const std::string& name, const AllocationProblem& problem,
                                       const geom::AttainableSet& controlled,
                                       const geom::AttainableSet& ams, const Eigen::VectorXd& shift,
                                       int samples, const AllocatorOptions& options) {
  if (name == "enum") return Exact(name, "finite set", 0.0, 0.0, ams);
  const int d = problem.dimension();
  if (problem.live().empty() || !ams.origin_interior || ams.dimension < d) {
    AllocatorReach out = Exact(name, "exact", 0.0, 0.0, ams);
    out.volume = out.volume_upper = out.volume_ratio = out.volume_ratio_upper = 0.0;
    return out;
  }
  if (name == "lp" || name == "direct" ||
      (name == "qp" && options.qp_thrust_weight <= kLexicographicThrustWeight)) {
    return Exact(name, "exact (= AMS)", ams.volume, ams.inscribed_radius, ams);
  }
  if (name == "pinv" && d == 3) {
    Halfspaces h;
    if (PinvHalfspaces(problem, h)) {
      // { x : a (x - shift) <= b }: each bound grows by a . shift.
      for (std::size_t k = 0; k < h.size(); ++k) h.bounds[k] += h.Row(k).dot(shift);
      const double radius = std::max(0.0, h.BallRadius());
      const double volume = radius > 0.0 ? h.Volume(Eigen::Vector3d::Zero()) : -1.0;
      if (volume >= 0.0) return Exact(name, "exact", volume, radius, ams);
    }
  }
  AllocatorReach out;
  if (controlled.origin_interior && controlled.dimension == d) {
    out = allocator_reach(name, problem, controlled, samples, options);
  } else {
    out.allocator = name;
    out.volume = out.volume_ratio = out.inscribed_radius = 0.0;
    out.volume_upper = ams.volume;
    out.volume_ratio_upper = 1.0;
    out.inscribed_radius_upper = ams.inscribed_radius;
  }
  out.method = "bracket";
  const double s = shift.norm();
  out.inscribed_radius = std::max(0.0, out.inscribed_radius - s);
  out.inscribed_radius_upper = std::min(ams.inscribed_radius, out.inscribed_radius_upper + s);
  out.inscribed_radius = std::min(out.inscribed_radius, out.inscribed_radius_upper);
  return out;
}

std::optional<std::pair<Eigen::MatrixXd, Eigen::VectorXd>> pinv_halfspaces(
    const AllocationProblem& problem) {
  Halfspaces h;
  if (problem.dimension() != 3 || !PinvHalfspaces(problem, h)) return std::nullopt;
  Eigen::MatrixXd a(static_cast<Eigen::Index>(h.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(h.size()));
  for (std::size_t k = 0; k < h.size(); ++k) {
    a.row(static_cast<Eigen::Index>(k)) = h.Row(k).transpose();
    b[static_cast<Eigen::Index>(k)] = h.bounds[k];
  }
  return std::pair{a, b};
}

}  // namespace thrustspace::alloc
