#pragma once

// What the fast audits share: the columns of a layout, the hyperplanes of its nominal arrangement
// (a superset of every remainder's facet normals) with each column's signed projection on them,
// 64-bit fixed point, and the exactly-signed triple determinants of the closed-form volume.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "geom/effectiveness.h"
#include "geom/internal/exact.h"
#include "geom/internal/integer_zonotope.h"
#include "geom/layout.h"

namespace thrustspace::geom::internal {

// 64-bit fixed point: every value is rounded once to a multiple of 2^-k with k chosen so that the
// largest sum stays below 2^62; sums of such integers are then exact, in any order and any thread.
struct FixedPoint {
  double factor = 1.0;  // value * factor = integer
  static FixedPoint For(double largest_sum) {
    FixedPoint f;
    if (largest_sum > 0.0) f.factor = std::ldexp(1.0, 61 - std::ilogb(largest_sum));
    return f;
  }
  int64_t Of(double value) const { return std::llround(value * factor); }
  // factor is a power of two: multiplying by its inverse is exact.
  double Value(int64_t x) const { return static_cast<double>(x) * (1.0 / factor); }
};

// The exact columns of the space, force rows times force_scale_m in the wrench space.
RationalMatrix scaled_columns(const Layout& layout, Space space, double force_scale_m);

struct SideTables {
  int dimension = 3;
  int rank = 0;   // of all columns
  int sides = 0;  // 2 per hyperplane: side 2p is +n_p, 2p+1 is -n_p
  // projection[s * n + i] = u_s . col_i with u_s the unit normal of side s; exactly 0 for a column
  // in the hyperplane, and of the exact sign otherwise.
  std::vector<double> projection;
  Eigen::MatrixXd columns;  // dimension x n, the exact columns rounded
  RationalMatrix exact{0, 0};
  IntegerZonotope zonotope;  // of every thruster (its classes span the hyperplanes)
};
// Empty (no sides) when the columns do not span the space.
SideTables side_tables(const Layout& layout, Space space, double force_scale_m);

// |det(col_i, col_j, col_k)| of 3-D columns, 0 exactly when the exact determinant is 0.
double triple_determinant(const SideTables& t, int i, int j, int k);

}  // namespace thrustspace::geom::internal
