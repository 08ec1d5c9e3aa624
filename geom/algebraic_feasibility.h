#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "geom/effectiveness.h"
#include "geom/layout.h"

namespace thrustspace::geom {

// Paper 1's algebraic method (Ghobadi et al. 2020, "Algebraic method", Eqs. 8-9, after Crawford
// and Wiktor): the columns positively span the space, i.e. every direction is reachable with
// thrust within [min_i, max_i], iff the matrix has full rank and a null-space vector N with
// B N = 0 exists that is strictly positive on every one-sided thruster (min_i >= 0; a two-sided
// thruster's entry is free). Every decision is exact (rational arithmetic on the given doubles).
struct AlgebraicFeasibility {
  Space space = Space::kTorque;
  int dimension = 3;
  int rank = 0;  // exact
  bool full_rank = false;
  // The positive null vector that maximises its smallest one-sided component among those with
  // max |component| = 1 (so the all-equal vector, all ones, whenever it is one), found by an exact
  // rational LP; normalised to max |component| 1. Empty when none exists, or when every thruster
  // is two-sided (then full rank alone decides).
  std::optional<Eigen::VectorXd> positive_null_vector;
  bool is_positively_spanning = false;
  // Beyond kMaxExactLpThrusters the exact LP (minutes at a few hundred thrusters) is skipped: the
  // decision then comes from the exact hyperplane test (geom::redundancy) and no vector is given.
  bool null_vector_skipped = false;
};

inline constexpr int kMaxExactLpThrusters = 120;

// Throws InputError when the layout has no such space (see has_space).
AlgebraicFeasibility algebraic_feasibility(const Layout& layout, Space space);

// The same positive null vector for any matrix of doubles (taken exactly): strictly positive on
// the columns not marked two-sided, normalised to max |component| 1; empty when none exists.
std::optional<Eigen::VectorXd> positive_null_vector(
    const Eigen::Ref<const Eigen::MatrixXd>& columns, const std::vector<bool>& two_sided);

}  // namespace thrustspace::geom
