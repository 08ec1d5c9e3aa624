#pragma once

// The exact engine behind attainable sets and redundancy: thruster segments scaled to integers,
// parallel columns merged, and the hyperplanes through the origin spanned by the generators.
// Everything here is exact (GMP integers); nothing is rounded.
#include <gmpxx.h>

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "geom/internal/exact.h"
#include "geom/layout.h"

namespace thrustspace::geom::internal {

using Integer = mpz_class;
using IntegerVector = std::vector<Integer>;

// Z = { sum_i T_i col_i : min_i <= T_i <= max_i } = (base + sum_c [0, 1] w_c p_c) / scale.
// Columns that are parallel or antiparallel share one class c with primitive direction p_c.
struct IntegerZonotope {
  int dimension = 3;
  Integer scale;                         // D > 0, a common denominator of every endpoint
  IntegerVector base;                    // D * sum_i (segment end with the smaller p-coordinate)
  std::vector<IntegerVector> direction;  // p_c: primitive integer vector, first non-zero > 0
  std::vector<Integer> weight;           // w_c > 0: the class's generator is G_c = w_c p_c
  // Per layout thruster:
  std::vector<int> class_of;     // its class, or -1 when failed or its column is zero
  std::vector<int> orientation;  // +1 when col_i is a positive multiple of p_c, -1 negative, 0
  std::vector<bool> failed;
  std::vector<bool> pushes_forward;   // max_i > 0: reaches along +col_i
  std::vector<bool> pushes_backward;  // min_i < 0: reaches along -col_i (two-sided)

  int classes() const { return static_cast<int>(direction.size()); }
  IntegerVector generator(int c) const;
};

// Beyond these many distinct column directions the exact hyperplane enumeration (O(m^3) in 3-D,
// O(m^5) hyperplanes in 6-D) would run for hours, and a 3-D set's facet lists take O(m^3) memory
// (1,500 directions took 5.9 GB before this bound; 600 take about 0.4 GB): callers refuse up front.
inline constexpr int kMaxClasses3 = 600;
inline constexpr int kMaxClasses6 = 48;

// Throws InputError naming the layout when the zonotope has too many distinct directions for
// the exact enumeration.
void check_enumerable(const struct IntegerZonotope& zonotope, const Layout& layout);

// Builds the integer zonotope of `columns` (dimension x n, exact) with the layout's bounds,
// leaving out thrusters marked in `failed` (size n, or empty for none). A thruster marked in
// `stuck` (size n, or empty) is held at max_thrust_N: it is marked failed (no generator) and its
// column times max_thrust_N is added to the base.
IntegerZonotope integer_zonotope(const RationalMatrix& columns, const Layout& layout,
                                 const std::vector<bool>& failed,
                                 const std::vector<bool>& stuck = {});

// A hyperplane through the origin, n . x = 0, spanned by dimension-1 independent directions.
struct Hyperplane {
  IntegerVector normal;           // n != 0 (primitive in 6-D; p_a x p_b of its first pair in 3-D)
  std::vector<signed char> sign;  // sign of n . p_c for every direction c, exact
  std::vector<int> in_plane;      // the c with n . p_c = 0, ascending
};

// Calls `visit` once for every distinct hyperplane spanned by dimension-1 linearly independent
// directions (no two of which may be parallel). dimension 3 or 6. In 3-D each sign is decided by
// a floating-point filter with a proven error bound, and exactly (GMP) whenever the filter cannot
// decide, so every sign is exact.
void for_each_hyperplane(const std::vector<IntegerVector>& directions, int dimension,
                         const std::function<void(const Hyperplane&)>& visit);

int rank(const std::vector<IntegerVector>& vectors, int dimension);

// Determinant of a square integer matrix (rows), by fraction-free (Bareiss) elimination.
Integer determinant(std::vector<IntegerVector> rows);

// The generalised cross product of dimension-1 vectors: n_k = (-1)^k det(rows without k).
// Zero exactly when the vectors are dependent.
IntegerVector normal_of(const std::vector<const IntegerVector*>& vectors, int dimension);

// Divides by the gcd of the components and makes the first non-zero component positive;
// returns the factor the vector was divided by (negative when its sign was flipped).
Integer make_primitive(IntegerVector& v);

Integer dot(const IntegerVector& a, const IntegerVector& b);

// Advances `pick`, an increasing k-subset of 0..m-1, to the next one in lexicographic order;
// false when it was the last.
bool next_combination(std::vector<int>& pick, int m);
// out = a . b, reusing out's storage.
void dot_into(Integer& out, const IntegerVector& a, const IntegerVector& b);

// The exact volume by the closed form over thrusters (not classes), independent of the engine:
// sum over dimension-subsets S of |det(col_S)| * prod_{i in S} (max_i - min_i).
mpq_class closed_form_volume(const RationalMatrix& columns, const Layout& layout,
                             const std::vector<bool>& failed);

mpq_class to_mpq(const Rational& q);

// Determinant of a small square rational matrix (rows), by Gaussian elimination.
mpq_class rational_determinant(std::vector<std::vector<mpq_class>> rows);

// A unit double vector along an integer vector of any size (no overflow for huge entries).
Eigen::VectorXd unit_double(const IntegerVector& v);

}  // namespace thrustspace::geom::internal
