// pinv: the generalised inverse made feasible for one-sided thrusters by the smallest multiple of a
// positive null-space vector (paper 1, "Control allocator"; Servidia and Pena).
#include <algorithm>

#include "alloc/internal/allocators.h"
#include "geom/algebraic_feasibility.h"

namespace thrustspace::alloc::internal {
namespace {

class Pinv final : public Allocator {
 public:
  explicit Pinv(const AllocationProblem& problem)
      : problem_(problem), live_(live_columns(problem)) {
    rank_ = geom::exact_rank(live_.columns);
    inverse_ = pseudo_inverse(live_.columns, rank_);
    std::vector<bool> two_sided;
    for (int k = 0; k < live_.min.size(); ++k) two_sided.push_back(live_.min[k] < 0.0);
    const auto n = live_.columns.cols() > 0 ? geom::positive_null_vector(live_.columns, two_sided)
                                            : std::nullopt;
    if (n) null_ = *n;
  }
  const char* name() const override { return "pinv"; }

  Allocation allocate(const Eigen::Ref<const Eigen::VectorXd>& desired) const override {
    Eigen::VectorXd t = inverse_ * desired;
    if (null_.size() > 0) {
      // The smallest alpha >= 0 that lifts every one-sided thruster to its lower bound.
      double alpha = 0.0;
      for (int k = 0; k < t.size(); ++k) {
        if (null_[k] > 0.0 && live_.min[k] >= 0.0) {
          alpha = std::max(alpha, (live_.min[k] - t[k]) / null_[k]);
        }
      }
      t += alpha * null_;
    }
    Eigen::VectorXd thrust = Eigen::VectorXd::Zero(problem_.thrusters());
    for (int k = 0; k < t.size(); ++k) thrust[live_.index[k]] = t[k];
    return finish(problem_, thrust, desired,
                  rank_ < problem_.dimension()
                      ? "the live columns have rank " + std::to_string(rank_) + " (exact)"
                      : "beyond the generalised inverse's reach: clipped");
  }

 private:
  const AllocationProblem problem_;
  LiveColumns live_;
  int rank_ = 0;
  Eigen::MatrixXd inverse_;
  Eigen::VectorXd null_;
};

}  // namespace

std::unique_ptr<Allocator> make_pinv(const AllocationProblem& problem) {
  return std::make_unique<Pinv>(problem);
}

}  // namespace thrustspace::alloc::internal
