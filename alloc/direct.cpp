// direct: Durham's direct allocation on the exact attainable set. The desired direction is scaled
// to the AMS boundary; the facet it meets fixes every thruster off the facet's plane at its bound,
// and the thrusters in the plane are solved within the facet. Inside the AMS the boundary solution
// is scaled back toward a preimage of zero, so the direction is kept and all of the AMS is reached.
#include <cmath>

#include "alloc/box_qp.h"
#include "alloc/internal/allocators.h"
#include "geom/attainable_set.h"

namespace thrustspace::alloc::internal {
namespace {

class Direct final : public Allocator {
 public:
  explicit Direct(const AllocationProblem& problem) : problem_(problem) {
    geom::AttainableSetOptions options;
    options.space = problem.space;
    options.vertices = false;
    for (int i = 0; i < problem.thrusters(); ++i) {
      if (problem.failed[i]) options.failed.push_back(i);
    }
    const geom::AttainableSet ams = geom::attainable_set(problem.layout, options);
    interior_ = ams.origin_interior;
    const int f = static_cast<int>(ams.facets.size());
    double entries = 0.0;
    normals_.resize(f, problem.dimension());
    offsets_.resize(f);
    for (int k = 0; k < f; ++k) {
      normals_.row(k) = ams.facets[k].normal.transpose();
      offsets_[k] = ams.facets[k].offset;
      const geom::AttainableFacet facet = ams.facets[k];
      facets_.push_back({{facet.at_max.begin(), facet.at_max.end()},
                         {facet.at_min.begin(), facet.at_min.end()},
                         {facet.free.begin(), facet.free.end()}});
      entries += static_cast<double>(facet.free.size()) * (problem.dimension() + facet.free.size());
    }
    // Each facet's fixed thrust and its free thrusters' least-squares system, prepared once when
    // they fit in memory (every call then solves only the small box QP; a 6-D set of many jets,
    // with millions of facets, builds them per call instead).
    if (entries <= kMaxPreparedEntries) {
      for (int k = 0; k < f; ++k) prepared_.push_back(Prepare(facets_[k]));
    }
    // A preimage of 0 near the middle of the box (all zero for one-sided thrusters).
    zero_ = Eigen::VectorXd::Zero(problem.thrusters())
                .cwiseMax(problem.min_thrust_N)
                .cwiseMin(problem.max_thrust_N);
    for (int i = 0; i < problem.thrusters(); ++i) {
      if (problem.failed[i]) zero_[i] = 0.0;
    }
  }
  const char* name() const override { return "direct"; }

  Allocation allocate(const Eigen::Ref<const Eigen::VectorXd>& desired) const override {
    const double size = desired.norm();
    if (size == 0.0) return finish(problem_, zero_, desired);
    if (!interior_) {
      Allocation a = finish(problem_, zero_, desired);
      a.status = AllocationStatus::kInfeasible;
      a.why =
          "the attainable set does not contain the origin in its interior (not positively "
          "spanning): direct allocation needs it";
      return a;
    }
    const Eigen::VectorXd d = desired / size;
    // The boundary: lambda = min over facets facing d of offset / (n . d).
    double lambda = HUGE_VAL;
    int hit = -1;
    const Eigen::VectorXd along = normals_ * d;
    for (int k = 0; k < along.size(); ++k) {
      if (along[k] > 0.0) {
        const double l = offsets_[k] / along[k];
        if (l < lambda) lambda = l, hit = k;
      }
    }
    const Eigen::VectorXd boundary = BoundaryThrust(hit, lambda * d);
    if (size <= lambda * (1.0 + 1e-12)) {
      const double ratio = size / lambda;
      return finish(problem_, zero_ + ratio * (boundary - zero_), desired);
    }
    return finish(problem_, boundary, desired,
                  "beyond the attainable set: the direction kept at its boundary");
  }

 private:
  struct Facet {
    std::vector<int> at_max, at_min, free;
  };

  // A facet's thrusters off its plane at their bounds, and the free ones' regularised
  // least-squares system min |B t - rest|^2 + epsilon |t - middle|^2 within their bounds.
  struct Prepared {
    Eigen::VectorXd fixed;           // n: the off-plane thrusters at their bounds, 0 elsewhere
    Eigen::VectorXd fixed_achieved;  // D: columns * fixed
    Eigen::MatrixXd bt;              // m x D: the free columns, transposed
    Eigen::MatrixXd h;               // m x m: B^T B + epsilon I
    Eigen::VectorXd lower, upper, regularisation;  // m; regularisation = epsilon * middle
  };
  static constexpr double kMaxPreparedEntries = 4e6;

  Prepared Prepare(const Facet& facet) const {
    Prepared p;
    p.fixed = Eigen::VectorXd::Zero(problem_.thrusters());
    for (int i : facet.at_max) p.fixed[i] = problem_.max_thrust_N[i];
    for (int i : facet.at_min) p.fixed[i] = problem_.min_thrust_N[i];
    p.fixed_achieved = problem_.columns * p.fixed;
    const int m = static_cast<int>(facet.free.size());
    Eigen::MatrixXd b(problem_.dimension(), m);
    p.lower.resize(m);
    p.upper.resize(m);
    for (int j = 0; j < m; ++j) {
      const int i = facet.free[j];
      b.col(j) = problem_.columns.col(i);
      p.lower[j] = problem_.min_thrust_N[i];
      p.upper[j] = problem_.max_thrust_N[i];
    }
    // The thrusters in the facet's plane reach `rest` within the facet (a 2-D zonotope in 3-D):
    // bounded least squares, slightly regularised toward the middle of their ranges.
    const double epsilon = 1e-14 * (1.0 + b.squaredNorm());
    p.bt = b.transpose();
    p.h = p.bt * b + epsilon * Eigen::MatrixXd::Identity(m, m);
    p.regularisation = epsilon * 0.5 * (p.lower + p.upper);
    return p;
  }

  Eigen::VectorXd BoundaryThrust(int k, const Eigen::VectorXd& point) const {
    const Facet& facet = facets_[k];
    const Prepared built = prepared_.empty() ? Prepare(facet) : Prepared{};
    const Prepared& p = prepared_.empty() ? built : prepared_[static_cast<std::size_t>(k)];
    Eigen::VectorXd t = p.fixed;
    if (facet.free.empty()) return t;
    const Eigen::VectorXd g = p.bt * (point - p.fixed_achieved) + p.regularisation;
    const Eigen::VectorXd solution = box_qp(p.h, g, p.lower, p.upper);
    for (std::size_t j = 0; j < facet.free.size(); ++j)
      t[facet.free[j]] = solution[static_cast<Eigen::Index>(j)];
    return t;
  }

  const AllocationProblem problem_;
  bool interior_ = false;
  Eigen::MatrixXd normals_;
  Eigen::VectorXd offsets_;
  std::vector<Facet> facets_;
  std::vector<Prepared> prepared_;  // per facet, or empty (then built per call)
  Eigen::VectorXd zero_;
};

}  // namespace

std::unique_ptr<Allocator> make_direct(const AllocationProblem& problem) {
  return std::make_unique<Direct>(problem);
}

}  // namespace thrustspace::alloc::internal
