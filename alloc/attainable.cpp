#include "alloc/attainable.h"

#include <cmath>
#include <random>

#include "alloc/internal/allocators.h"
#include "geom/algebraic_feasibility.h"
#include "geom/halfspace_volume.h"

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

double RadialReach(const Allocator& allocator, const geom::AttainableSet& ams,
                   const Eigen::VectorXd& d) {
  const double outer = AmsRadius(ams, d);
  if (Reaches(allocator, outer * (1.0 - 1e-9) * d)) return outer;
  double low = 0.0, high = outer;
  for (int k = 0; k < 40 && high - low > 1e-12 * outer; ++k) {
    const double mid = 0.5 * (low + high);
    (Reaches(allocator, mid * d) ? low : high) = mid;
  }
  return low;
}

double BallVolumeFactor(int dimension) {
  // Volume = (|S^{D-1}| / D) mean(rho^D): |S^2| = 4 pi, |S^5| = pi^3.
  return dimension == 3 ? 4.0 * M_PI / 3.0 : std::pow(M_PI, 3) / 6.0;
}

double SampledVolume(const Allocator& allocator, const geom::AttainableSet& ams, int dimension,
                     int samples, double* inscribed) {
  double sum = 0.0;
  double smallest = HUGE_VAL;
  for (const Eigen::VectorXd& d : Directions(dimension, samples)) {
    const double r = RadialReach(allocator, ams, d);
    sum += std::pow(r, dimension);
    smallest = std::min(smallest, r);
  }
  if (inscribed) *inscribed = smallest;
  return BallVolumeFactor(dimension) * sum / samples;
}

// pinv's set { M : exists alpha >= 0, min <= P M + alpha N <= max } as half-spaces a . M <= b,
// when every entry of N is >= 0 (one-sided thrusters). Empty when it is not such a polytope.
bool PinvHalfspaces(const AllocationProblem& problem, Eigen::MatrixXd& a, Eigen::VectorXd& b) {
  const internal::LiveColumns live = internal::live_columns(problem);
  if (problem.dimension() != 3 || geom::exact_rank(live.columns) < 3) return false;
  const Eigen::MatrixXd p = internal::pseudo_inverse(live.columns, 3);
  std::vector<bool> two_sided;
  for (int k = 0; k < live.min.size(); ++k) two_sided.push_back(live.min[k] < 0.0);
  const auto null = geom::positive_null_vector(live.columns, two_sided);
  const int m = static_cast<int>(live.index.size());
  Eigen::VectorXd n = null ? *null : Eigen::VectorXd::Zero(m);
  for (int k = 0; k < m; ++k) {
    if (n[k] < 0.0 || (n[k] > 0.0 && live.min[k] < 0.0)) return false;
  }
  std::vector<Eigen::Vector3d> rows;
  std::vector<double> bounds;
  for (int j = 0; j < m; ++j) {
    const Eigen::Vector3d pj = p.row(j).transpose();
    if (n[j] == 0.0) {
      rows.push_back(pj), bounds.push_back(live.max[j]);    // P_j M <= max_j
      rows.push_back(-pj), bounds.push_back(-live.min[j]);  // P_j M >= min_j
      continue;
    }
    rows.push_back(pj), bounds.push_back(live.max[j]);  // alpha = 0 keeps T_j <= max_j
    for (int i = 0; i < m; ++i) {
      if (i == j || n[i] <= 0.0) continue;
      // (min_i - P_i M) / N_i <= (max_j - P_j M) / N_j
      rows.push_back(pj / n[j] - p.row(i).transpose() / n[i]);
      bounds.push_back(live.max[j] / n[j] - live.min[i] / n[i]);
    }
  }
  // Rows that vanish (identical rows of P) bound nothing.
  std::vector<int> keep;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (rows[k].norm() > 1e-14 * (1.0 + p.norm())) keep.push_back(static_cast<int>(k));
  }
  a.resize(keep.size(), 3);
  b.resize(keep.size());
  for (std::size_t k = 0; k < keep.size(); ++k) {
    a.row(k) = rows[keep[k]].transpose();
    b[k] = bounds[keep[k]];
  }
  return (b.array() > 0.0).all();
}

}  // namespace

std::vector<double> reach_radii(const Allocator& allocator, const geom::AttainableSet& ams,
                                const std::vector<Eigen::Vector3d>& directions) {
  std::vector<double> radii(directions.size(), 0.0);
  if (!ams.origin_interior) return radii;
  for (std::size_t k = 0; k < directions.size(); ++k) {
    radii[k] = RadialReach(allocator, ams, Eigen::VectorXd(directions[k]));
  }
  return radii;
}

AllocatorReach sampled_reach(const Allocator& allocator, const AllocationProblem& problem,
                             const geom::AttainableSet& ams, int samples) {
  AllocatorReach out;
  out.allocator = allocator.name();
  out.method = "sampled";
  out.samples = samples;
  if (!ams.origin_interior || ams.dimension < problem.dimension()) return out;
  const int d = problem.dimension();
  out.volume = SampledVolume(allocator, ams, d, samples, &out.inscribed_radius);
  // A reach that bisection drove to its floor is no reach at all.
  if (out.inscribed_radius < 1e-9 * ams.inscribed_radius) out.inscribed_radius = 0.0;
  const double half = SampledVolume(allocator, ams, d, std::max(1, samples / 2), nullptr);
  out.volume_error = std::abs(out.volume - half);
  out.volume_ratio = ams.volume > 0.0 ? out.volume / ams.volume : 0.0;
  return out;
}

AllocatorReach allocator_reach(const std::string& name, const AllocationProblem& problem,
                               const geom::AttainableSet& ams, int samples,
                               const AllocatorOptions& options) {
  if (problem.live().empty()) {  // every thruster failed: the set is the origin alone
    AllocatorReach out;
    out.allocator = name;
    out.method = "exact (no live thrusters)";
    return out;
  }
  if (name == "pinv") {
    Eigen::MatrixXd a;
    Eigen::VectorXd b;
    if (PinvHalfspaces(problem, a, b)) {
      AllocatorReach out;
      out.allocator = name;
      out.method = "exact polytope";
      out.volume = geom::halfspace_intersection_volume(a, b);
      out.volume_ratio = ams.volume > 0.0 ? out.volume / ams.volume : 0.0;
      out.inscribed_radius = HUGE_VAL;
      for (int k = 0; k < a.rows(); ++k) {
        out.inscribed_radius = std::min(out.inscribed_radius, b[k] / a.row(k).norm());
      }
      return out;
    }
  }
  const std::unique_ptr<Allocator> allocator = make_allocator(name, problem, options);
  return sampled_reach(*allocator, problem, ams, samples);
}

}  // namespace thrustspace::alloc
