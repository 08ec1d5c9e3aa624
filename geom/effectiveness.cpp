#include "geom/effectiveness.h"

#include <cmath>

#include "geom/input_error.h"
#include "geom/internal/exact.h"

namespace thrustspace::geom {

const char* space_name(Space space) {
  switch (space) {
    case Space::kTorque:
      return "torque";
    case Space::kForce:
      return "force";
    case Space::kWrench:
      return "wrench";
  }
  return "?";
}

int dimension(Space space) { return space == Space::kWrench ? 6 : 3; }

Space parse_space(const std::string& text, const std::string& source) {
  for (Space space : {Space::kTorque, Space::kForce, Space::kWrench}) {
    if (text == space_name(space)) return space;
  }
  throw InputError(source, "", "one of torque, force, wrench", "\"" + text + "\"");
}

bool has_space(const Layout& layout, Space space) {
  return space == Space::kTorque || layout.has_force_directions();
}

int exact_rank(const Eigen::Ref<const Eigen::MatrixXd>& matrix) {
  internal::RationalMatrix exact(static_cast<int>(matrix.rows()), static_cast<int>(matrix.cols()));
  for (int r = 0; r < matrix.rows(); ++r) {
    for (int c = 0; c < matrix.cols(); ++c) exact(r, c) = internal::Rational(matrix(r, c));
  }
  return internal::rank(exact);
}

Eigen::MatrixXd effectiveness_matrix(const Layout& layout, Space space) {
  const internal::RationalMatrix exact = internal::exact_effectiveness(layout, space);
  Eigen::MatrixXd matrix(exact.rows, exact.cols);
  for (int c = 0; c < exact.cols; ++c) {
    for (int r = 0; r < exact.rows; ++r) {
      matrix(r, c) = internal::to_double(exact(r, c));
      if (!std::isfinite(matrix(r, c))) {
        throw InputError(layout.source, "thrusters[" + std::to_string(c) + "]",
                         std::string("a ") + space_name(space) +
                             " column within double range (positions and arms of sane size)",
                         "an entry that overflows");
      }
    }
  }
  return matrix;
}

}  // namespace thrustspace::geom
