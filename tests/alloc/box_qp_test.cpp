// The active-set box QP against CGAL's exact QP solver on the same problems.
#include "alloc/box_qp.h"

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#include <gtest/gtest.h>

#include <random>

#include "alloc/allocator.h"
#include "geom/layout_json.h"
#include "tests/test_support.h"

namespace thrustspace::alloc {
namespace {

// CGAL's exact solution of `qp` (n variables), as doubles.
Eigen::VectorXd Solve(const CGAL::Quadratic_program<double>& qp, int n) {
  const auto solution = CGAL::solve_quadratic_program(qp, CGAL::Gmpzf());
  EXPECT_TRUE(solution.is_optimal());
  Eigen::VectorXd x(n);
  int k = 0;
  for (auto it = solution.variable_values_begin(); it != solution.variable_values_end(); ++it) {
    x[k++] = CGAL::to_double(*it);
  }
  return x;
}

// min 1/2 x'Hx - g'x, l <= x <= u, exactly (inputs are doubles, exact type Gmpzf).
Eigen::VectorXd ExactBoxQp(const Eigen::MatrixXd& h, const Eigen::VectorXd& g,
                           const Eigen::VectorXd& l, const Eigen::VectorXd& u) {
  const int n = static_cast<int>(g.size());
  CGAL::Quadratic_program<double> qp(CGAL::EQUAL, true, 0, true, 0);
  for (int i = 0; i < n; ++i) {
    qp.set_l(i, true, l[i]);
    qp.set_u(i, true, u[i]);
    qp.set_c(i, -g[i]);
    // CGAL minimises x'Dx + c'x and set_d takes entries of 2D: 2D = H gives 1/2 x'Hx - g'x.
    for (int j = 0; j <= i; ++j) qp.set_d(i, j, h(i, j));
  }
  return Solve(qp, n);
}

TEST(BoxQp, MatchesCgalsExactSolverOnRandomProblems) {
  std::mt19937 rng(21);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 7;
    Eigen::MatrixXd a(n + 2, n);
    for (int r = 0; r < a.rows(); ++r) {
      for (int c = 0; c < n; ++c) a(r, c) = normal(rng);
    }
    const Eigen::MatrixXd h = a.transpose() * a + 1e-3 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd g(n), l(n), u(n);
    for (int i = 0; i < n; ++i) {
      g[i] = 3 * normal(rng);
      l[i] = trial % 2 == 0 ? 0.0 : -1.0;
      u[i] = 1.0;
    }
    const Eigen::VectorXd ours = box_qp(h, g, l, u);
    const Eigen::VectorXd exact = ExactBoxQp(h, g, l, u);
    EXPECT_LT((ours - exact).cwiseAbs().maxCoeff(), 1e-9) << trial;
  }
}

TEST(BoxQp, QpAllocatorMatchesTheExactSolverOnConfig3) {
  const geom::Layout layout =
      geom::load_layout(thrustspace::testing::LayoutPath("ghobadi2020-config3.json"));
  const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
  const std::unique_ptr<Allocator> qp = make_allocator("qp", problem);
  const double w = 1e-10 * problem.columns.squaredNorm() / 8;
  const Eigen::MatrixXd h =
      problem.columns.transpose() * problem.columns + w * Eigen::MatrixXd::Identity(8, 8);
  for (const Eigen::Vector3d& m : {Eigen::Vector3d(0.3, -0.2, 0.1), Eigen::Vector3d(5, 5, 5)}) {
    const Eigen::VectorXd g = problem.columns.transpose() * m;
    const Eigen::VectorXd exact = ExactBoxQp(h, g, problem.min_thrust_N, problem.max_thrust_N);
    const Allocation a = qp->allocate(m);
    // The problem is nearly singular in the null space (w = 1e-10): compare what it achieves.
    EXPECT_LT((problem.columns * (a.thrust_N - exact)).norm(), 1e-8);
  }
}

// min |T|^2 subject to B T = M and the bounds, exactly (CGAL, Gmpzf): the minimum-norm
// solution among those within the bounds, the limit qp returns for an attainable M.
Eigen::VectorXd ExactMinimumNorm(const AllocationProblem& p, const Eigen::VectorXd& m) {
  const int n = p.thrusters();
  CGAL::Quadratic_program<double> qp(CGAL::EQUAL, true, 0, true, 0);
  for (int i = 0; i < n; ++i) {
    qp.set_l(i, true, p.min_thrust_N[i]);
    qp.set_u(i, true, p.max_thrust_N[i]);
    qp.set_d(i, i, 2.0);  // x'x
    for (int r = 0; r < p.dimension(); ++r) qp.set_a(i, r, p.columns(r, i));
  }
  for (int r = 0; r < p.dimension(); ++r) qp.set_b(r, m[r]);
  return Solve(qp, n);
}

TEST(BoxQp, QpAllocatorIsTheExactMinimumNormSolutionOnConfig2) {
  // Issue 18: qp's thrusts differed from it by 1.4e-6 (relative); now to 1e-9.
  const geom::Layout layout =
      geom::load_layout(thrustspace::testing::LayoutPath("ghobadi2020-config2.json"));
  const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
  const std::unique_ptr<Allocator> qp = make_allocator("qp", problem);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 30; ++k) {
    Eigen::VectorXd t(problem.thrusters());
    for (int i = 0; i < t.size(); ++i) t[i] = problem.max_thrust_N[i] * unit(rng);
    const Eigen::VectorXd m = problem.columns * t;
    const Eigen::VectorXd exact = ExactMinimumNorm(problem, m);
    const Allocation a = qp->allocate(m);
    EXPECT_EQ(a.status, AllocationStatus::kExact);
    EXPECT_LE((a.thrust_N - exact).norm(), 1e-9 * exact.norm()) << m.transpose();
  }
}

}  // namespace
}  // namespace thrustspace::alloc
