#pragma once

// The allocator implementations behind make_allocator; one file each.
#include <memory>

#include "alloc/allocator.h"

namespace thrustspace::alloc::internal {

std::unique_ptr<Allocator> make_pinv(const AllocationProblem& problem);
std::unique_ptr<Allocator> make_rpi(const AllocationProblem& problem);
std::unique_ptr<Allocator> make_direct(const AllocationProblem& problem);
std::unique_ptr<Allocator> make_lp(const AllocationProblem& problem,
                                   const AllocatorOptions& options);
std::unique_ptr<Allocator> make_qp(const AllocationProblem& problem,
                                   const AllocatorOptions& options);
std::unique_ptr<Allocator> make_enum(const AllocationProblem& problem,
                                     const AllocatorOptions& options);

// The pseudo-inverse of `columns` keeping exactly `rank` singular values (rank decided exactly by
// the caller), m x D.
Eigen::MatrixXd pseudo_inverse(const Eigen::MatrixXd& columns, int rank);

// Columns of the live thrusters, D x m, and their bounds.
struct LiveColumns {
  std::vector<int> index;  // live thruster -> layout thruster
  Eigen::MatrixXd columns;
  Eigen::VectorXd min, max;
};
LiveColumns live_columns(const AllocationProblem& problem);

}  // namespace thrustspace::alloc::internal
