#pragma once

#include <initializer_list>
#include <random>
#include <string>

#include "geom/layout.h"

namespace thrustspace::geom::testing {

// A matrix-form layout: one thruster per torque column, ids "1", "2", ...
inline Layout MatrixLayout(std::initializer_list<Eigen::Vector3d> columns, double min_N = 0.0,
                           double max_N = 1.0) {
  Layout layout;
  layout.name = "test";
  layout.source = "test";
  for (const Eigen::Vector3d& column : columns) {
    Thruster t;
    t.id = std::to_string(layout.thrusters.size() + 1);
    t.torque_arm_m = column;
    t.min_thrust_N = min_N;
    t.max_thrust_N = max_N;
    layout.thrusters.push_back(t);
  }
  return layout;
}

// A geometric thruster at r pushing along u (made unit).
inline Thruster GeometricThruster(const std::string& id, const Eigen::Vector3d& r,
                                  const Eigen::Vector3d& u, double max_N = 1.0) {
  Thruster t;
  t.id = id;
  t.r_TB_B_m = r;
  t.u_T_B = unit_direction(u);
  t.max_thrust_N = max_N;
  return t;
}

// Between min_n and max_n thrusters whose torque columns lie on the integer lattice [-2, 2]^3, so
// that parallel, antiparallel, coplanar and rank-deficient cases are common. `bounds(thruster,
// rng)` sets each thruster's bounds after its column is drawn. Seeded by the caller's generator.
template <typename Rng, typename Bounds>
Layout RandomLatticeLayout(Rng& rng, int min_n, int max_n, Bounds bounds) {
  std::uniform_int_distribution<int> small(-2, 2);
  std::uniform_int_distribution<int> count(min_n, max_n);
  Layout layout;
  layout.source = "random";
  const int n = count(rng);
  for (int i = 0; i < n; ++i) {
    Thruster t;
    t.id = std::to_string(i + 1);
    t.torque_arm_m = Eigen::Vector3d(small(rng), small(rng), small(rng));
    bounds(t, rng);
    layout.thrusters.push_back(t);
  }
  return layout;
}

}  // namespace thrustspace::geom::testing
