#include "geom/internal/side_tables.h"

#include <Eigen/Geometry>

#include "geom/internal/exact_attainable_set.h"
#include "geom/internal/integer_zonotope.h"

namespace thrustspace::geom::internal {

RationalMatrix scaled_columns(const Layout& layout, Space space, double force_scale_m) {
  RationalMatrix columns = exact_effectiveness(layout, space);
  if (space == Space::kWrench) {
    const Rational scale(force_scale_m);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < columns.cols; ++c) columns(r, c) *= scale;
    }
  }
  return columns;
}

SideTables side_tables(const Layout& layout, Space space, double force_scale_m) {
  SideTables t;
  const int n = layout.size();
  t.exact = scaled_columns(layout, space, force_scale_m);
  const int d = t.exact.rows;
  t.dimension = d;
  t.columns.resize(d, n);
  for (int r = 0; r < d; ++r) {
    for (int c = 0; c < n; ++c) t.columns(r, c) = to_double(t.exact(r, c));
  }
  t.zonotope = integer_zonotope(t.exact, layout, {});
  const IntegerZonotope& z = t.zonotope;
  t.rank = rank(z.direction, d);
  if (t.rank < d) return t;
  for_each_hyperplane(z.direction, d, [&](const Hyperplane& h) {
    const Eigen::VectorXd u = unit_double(h.normal);
    for (int side : {1, -1}) {
      for (int i = 0; i < n; ++i) {
        const int c = z.class_of[i];
        const int sign = c < 0 ? 0 : side * h.sign[c] * z.orientation[i];
        t.projection.push_back(sign == 0 ? 0.0 : sign * std::abs(u.dot(t.columns.col(i))));
      }
      ++t.sides;
    }
  });
  return t;
}

double triple_determinant(const SideTables& t, int i, int j, int k) {
  const Eigen::Vector3d a = t.columns.col(i), b = t.columns.col(j), c = t.columns.col(k);
  const double permanent = std::abs(a[0]) * (std::abs(b[1] * c[2]) + std::abs(b[2] * c[1])) +
                           std::abs(a[1]) * (std::abs(b[2] * c[0]) + std::abs(b[0] * c[2])) +
                           std::abs(a[2]) * (std::abs(b[0] * c[1]) + std::abs(b[1] * c[0]));
  const double det = a.dot(b.cross(c));
  if (std::abs(det) > 64 * 0x1p-53 * permanent + 1e-290) return std::abs(det);
  std::vector<std::vector<mpq_class>> m(3, std::vector<mpq_class>(3));
  const int pick[3] = {i, j, k};
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col) m[r][col] = to_mpq(t.exact(r, pick[col]));
  }
  return std::abs(to_double(rational_determinant(std::move(m))));
}

}  // namespace thrustspace::geom::internal
