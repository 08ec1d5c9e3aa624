#include "geom/internal/integer_zonotope.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include "geom/input_error.h"

namespace thrustspace::geom::internal {
namespace {

std::string Key(const IntegerVector& v) {
  std::string key;
  for (const Integer& x : v) key += x.get_str(16) + ",";
  return key;
}

// The primitive integer direction of a non-zero rational vector and the factor: q = lambda p.
IntegerVector PrimitiveDirection(const std::vector<mpq_class>& q, mpq_class& lambda) {
  Integer common = 1;
  for (const mpq_class& x : q) mpz_lcm(common.get_mpz_t(), common.get_mpz_t(), x.get_den_mpz_t());
  IntegerVector p(q.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    p[k] = q[k].get_num() * (common / q[k].get_den());
  }
  const Integer factor = make_primitive(p);  // scaled = factor * p
  lambda = mpq_class(factor, common);
  lambda.canonicalize();
  return p;
}

}  // namespace

mpq_class rational_determinant(std::vector<std::vector<mpq_class>> m) {
  const int n = static_cast<int>(m.size());
  mpq_class det = 1;
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    while (pivot < n && sgn(m[pivot][col]) == 0) ++pivot;
    if (pivot == n) return 0;
    if (pivot != col) {
      std::swap(m[pivot], m[col]);
      det = -det;
    }
    det *= m[col][col];
    for (int r = col + 1; r < n; ++r) {
      if (sgn(m[r][col]) == 0) continue;
      const mpq_class factor = m[r][col] / m[col][col];
      for (int c = col; c < n; ++c) m[r][c] -= factor * m[col][c];
    }
  }
  return det;
}

namespace {

// A direction scaled by a power of two so that its largest component is about 1, in double:
// the scaling keeps every sign, and each component carries a relative error below 2^-52.
struct Approximation {
  double q[3];
  double magnitude[3];
};

Approximation Approximate(const IntegerVector& p) {
  long largest = LONG_MIN;
  long exponents[3];
  double mantissas[3];
  for (int k = 0; k < 3; ++k) {
    mantissas[k] = mpz_get_d_2exp(&exponents[k], p[k].get_mpz_t());
    if (sgn(p[k]) != 0) largest = std::max(largest, exponents[k]);
  }
  Approximation a;
  for (int k = 0; k < 3; ++k) {
    a.q[k] =
        sgn(p[k]) == 0 ? 0.0 : std::ldexp(mantissas[k], static_cast<int>(exponents[k] - largest));
    a.magnitude[k] = std::abs(a.q[k]);
  }
  return a;
}

// det(q_a, q_b, q_c) computed as (q_a x q_b) . q_c in double differs from the exact determinant of
// the exact directions by at most (3 input errors of 2^-52 + 7 roundings of 2^-53) times the
// permanent of |q| (13 u), plus underflow below 1e-290 (|q| <= 1): the filter trusts a sign only
// beyond 32 u times the permanent plus 1e-290.
constexpr double kFilterRelative = 32.0 * 0x1p-53;
constexpr double kFilterAbsolute = 1e-290;

void ForEachHyperplane3(const std::vector<IntegerVector>& p,
                        const std::function<void(const Hyperplane&)>& visit) {
  const int m = static_cast<int>(p.size());
  std::vector<Approximation> approx;
  approx.reserve(m);
  for (const IntegerVector& v : p) approx.push_back(Approximate(v));
  Hyperplane h;
  h.normal.assign(3, 0);
  h.sign.assign(m, 0);
  Integer exact_dot;
  for (int a = 0; a < m; ++a) {
    const double* u = approx[a].q;
    const double* ua = approx[a].magnitude;
    for (int b = a + 1; b < m; ++b) {
      const double* v = approx[b].q;
      const double* va = approx[b].magnitude;
      const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                           u[0] * v[1] - u[1] * v[0]};
      const double bound[3] = {ua[1] * va[2] + ua[2] * va[1], ua[2] * va[0] + ua[0] * va[2],
                               ua[0] * va[1] + ua[1] * va[0]};
      bool have_exact_normal = false;
      const auto exact_normal = [&] {
        if (have_exact_normal) return;
        const IntegerVector& x = p[a];
        const IntegerVector& y = p[b];
        mpz_ptr n0 = h.normal[0].get_mpz_t(), n1 = h.normal[1].get_mpz_t(),
                n2 = h.normal[2].get_mpz_t();
        mpz_mul(n0, x[1].get_mpz_t(), y[2].get_mpz_t());
        mpz_submul(n0, x[2].get_mpz_t(), y[1].get_mpz_t());
        mpz_mul(n1, x[2].get_mpz_t(), y[0].get_mpz_t());
        mpz_submul(n1, x[0].get_mpz_t(), y[2].get_mpz_t());
        mpz_mul(n2, x[0].get_mpz_t(), y[1].get_mpz_t());
        mpz_submul(n2, x[1].get_mpz_t(), y[0].get_mpz_t());
        have_exact_normal = true;
      };
      // The plane is new only when a, b are its two smallest directions.
      bool fresh = true;
      for (int c = 0; c < m && fresh; ++c) {
        if (c == a || c == b) {
          h.sign[c] = 0;
          continue;
        }
        const double* w = approx[c].q;
        const double* wa = approx[c].magnitude;
        const double d = n[0] * w[0] + n[1] * w[1] + n[2] * w[2];
        const double permanent = bound[0] * wa[0] + bound[1] * wa[1] + bound[2] * wa[2];
        if (std::abs(d) > kFilterRelative * permanent + kFilterAbsolute) {
          h.sign[c] = d > 0 ? 1 : -1;
        } else {
          exact_normal();
          mpz_ptr e = exact_dot.get_mpz_t();
          mpz_mul(e, h.normal[0].get_mpz_t(), p[c][0].get_mpz_t());
          mpz_addmul(e, h.normal[1].get_mpz_t(), p[c][1].get_mpz_t());
          mpz_addmul(e, h.normal[2].get_mpz_t(), p[c][2].get_mpz_t());
          h.sign[c] = static_cast<signed char>(mpz_sgn(e));
        }
        if (c < b && h.sign[c] == 0) fresh = false;
      }
      if (!fresh) continue;
      exact_normal();
      h.in_plane.clear();
      for (int c = 0; c < m; ++c) {
        if (h.sign[c] == 0) h.in_plane.push_back(c);
      }
      visit(h);
    }
  }
}

void ForEachHyperplaneGeneral(const std::vector<IntegerVector>& p, int dimension,
                              const std::function<void(const Hyperplane&)>& visit) {
  const int m = static_cast<int>(p.size());
  const int k = dimension - 1;
  if (m < k) return;
  std::vector<int> pick(k);
  for (int i = 0; i < k; ++i) pick[i] = i;
  std::unordered_set<std::string> seen;
  Hyperplane h;
  h.sign.assign(m, 0);
  std::vector<const IntegerVector*> rows(k);
  while (true) {
    for (int i = 0; i < k; ++i) rows[i] = &p[pick[i]];
    IntegerVector normal = normal_of(rows, dimension);
    const bool independent =
        std::any_of(normal.begin(), normal.end(), [](const Integer& x) { return sgn(x) != 0; });
    if (independent) {
      make_primitive(normal);
      if (seen.insert(Key(normal)).second) {
        h.normal = normal;
        h.in_plane.clear();
        for (int c = 0; c < m; ++c) {
          h.sign[c] = static_cast<signed char>(sgn(dot(normal, p[c])));
          if (h.sign[c] == 0) h.in_plane.push_back(c);
        }
        visit(h);
      }
    }
    if (!next_combination(pick, m)) break;
  }
}

}  // namespace

IntegerVector IntegerZonotope::generator(int c) const {
  IntegerVector g(direction[c].size());
  for (std::size_t k = 0; k < g.size(); ++k) g[k] = weight[c] * direction[c][k];
  return g;
}

Integer dot(const IntegerVector& a, const IntegerVector& b) {
  Integer sum = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    mpz_addmul(sum.get_mpz_t(), a[k].get_mpz_t(), b[k].get_mpz_t());
  return sum;
}

bool next_combination(std::vector<int>& pick, int m) {
  const int k = static_cast<int>(pick.size());
  int i = k - 1;
  while (i >= 0 && pick[i] == m - k + i) --i;
  if (i < 0) return false;
  ++pick[i];
  for (int j = i + 1; j < k; ++j) pick[j] = pick[j - 1] + 1;
  return true;
}

void dot_into(Integer& out, const IntegerVector& a, const IntegerVector& b) {
  mpz_set_ui(out.get_mpz_t(), 0);
  for (std::size_t k = 0; k < a.size(); ++k) {
    mpz_addmul(out.get_mpz_t(), a[k].get_mpz_t(), b[k].get_mpz_t());
  }
}

Integer make_primitive(IntegerVector& v) {
  Integer g = 0;
  for (const Integer& x : v) mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), x.get_mpz_t());
  if (sgn(g) == 0) return 0;
  for (const Integer& x : v) {
    if (sgn(x) != 0) {
      if (sgn(x) < 0) g = -g;
      break;
    }
  }
  for (Integer& x : v) mpz_divexact(x.get_mpz_t(), x.get_mpz_t(), g.get_mpz_t());
  return g;
}

mpq_class to_mpq(const Rational& q) { return mpq_class(q.mpq()); }

Eigen::VectorXd unit_double(const IntegerVector& v) {
  long largest = 0;
  for (const Integer& x : v) {
    if (sgn(x) != 0) largest = std::max<long>(largest, mpz_sizeinbase(x.get_mpz_t(), 2));
  }
  Eigen::VectorXd out(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    long exponent = 0;
    const double mantissa = mpz_get_d_2exp(&exponent, v[k].get_mpz_t());
    out[k] = std::ldexp(mantissa, static_cast<int>(exponent - largest));
  }
  return out / out.norm();
}

void check_enumerable(const IntegerZonotope& z, const Layout& layout) {
  const int limit = z.dimension == 3 ? kMaxClasses3 : kMaxClasses6;
  if (z.classes() > limit) {
    throw InputError(layout.source, "thrusters",
                     "at most " + std::to_string(limit) + " distinct column directions in " +
                         std::to_string(z.dimension) +
                         "-D for the exact hyperplane enumeration (time and memory grow as m^" +
                         (z.dimension == 3 ? "3" : "6") +
                         "); merge identical thrusters or split the layout",
                     std::to_string(z.classes()) + " directions");
  }
}

IntegerZonotope integer_zonotope(const RationalMatrix& columns, const Layout& layout,
                                 const std::vector<bool>& failed, const std::vector<bool>& stuck) {
  const int d = columns.rows;
  const int n = columns.cols;
  if (n != layout.size()) throw std::invalid_argument("integer_zonotope: column count");
  IntegerZonotope z;
  z.dimension = d;
  z.failed.assign(n, false);
  for (int i = 0; i < n && i < static_cast<int>(failed.size()); ++i) z.failed[i] = failed[i];
  std::vector<mpq_class> shift(d);  // sum of the stuck columns times their max thrust
  for (int i = 0; i < n && i < static_cast<int>(stuck.size()); ++i) {
    if (!stuck[i] || z.failed[i]) continue;
    z.failed[i] = true;
    const mpq_class max(layout.thrusters[i].max_thrust_N);
    for (int r = 0; r < d; ++r) shift[r] += to_mpq(columns(r, i)) * max;
  }
  z.class_of.assign(n, -1);
  z.orientation.assign(n, 0);
  z.pushes_forward.assign(n, false);
  z.pushes_backward.assign(n, false);

  std::map<std::string, int> class_index;
  std::vector<mpq_class> lower;  // per class: sum of the smaller coefficients along p_c
  std::vector<mpq_class> width;  // per class: sum of (max - min) |lambda|
  for (int i = 0; i < n; ++i) {
    const Thruster& thruster = layout.thrusters[i];
    z.pushes_forward[i] = thruster.max_thrust_N > 0.0;
    z.pushes_backward[i] = thruster.min_thrust_N < 0.0;
    if (z.failed[i]) continue;
    std::vector<mpq_class> col(d);
    bool zero = true;
    for (int r = 0; r < d; ++r) {
      col[r] = to_mpq(columns(r, i));
      zero = zero && sgn(col[r]) == 0;
    }
    if (zero) continue;
    mpq_class lambda;
    IntegerVector p = PrimitiveDirection(col, lambda);
    const std::string key = Key(p);
    auto [it, inserted] = class_index.emplace(key, static_cast<int>(z.direction.size()));
    if (inserted) {
      z.direction.push_back(std::move(p));
      lower.emplace_back(0);
      width.emplace_back(0);
    }
    const int c = it->second;
    z.class_of[i] = c;
    z.orientation[i] = sgn(lambda);
    const mpq_class a = mpq_class(thruster.min_thrust_N) * lambda;
    const mpq_class b = mpq_class(thruster.max_thrust_N) * lambda;
    lower[c] += a < b ? a : b;
    width[c] += abs(b - a);
  }

  Integer common = 1;
  for (std::size_t c = 0; c < lower.size(); ++c) {
    mpz_lcm(common.get_mpz_t(), common.get_mpz_t(), lower[c].get_den_mpz_t());
    mpz_lcm(common.get_mpz_t(), common.get_mpz_t(), width[c].get_den_mpz_t());
  }
  for (const mpq_class& x : shift)
    mpz_lcm(common.get_mpz_t(), common.get_mpz_t(), x.get_den_mpz_t());
  z.scale = common;
  z.base.assign(d, 0);
  for (int r = 0; r < d; ++r) z.base[r] = shift[r].get_num() * (common / shift[r].get_den());
  for (std::size_t c = 0; c < lower.size(); ++c) {
    const Integer coefficient = lower[c].get_num() * (common / lower[c].get_den());
    for (int r = 0; r < d; ++r) z.base[r] += coefficient * z.direction[c][r];
    z.weight.push_back(width[c].get_num() * (common / width[c].get_den()));
  }
  return z;
}

void for_each_hyperplane(const std::vector<IntegerVector>& directions, int dimension,
                         const std::function<void(const Hyperplane&)>& visit) {
  if (dimension == 3) {
    ForEachHyperplane3(directions, visit);
  } else {
    ForEachHyperplaneGeneral(directions, dimension, visit);
  }
}

int rank(const std::vector<IntegerVector>& vectors, int dimension) {
  std::vector<IntegerVector> m = vectors;
  const int rows = static_cast<int>(m.size());
  int rank = 0;
  for (int col = 0; col < dimension && rank < rows; ++col) {
    int pivot = rank;
    while (pivot < rows && sgn(m[pivot][col]) == 0) ++pivot;
    if (pivot == rows) continue;
    std::swap(m[pivot], m[rank]);
    for (int r = rank + 1; r < rows; ++r) {
      if (sgn(m[r][col]) == 0) continue;
      // Cross-multiplied elimination, then the row divided by its gcd to keep entries small.
      const Integer a = m[rank][col];
      const Integer b = m[r][col];
      for (int c = col; c < dimension; ++c) m[r][c] = a * m[r][c] - b * m[rank][c];
      make_primitive(m[r]);
    }
    ++rank;
  }
  return rank;
}

Integer determinant(std::vector<IntegerVector> m) {
  const int n = static_cast<int>(m.size());
  if (n == 0) return 1;
  int sign = 1;
  Integer previous = 1;
  for (int k = 0; k < n - 1; ++k) {
    if (sgn(m[k][k]) == 0) {
      int swap = k + 1;
      while (swap < n && sgn(m[swap][k]) == 0) ++swap;
      if (swap == n) return 0;
      std::swap(m[k], m[swap]);
      sign = -sign;
    }
    for (int i = k + 1; i < n; ++i) {
      for (int j = k + 1; j < n; ++j) {
        m[i][j] = m[i][j] * m[k][k] - m[i][k] * m[k][j];
        mpz_divexact(m[i][j].get_mpz_t(), m[i][j].get_mpz_t(), previous.get_mpz_t());
      }
    }
    previous = m[k][k];
  }
  return sign * m[n - 1][n - 1];
}

IntegerVector normal_of(const std::vector<const IntegerVector*>& vectors, int dimension) {
  IntegerVector normal(dimension);
  if (dimension == 3) {
    const IntegerVector& u = *vectors[0];
    const IntegerVector& v = *vectors[1];
    normal[0] = u[1] * v[2] - u[2] * v[1];
    normal[1] = u[2] * v[0] - u[0] * v[2];
    normal[2] = u[0] * v[1] - u[1] * v[0];
    return normal;
  }
  const int k = dimension - 1;
  for (int skip = 0; skip < dimension; ++skip) {
    std::vector<IntegerVector> minor(k, IntegerVector(k));
    for (int r = 0; r < k; ++r) {
      for (int c = 0, cc = 0; c < dimension; ++c) {
        if (c != skip) minor[r][cc++] = (*vectors[r])[c];
      }
    }
    normal[skip] = determinant(std::move(minor));
    if (skip % 2 == 1) normal[skip] = -normal[skip];
  }
  return normal;
}

mpq_class closed_form_volume(const RationalMatrix& columns, const Layout& layout,
                             const std::vector<bool>& failed) {
  const int d = columns.rows;
  std::vector<int> live;
  for (int i = 0; i < columns.cols; ++i) {
    if (i < static_cast<int>(failed.size()) && failed[i]) continue;
    live.push_back(i);
  }
  const int m = static_cast<int>(live.size());
  mpq_class volume = 0;
  if (m < d) return volume;
  std::vector<int> pick(d);
  for (int i = 0; i < d; ++i) pick[i] = i;
  while (true) {
    std::vector<std::vector<mpq_class>> rows(d, std::vector<mpq_class>(d));
    mpq_class product = 1;
    for (int j = 0; j < d; ++j) {
      const int i = live[pick[j]];
      for (int r = 0; r < d; ++r) rows[j][r] = to_mpq(columns(r, i));
      product *=
          mpq_class(layout.thrusters[i].max_thrust_N) - mpq_class(layout.thrusters[i].min_thrust_N);
    }
    volume += abs(rational_determinant(std::move(rows))) * product;
    if (!next_combination(pick, m)) break;
  }
  return volume;
}

}  // namespace thrustspace::geom::internal
