#pragma once

// The allocator implementations behind make_allocator; one file each.
#include <memory>
#include <optional>
#include <vector>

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
// enum's reach near the origin: every distinct B T of its quantised commands with |B T| <= radius;
// empty when there are more than `limit` or the search would keep more than 10 x `limit` partial
// sums (alloc/enumeration.cpp; throws as make_enum for a search above its options' cap).
std::optional<std::vector<Eigen::VectorXd>> enum_commands_within(const AllocationProblem& problem,
                                                                 const AllocatorOptions& options,
                                                                 double radius, std::size_t limit);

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
