#include "geom/internal/exact.h"

#include <mpfr.h>

#include <array>
#include <utility>

#include "geom/input_error.h"

namespace thrustspace::geom::internal {
namespace {

std::array<Rational, 3> Exact(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

}  // namespace

RationalMatrix exact_effectiveness(const Layout& layout, Space space) {
  if (!has_space(layout, space)) {
    throw InputError(layout.source, "thrusters",
                     std::string("a force direction for every thruster (position_m + direction, "
                                 "or force_direction beside torque_arm_m) for the ") +
                         space_name(space) + " space",
                     "a thruster given by torque_arm_m alone");
  }
  const int n = layout.size();
  RationalMatrix matrix(dimension(space), n);
  const std::array<Rational, 3> c = Exact(layout.center_of_mass_m);
  for (int i = 0; i < n; ++i) {
    const Thruster& thruster = layout.thrusters[i];
    std::array<Rational, 3> torque;
    if (thruster.torque_arm_m) {
      torque = Exact(*thruster.torque_arm_m);
    } else {
      const std::array<Rational, 3> r = Exact(*thruster.r_TB_B_m);
      const std::array<Rational, 3> u = Exact(*thruster.u_T_B);
      const std::array<Rational, 3> arm = {r[0] - c[0], r[1] - c[1], r[2] - c[2]};
      torque = {arm[1] * u[2] - arm[2] * u[1], arm[2] * u[0] - arm[0] * u[2],
                arm[0] * u[1] - arm[1] * u[0]};
    }
    int row = 0;
    if (space != Space::kTorque) {
      const std::array<Rational, 3> u = Exact(*thruster.u_T_B);
      for (int k = 0; k < 3; ++k) matrix(row++, i) = u[k];
    }
    if (space != Space::kForce) {
      for (int k = 0; k < 3; ++k) matrix(row++, i) = torque[k];
    }
  }
  return matrix;
}

int rank(RationalMatrix m) {
  int rank = 0;
  for (int col = 0; col < m.cols && rank < m.rows; ++col) {
    int pivot = -1;
    for (int r = rank; r < m.rows; ++r) {
      if (!CGAL::is_zero(m(r, col))) {
        pivot = r;
        break;
      }
    }
    if (pivot < 0) continue;
    for (int c = 0; c < m.cols; ++c) std::swap(m(pivot, c), m(rank, c));
    for (int r = rank + 1; r < m.rows; ++r) {
      if (CGAL::is_zero(m(r, col))) continue;
      const Rational factor = m(r, col) / m(rank, col);
      for (int c = col; c < m.cols; ++c) m(r, c) -= factor * m(rank, c);
    }
    ++rank;
  }
  return rank;
}

double to_double(mpq_srcptr value) {
  mpfr_t x;
  mpfr_init2(x, 53);
  mpfr_set_q(x, value, MPFR_RNDN);
  const double out = mpfr_get_d(x, MPFR_RNDN);
  mpfr_clear(x);
  return out;
}

}  // namespace thrustspace::geom::internal
