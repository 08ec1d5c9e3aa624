// qp: weighted least squares with box constraints, min w |W_u (T - T_d)|^2 + |W_v (B T - M)|^2, by
// the active-set box QP (paper 2, section 3.2, uses a QP allocation of this kind).
#include <Eigen/QR>
#include <algorithm>
#include <cmath>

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
    unit_weight_.resize(m);
    for (int k = 0; k < m; ++k) {
      unit_weight_[k] = wu[live_.index[k]];
      wu2[k] = wu[live_.index[k]] * wu[live_.index[k]];
      preferred_[k] = td[live_.index[k]];
    }
    // w relative to the columns' scale, so the trade-off does not depend on units.
    const double scale = live_.columns.squaredNorm() / std::max(1, m);
    lexicographic_ = options.qp_thrust_weight <= kLexicographicThrustWeight;
    regular_ = options.qp_thrust_weight * scale * wu2;
    h_ = live_.columns.transpose() * axis_.asDiagonal() * live_.columns;
    h_.diagonal() += regular_;
  }
  const char* name() const override { return "qp"; }

  Allocation allocate(const Eigen::Ref<const Eigen::VectorXd>& desired) const override {
    const Eigen::VectorXd g = live_.columns.transpose() * axis_.asDiagonal() * desired +
                              regular_.cwiseProduct(preferred_);
    Eigen::VectorXd t = box_qp(h_, g, live_.min, live_.max);
    if (lexicographic_) Refine(t, desired);
    Eigen::VectorXd thrust = Eigen::VectorXd::Zero(problem_.thrusters());
    for (int k = 0; k < t.size(); ++k) thrust[live_.index[k]] = t[k];
    return finish(problem_, thrust, desired, "least-squares residual at the thrust bounds");
  }

 private:
  // The regularised problem's minimiser is biased by w: 0.49999967 N instead of 0.5 N on a column
  // 100 times shorter than the others. For w -> 0 the objective is lexicographic: B T = M first,
  // then the least |W_u (T - T_d)|. Starting from the active set of the regularised solution (the
  // thrusters it holds at a bound), an active-set loop solves that limit exactly: the free
  // thrusters by the weighted minimum-norm solution of B_F T_F = M - B_H T_H (a complete
  // orthogonal decomposition, refined once), a free thruster beyond a bound is held there, a
  // held one whose multiplier has the wrong sign is freed. Accepted only with every KKT condition
  // checked (B T = M to round-off, bounds, multiplier signs); otherwise the regularised solution
  // stands (a demand outside the attainable set, where it is the least-squares answer).
  void Refine(Eigen::VectorXd& t, const Eigen::Ref<const Eigen::VectorXd>& desired) const {
    const int m = static_cast<int>(t.size());
    const int d = static_cast<int>(live_.columns.rows());
    for (int k = 0; k < m; ++k) {
      if (!(unit_weight_[k] > 0.0 && std::isfinite(unit_weight_[k]))) return;
    }
    const Eigen::VectorXd w = unit_weight_.cwiseAbs2();  // W_u^2
    std::vector<int> held(m, 0);                         // -1 at min, +1 at max, 0 free
    for (int k = 0; k < m; ++k) {
      held[k] = t[k] == live_.min[k] ? -1 : t[k] == live_.max[k] ? 1 : 0;
    }
    const double size = std::max(desired.norm(), 1e-300);
    Eigen::VectorXd x = t;
    for (int iteration = 0; iteration < 4 * m + 8; ++iteration) {
      std::vector<int> free;
      Eigen::VectorXd rest = desired;
      for (int k = 0; k < m; ++k) {
        if (held[k] != 0) {
          x[k] = held[k] < 0 ? live_.min[k] : live_.max[k];
          rest -= live_.columns.col(k) * x[k];
        } else {
          free.push_back(k);
        }
      }
      const int f = static_cast<int>(free.size());
      // T_F = T_d + W^-1/2 y with y the minimum-norm solution of (B_F W^-1/2) y = rest - B_F T_d.
      Eigen::MatrixXd a(d, f);
      Eigen::VectorXd preferred(f);
      for (int j = 0; j < f; ++j) {
        a.col(j) = live_.columns.col(free[j]) / unit_weight_[free[j]];
        preferred[j] = preferred_[free[j]];
      }
      Eigen::VectorXd y = Eigen::VectorXd::Zero(f);
      Eigen::VectorXd lambda = Eigen::VectorXd::Zero(d);
      if (f > 0) {
        Eigen::VectorXd b = rest;
        for (int j = 0; j < f; ++j) b -= live_.columns.col(free[j]) * preferred[j];
        const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(a);
        y = cod.solve(b);
        y += cod.solve(b - a * y);  // one step of iterative refinement
        // Stationarity on the free thrusters: W (T_F - T_d) + B_F' lambda = 0, i.e.
        // (B_F W^-1/2)' lambda = -y: lambda is the least-squares solution (exact: y is in the
        // row space of a).
        const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod_t(a.transpose());
        lambda = cod_t.solve(-y);
      }
      for (int j = 0; j < f; ++j) x[free[j]] = preferred[j] + y[j] / unit_weight_[free[j]];
      if ((live_.columns * x - desired).norm() > 1e-12 * size * (1.0 + x.norm())) {
        return;  // B T = M has no solution on this active set: not attainable this way
      }
      // A free thruster beyond its bound: hold the farthest there.
      int worst = -1;
      double beyond = 0.0;
      for (int k : free) {
        const double span = std::max(1.0, live_.max[k] - live_.min[k]);
        const double below = (live_.min[k] - x[k]) / span, above = (x[k] - live_.max[k]) / span;
        if (std::max(below, above) > beyond) beyond = std::max(below, above), worst = k;
      }
      if (worst >= 0 && beyond > 1e-12) {
        held[worst] = x[worst] < live_.min[worst] ? -1 : 1;
        continue;
      }
      // A held thruster whose multiplier has the wrong sign: free the worst.
      int release = -1;
      double wrong = 0.0;
      const double scale = 1e-10 * (1.0 + (w.cwiseProduct(x - preferred_)).cwiseAbs().maxCoeff());
      for (int k = 0; k < m; ++k) {
        if (held[k] == 0) continue;
        const double g = w[k] * (x[k] - preferred_[k]) + live_.columns.col(k).dot(lambda);
        const double violation = held[k] < 0 ? -g : g;  // at min needs g >= 0, at max g <= 0
        if (violation > std::max(wrong, scale)) wrong = violation, release = k;
      }
      if (release >= 0) {
        held[release] = 0;
        continue;
      }
      // Every KKT condition holds: clamp the free thrusters' round-off beyond a bound.
      for (int k : free) x[k] = std::clamp(x[k], live_.min[k], live_.max[k]);
      t = x;
      return;
    }
  }

  const AllocationProblem problem_;
  LiveColumns live_;
  Eigen::MatrixXd h_;
  Eigen::VectorXd axis_;         // W_v^2 diagonal
  Eigen::VectorXd regular_;      // w scale W_u^2 diagonal
  Eigen::VectorXd preferred_;    // T_d of the live thrusters
  Eigen::VectorXd unit_weight_;  // W_u diagonal of the live thrusters
  bool lexicographic_ = false;   // w tiny: the w -> 0 limit is what is asked for
};

}  // namespace

std::unique_ptr<Allocator> make_qp(const AllocationProblem& problem,
                                   const AllocatorOptions& options) {
  return std::make_unique<Qp>(problem, options);
}

}  // namespace thrustspace::alloc::internal
