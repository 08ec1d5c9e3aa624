#pragma once

#include <Eigen/Core>

namespace thrustspace::alloc {

// min 1/2 x' H x - g' x subject to lower <= x <= upper, H symmetric positive definite, by a primal
// active-set method (finite for strictly convex problems). Returns the minimiser.
Eigen::VectorXd box_qp(const Eigen::MatrixXd& h, const Eigen::VectorXd& g,
                       const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

}  // namespace thrustspace::alloc
