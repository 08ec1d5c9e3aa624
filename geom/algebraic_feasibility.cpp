#include "geom/algebraic_feasibility.h"

#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <algorithm>
#include <stdexcept>

#include "geom/internal/exact.h"
#include "geom/internal/exact_polytope3.h"
#include "geom/redundancy.h"

namespace thrustspace::geom {
namespace {

using internal::Rational;

// max t  s.t.  B x = 0,  x_i - t >= 0 (one-sided i),  x_i in [0, 1] (one-sided) or [-1, 1]
// (two-sided),  t in [0, 1].  Variables x_0..x_{n-1}, t = x_n.  Returns x scaled to max |x| = 1
// when t* > 0.
std::optional<std::vector<Rational>> PositiveNullVector(const internal::RationalMatrix& b,
                                                        const std::vector<bool>& two_sided) {
  const int n = b.cols;
  const int t = n;
  CGAL::Quadratic_program<Rational> lp(CGAL::SMALLER, true, Rational(0), true, Rational(1));
  for (int r = 0; r < b.rows; ++r) {
    for (int j = 0; j < n; ++j) {
      if (!CGAL::is_zero(b(r, j))) lp.set_a(j, r, b(r, j));
    }
    lp.set_r(r, CGAL::EQUAL);
    lp.set_b(r, Rational(0));
  }
  int row = b.rows;
  for (int j = 0; j < n; ++j) {
    if (two_sided[j]) {
      lp.set_l(j, true, Rational(-1));
      continue;
    }
    lp.set_a(j, row, Rational(1));
    lp.set_a(t, row, Rational(-1));
    lp.set_r(row, CGAL::LARGER);
    lp.set_b(row, Rational(0));
    ++row;
  }
  lp.set_c(t, Rational(-1));

  // Full Dantzig pricing: CGAL's default partial pricing draws from a time-seeded random source,
  // and the LP's optimum is not unique, so the null vector (and what depends on it) would change
  // between runs.
  CGAL::Quadratic_program_options options;
  options.set_pricing_strategy(CGAL::QP_DANTZIG);
  const CGAL::Quadratic_program_solution<Rational> solution =
      CGAL::solve_linear_program(lp, Rational(), options);
  if (!solution.is_optimal()) {
    throw std::logic_error("algebraic_feasibility: the bounded LP is not optimal");
  }
  std::vector<Rational> x;
  x.reserve(n + 1);
  for (auto it = solution.variable_values_begin(); it != solution.variable_values_end(); ++it) {
    x.push_back(it->numerator() / it->denominator());
  }
  if (!CGAL::is_positive(x[t])) return std::nullopt;
  x.resize(n);
  Rational largest(0);
  for (const Rational& v : x) largest = std::max(largest, CGAL::abs(v));
  for (Rational& v : x) v /= largest;
  return x;
}

}  // namespace

AlgebraicFeasibility algebraic_feasibility(const Layout& layout, Space space) {
  const internal::RationalMatrix b = internal::exact_effectiveness(layout, space);
  AlgebraicFeasibility out;
  out.space = space;
  out.dimension = b.rows;
  out.rank = internal::rank(b);
  out.full_rank = out.rank == out.dimension;

  const bool any_one_sided =
      std::any_of(layout.thrusters.begin(), layout.thrusters.end(),
                  [](const Thruster& thruster) { return !thruster.is_two_sided(); });
  if (!any_one_sided) {
    out.is_positively_spanning = out.full_rank;
    return out;
  }
  if (layout.size() > kMaxExactLpThrusters) {
    out.null_vector_skipped = true;
    out.is_positively_spanning = out.full_rank && redundancy(layout, space).positively_spanning;
    return out;
  }
  std::vector<bool> two_sided;
  for (const Thruster& t : layout.thrusters) two_sided.push_back(t.is_two_sided());
  const std::optional<std::vector<Rational>> x = PositiveNullVector(b, two_sided);
  if (x) {
    Eigen::VectorXd v(b.cols);
    for (int j = 0; j < b.cols; ++j) v[j] = internal::to_double((*x)[j]);
    out.positive_null_vector = v;
  }
  out.is_positively_spanning = out.full_rank && x.has_value();
  return out;
}

std::optional<Eigen::VectorXd> positive_null_vector(
    const Eigen::Ref<const Eigen::MatrixXd>& columns, const std::vector<bool>& two_sided) {
  internal::RationalMatrix b(static_cast<int>(columns.rows()), static_cast<int>(columns.cols()));
  for (int r = 0; r < b.rows; ++r) {
    for (int c = 0; c < b.cols; ++c) b(r, c) = Rational(columns(r, c));
  }
  if (std::all_of(two_sided.begin(), two_sided.end(), [](bool t) { return t; }))
    return std::nullopt;
  const std::optional<std::vector<Rational>> x = PositiveNullVector(b, two_sided);
  if (!x) return std::nullopt;
  Eigen::VectorXd v(b.cols);
  for (int j = 0; j < b.cols; ++j) v[j] = internal::to_double((*x)[j]);
  return v;
}

namespace internal {

std::optional<DeepestPoint> deepest_point(const std::vector<RationalPoint>& a,
                                          const std::vector<mpq_class>& b) {
  // Variables x_0..x_2 (free), t = x_3 <= 1 (free below).
  CGAL::Quadratic_program<Rational> lp(CGAL::SMALLER, false, Rational(0), false, Rational(0));
  for (std::size_t r = 0; r < a.size(); ++r) {
    const int row = static_cast<int>(r);
    for (int j = 0; j < 3; ++j) {
      if (sgn(a[r][j]) != 0) lp.set_a(j, row, Rational(a[r][j].get_mpq_t()));
    }
    lp.set_a(3, row, Rational(1));
    lp.set_b(row, Rational(b[r].get_mpq_t()));
  }
  lp.set_u(3, true, Rational(1));
  lp.set_c(3, Rational(-1));
  CGAL::Quadratic_program_options options;
  options.set_pricing_strategy(CGAL::QP_DANTZIG);  // deterministic (see PositiveNullVector)
  const CGAL::Quadratic_program_solution<Rational> solution =
      CGAL::solve_linear_program(lp, Rational(), options);
  if (solution.is_infeasible()) return std::nullopt;
  if (!solution.is_optimal())
    throw std::logic_error("deepest_point: the bounded LP is not optimal");
  DeepestPoint out;
  int j = 0;
  for (auto it = solution.variable_values_begin(); it != solution.variable_values_end();
       ++it, ++j) {
    const Rational v = it->numerator() / it->denominator();
    mpq_class q(v.mpq());
    if (j < 3) {
      out.x[j] = q;
    } else {
      out.t = q;
    }
  }
  return out;
}

std::optional<RationalPoint> slice_support_point(const std::vector<mpq_class>& keep,
                                                 const std::vector<mpq_class>& zero,
                                                 const RationalPoint& rhs,
                                                 const std::vector<mpq_class>& lower,
                                                 const std::vector<mpq_class>& upper,
                                                 const RationalPoint& c) {
  const int n = static_cast<int>(lower.size());
  CGAL::Quadratic_program<Rational> lp(CGAL::EQUAL, true, Rational(0), true, Rational(0));
  for (int j = 0; j < n; ++j) {
    lp.set_l(j, true, Rational(lower[j].get_mpq_t()));
    lp.set_u(j, true, Rational(upper[j].get_mpq_t()));
    mpq_class gain = 0;
    for (int r = 0; r < 3; ++r) {
      gain += c[r] * keep[static_cast<std::size_t>(r) * n + j];
      const mpq_class& z = zero[static_cast<std::size_t>(r) * n + j];
      if (sgn(z) != 0) lp.set_a(j, r, Rational(z.get_mpq_t()));
    }
    if (sgn(gain) != 0) lp.set_c(j, Rational(mpq_class(-gain).get_mpq_t()));
  }
  for (int r = 0; r < 3; ++r) {
    lp.set_r(r, CGAL::EQUAL);
    lp.set_b(r, Rational(rhs[r].get_mpq_t()));
  }
  CGAL::Quadratic_program_options options;
  options.set_pricing_strategy(CGAL::QP_DANTZIG);  // deterministic (see PositiveNullVector)
  const CGAL::Quadratic_program_solution<Rational> solution =
      CGAL::solve_linear_program(lp, Rational(), options);
  if (solution.is_infeasible()) return std::nullopt;
  if (!solution.is_optimal()) {
    throw std::logic_error("slice_support_point: the bounded LP is not optimal");
  }
  std::vector<mpq_class> u;
  u.reserve(n);
  for (auto it = solution.variable_values_begin(); it != solution.variable_values_end(); ++it) {
    const Rational v = it->numerator() / it->denominator();
    u.emplace_back(v.mpq());
  }
  RationalPoint x = {0, 0, 0};
  for (int r = 0; r < 3; ++r) {
    for (int j = 0; j < n; ++j) x[r] += keep[static_cast<std::size_t>(r) * n + j] * u[j];
  }
  return x;
}

}  // namespace internal

}  // namespace thrustspace::geom
