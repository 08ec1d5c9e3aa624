#include "alloc/box_qp.h"

#include <Eigen/Cholesky>
#include <stdexcept>
#include <vector>

namespace thrustspace::alloc {

Eigen::VectorXd box_qp(const Eigen::MatrixXd& h, const Eigen::VectorXd& g,
                       const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  const int n = static_cast<int>(g.size());
  // Start at the box point nearest 0, with every variable that sits on a bound held there.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n).cwiseMax(lower).cwiseMin(upper);
  std::vector<int> state(n, 0);  // -1 held at lower, +1 held at upper, 0 free
  for (int i = 0; i < n; ++i) {
    if (x[i] == lower[i]) state[i] = -1;
    if (x[i] == upper[i]) state[i] = 1;
  }
  for (int iteration = 0; iteration < 10 * n + 20; ++iteration) {
    std::vector<int> free;
    for (int i = 0; i < n; ++i) {
      if (state[i] == 0) free.push_back(i);
    }
    const int k = static_cast<int>(free.size());
    Eigen::VectorXd target = x;
    if (k > 0) {
      Eigen::MatrixXd hff(k, k);
      Eigen::VectorXd rhs(k);
      for (int a = 0; a < k; ++a) {
        rhs[a] = g[free[a]];
        for (int j = 0; j < n; ++j) {
          if (state[j] != 0) rhs[a] -= h(free[a], j) * x[j];
        }
        for (int b = 0; b < k; ++b) hff(a, b) = h(free[a], free[b]);
      }
      const Eigen::VectorXd solution = hff.llt().solve(rhs);
      for (int a = 0; a < k; ++a) target[free[a]] = solution[a];
    }
    // Step toward the subproblem's minimiser, stopping at the first bound it would cross.
    double step = 1.0;
    int blocking = -1;
    for (int i : free) {
      const double d = target[i] - x[i];
      if (d < 0 && target[i] < lower[i]) {
        const double s = (lower[i] - x[i]) / d;
        if (s < step) step = s, blocking = i;
      } else if (d > 0 && target[i] > upper[i]) {
        const double s = (upper[i] - x[i]) / d;
        if (s < step) step = s, blocking = i;
      }
    }
    for (int i : free) x[i] += step * (target[i] - x[i]);
    if (blocking >= 0) {
      x[blocking] = target[blocking] < lower[blocking] ? lower[blocking] : upper[blocking];
      state[blocking] = x[blocking] == lower[blocking] ? -1 : 1;
      continue;
    }
    // At the subproblem's minimiser: release the held variable whose multiplier has the wrong
    // sign the most, or stop.
    const Eigen::VectorXd gradient = h * x - g;
    int release = -1;
    double worst = 0.0;
    for (int i = 0; i < n; ++i) {
      const double violation = state[i] < 0 ? -gradient[i] : state[i] > 0 ? gradient[i] : 0.0;
      if (violation > worst) worst = violation, release = i;
    }
    if (release < 0 || worst <= 1e-14 * (1.0 + gradient.cwiseAbs().maxCoeff())) return x;
    state[release] = 0;
  }
  return x;  // the iteration bound is generous; x is feasible whatever happens
}

}  // namespace thrustspace::alloc
