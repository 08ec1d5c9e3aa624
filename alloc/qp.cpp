// qp: weighted least squares with box constraints, min w |T - T_d|^2 + |B T - M|^2, T_d = 0, by
// the active-set box QP (paper 2, section 3.2, uses a QP allocation of this kind).
#include "alloc/box_qp.h"
#include "alloc/internal/allocators.h"

namespace thrustspace::alloc::internal {
namespace {

class Qp final : public Allocator {
 public:
  Qp(const AllocationProblem& problem, const AllocatorOptions& options)
      : problem_(problem), live_(live_columns(problem)) {
    const int m = static_cast<int>(live_.index.size());
    // w relative to the columns' scale, so the trade-off does not depend on units.
    const double scale = live_.columns.squaredNorm() / std::max(1, m);
    h_ = live_.columns.transpose() * live_.columns +
         options.qp_thrust_weight * scale * Eigen::MatrixXd::Identity(m, m);
  }
  const char* name() const override { return "qp"; }

  Allocation allocate(const Eigen::Ref<const Eigen::VectorXd>& desired) const override {
    const Eigen::VectorXd g = live_.columns.transpose() * desired;
    const Eigen::VectorXd t = box_qp(h_, g, live_.min, live_.max);
    Eigen::VectorXd thrust = Eigen::VectorXd::Zero(problem_.thrusters());
    for (int k = 0; k < t.size(); ++k) thrust[live_.index[k]] = t[k];
    return finish(problem_, thrust, desired, "least-squares residual at the thrust bounds");
  }

  const Eigen::MatrixXd& hessian() const { return h_; }

 private:
  const AllocationProblem problem_;
  LiveColumns live_;
  Eigen::MatrixXd h_;
};

}  // namespace

std::unique_ptr<Allocator> make_qp(const AllocationProblem& problem, const AllocatorOptions& options) {
  return std::make_unique<Qp>(problem, options);
}

}  // namespace thrustspace::alloc::internal
