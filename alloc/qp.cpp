// qp: weighted least squares with box constraints, min w |W_u (T - T_d)|^2 + |W_v (B T - M)|^2, by
// the active-set box QP (paper 2, section 3.2, uses a QP allocation of this kind).
#include "alloc/box_qp.h"
#include "alloc/internal/allocators.h"
#include "geom/input_error.h"

namespace thrustspace::alloc::internal {
namespace {

class Qp final : public Allocator {
 public:
  Qp(const AllocationProblem& problem, const AllocatorOptions& options)
      : problem_(problem), live_(live_columns(problem)) {
    const int m = static_cast<int>(live_.index.size());
    const int d = problem.dimension();
    const auto pick = [&](const Eigen::VectorXd& given, int size, double fallback,
                          const char* field) -> Eigen::VectorXd {
      if (given.size() == 0) return Eigen::VectorXd::Constant(size, fallback);
      if (given.size() != size) {
        throw geom::InputError(field, "", std::to_string(size) + " values",
                               std::to_string(given.size()));
      }
      return given;
    };
    const Eigen::VectorXd wu =
        pick(options.qp_thrust_weights, problem.thrusters(), 1.0, "qp_thrust_weights");
    const Eigen::VectorXd td =
        pick(options.qp_preferred_thrust, problem.thrusters(), 0.0, "qp_preferred_thrust");
    axis_ = pick(options.qp_axis_weights, d, 1.0, "qp_axis_weights").array().square();
    Eigen::VectorXd wu2(m);
    preferred_.resize(m);
    for (int k = 0; k < m; ++k) {
      wu2[k] = wu[live_.index[k]] * wu[live_.index[k]];
      preferred_[k] = td[live_.index[k]];
    }
    // w relative to the columns' scale, so the trade-off does not depend on units.
    const double scale = live_.columns.squaredNorm() / std::max(1, m);
    regular_ = options.qp_thrust_weight * scale * wu2;
    h_ = live_.columns.transpose() * axis_.asDiagonal() * live_.columns;
    h_.diagonal() += regular_;
  }
  const char* name() const override { return "qp"; }

  Allocation allocate(const Eigen::Ref<const Eigen::VectorXd>& desired) const override {
    const Eigen::VectorXd g = live_.columns.transpose() * axis_.asDiagonal() * desired +
                              regular_.cwiseProduct(preferred_);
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
  Eigen::VectorXd axis_;       // W_v^2 diagonal
  Eigen::VectorXd regular_;    // w scale W_u^2 diagonal
  Eigen::VectorXd preferred_;  // T_d of the live thrusters
};

}  // namespace

std::unique_ptr<Allocator> make_qp(const AllocationProblem& problem,
                                   const AllocatorOptions& options) {
  return std::make_unique<Qp>(problem, options);
}

}  // namespace thrustspace::alloc::internal
