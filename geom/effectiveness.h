#pragma once

#include <Eigen/Core>
#include <string>

#include "geom/layout.h"

namespace thrustspace::geom {

// The vector spaces a layout acts in.
enum class Space { kTorque, kForce, kWrench };

const char* space_name(Space space);  // "torque", "force", "wrench"
int dimension(Space space);           // 3, 3, 6
// Parses "torque", "force" or "wrench"; throws InputError naming `source` (the caller's name for
// the text).
Space parse_space(const std::string& text, const std::string& source);

// True when the layout has columns in `space`: torque always; force and wrench only when every
// thruster has a force direction (geometric form, or torque_arm_m with force_direction).
bool has_space(const Layout& layout, Space space);

// The effectiveness matrix, dimension(space) x n, one column per thruster in layout order:
//   torque  b_i = (r_TB_B_i - c) x u_T_B_i [N·m/N]  (or torque_arm_m as given),
//   force   u_T_B_i [N/N],
//   wrench  [u_T_B_i; b_i] (force rows first).
// Each entry is the exact value of the given doubles rounded once to double.
// Throws InputError when the layout has no such space or an entry overflows.
Eigen::MatrixXd effectiveness_matrix(const Layout& layout, Space space);

// The exact rank of a matrix of doubles (rational elimination on the given values; no tolerance).
int exact_rank(const Eigen::Ref<const Eigen::MatrixXd>& matrix);

}  // namespace thrustspace::geom
