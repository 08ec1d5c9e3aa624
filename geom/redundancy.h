#pragma once

#include <Eigen/Core>
#include <vector>

#include "geom/effectiveness.h"
#include "geom/layout.h"

namespace thrustspace::geom {

// A hyperplane through the origin spanned by columns, with the thrusters strictly on its weak
// side: failing exactly those leaves a half-space of directions unreachable.
struct CriticalHyperplane {
  Eigen::VectorXd normal;      // unit; the weak side is { x : normal . x > 0 }
  std::vector<int> in_plane;   // live thrusters whose columns lie in the hyperplane
  std::vector<int> weak_side;  // live thrusters that can push to the weak side
};

// Crawford's hyperplane-cut test (paper 1, "Algebraic method"), exact. For every hyperplane
// spanned by D-1 independent live columns, the thrusters that can push strictly to each side are
// counted (a two-sided thruster counts on both sides); the redundancy level is the smallest count
// minus 1, and -1 when the live columns do not positively span. A failure subset defeats the
// layout iff it contains { i : col_i . u > 0 } for some direction u; the minimal such sets (the
// minimal cut sets) occur at hyperplanes of this family, so they are enumerated exactly too.
struct Redundancy {
  Space space = Space::kTorque;
  int dimension = 3;
  int rank = 0;
  int level = -1;
  bool positively_spanning = false;
  int hyperplanes = 0;                             // distinct hyperplanes checked
  std::vector<CriticalHyperplane> critical;        // those whose weak side has level + 1 thrusters
  std::vector<std::vector<int>> minimal_cut_sets;  // thruster indices, by size then lexicographic
};

// `failed`: thruster indices already failed (they count on no side and in no cut set).
Redundancy redundancy(const Layout& layout, Space space, const std::vector<int>& failed = {});

}  // namespace thrustspace::geom
