#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "geom/effectiveness.h"
#include "geom/layout.h"

namespace thrustspace::alloc {

// What an allocator works on: a layout's columns in one space, the thrust bounds, and which
// thrusters have failed (they always get 0 N).
struct AllocationProblem {
  geom::Space space = geom::Space::kTorque;
  Eigen::MatrixXd columns;       // D x n [N·m/N or N/N]
  Eigen::VectorXd min_thrust_N;  // n
  Eigen::VectorXd max_thrust_N;  // n
  std::vector<bool> failed;      // n
  std::vector<std::string> ids;  // n, for messages
  geom::Layout layout;           // the layout it came from (direct allocation needs its AMS)

  int dimension() const { return static_cast<int>(columns.rows()); }
  int thrusters() const { return static_cast<int>(columns.cols()); }
  std::vector<int> live() const;
};

// Throws geom::InputError for a space the layout lacks or a failed index out of range.
AllocationProblem allocation_problem(const geom::Layout& layout, geom::Space space,
                                     const std::vector<int>& failed = {});

enum class AllocationStatus { kExact, kSaturated, kInfeasible };
const char* status_name(AllocationStatus status);  // "exact", "saturated", "infeasible"

// One allocation: thrust always within [min_i, max_i] and 0 on failed thrusters.
struct Allocation {
  Eigen::VectorXd thrust_N;  // n
  Eigen::VectorXd achieved;  // D: columns * thrust
  Eigen::VectorXd residual;  // D: desired - achieved
  AllocationStatus status = AllocationStatus::kExact;
  std::string why;  // for saturated and infeasible
};

// Tolerance deciding "exact": |residual| <= kExactTolerance * max(|desired|, 1e-6 x the largest
// |column entry| x the largest max thrust).
inline constexpr double kExactTolerance = 1e-9;

// Allocators are stateless after construction for a given problem: allocate() may be called
// every control step without re-factorising. allocate() is thread-safe.
class Allocator {
 public:
  virtual ~Allocator() = default;
  virtual const char* name() const = 0;
  virtual Allocation allocate(const Eigen::Ref<const Eigen::VectorXd>& desired) const = 0;
};

// The allocator of a layout with jets stuck open at max_thrust_N: `inner` allocates on
// `problem`, where the stuck jets (`stuck_on`, indices of problem.layout) are failed; given a
// demand it allocates the demand minus their columns x max, reports them at max and the achieved
// vector with their share (the residual stays the inner allocator's). Its name is the inner one's.
std::unique_ptr<Allocator> with_stuck_on(std::unique_ptr<Allocator> inner,
                                         const AllocationProblem& problem,
                                         const std::vector<int>& stuck_on);
// The stuck jets' share: sum of their columns x max_thrust_N.
Eigen::VectorXd stuck_share(const AllocationProblem& problem, const std::vector<int>& stuck_on);

// Frees the LP solver's per-thread environment (GLPK keeps one per thread that used it, not freed
// when the thread ends). Call at the end of a thread that built lp allocators, once none of them
// is alive any more.
void release_thread_lp_environment();

inline constexpr double kLexicographicThrustWeight = 1e-6;

struct AllocatorOptions {
  Eigen::VectorXd lp_cost;  // lp: cost per thruster (default all 1: minimum fuel)
  // qp: min w |W_u (T - T_d)|^2 + |W_v (B T - M)|^2. A tiny w prefers the thrust nearest T_d among
  // exact solutions and keeps the problem strictly convex; w is relative to the columns' scale.
  // Up to kLexicographicThrustWeight, w only breaks ties: qp then returns the exact w -> 0 limit
  // (least residual first, then the least |W_u (T - T_d)|) and reaches the whole attainable set.
  double qp_thrust_weight = 1e-10;
  Eigen::VectorXd qp_thrust_weights;    // W_u diagonal, per thruster (default all 1)
  Eigen::VectorXd qp_preferred_thrust;  // T_d, per thruster [N] (default 0)
  Eigen::VectorXd qp_axis_weights;      // W_v diagonal, per axis (default all 1)
  int enum_levels = 20;  // enum: steps per thruster in a firing window (10 ms of 200 ms)
  double enum_max_combinations = 2e6;  // enum: refuse larger searches (each call visits them all)
  // enum: error weight per axis (D; default all 1): minimises sum_r w_r (B T - M)_r^2. Paper 2's
  // W' = diag(1, W_mf) of a channel is weights 1 on force rows and W_mf / d^2 on torque rows.
  Eigen::VectorXd enum_axis_weights;
};

// Names: pinv, rpi, direct, lp, qp, enum. Throws geom::InputError for an unknown name (naming
// `make_allocator(name)`) or a problem the allocator cannot take (enum on too many thrusters).
std::unique_ptr<Allocator> make_allocator(const std::string& name, const AllocationProblem& problem,
                                          const AllocatorOptions& options = {});

std::vector<std::string> allocator_names();

// Fills achieved, residual and status (exact when the residual is within tolerance) for a thrust.
Allocation finish(const AllocationProblem& problem, const Eigen::VectorXd& thrust,
                  const Eigen::Ref<const Eigen::VectorXd>& desired, const std::string& why = "");

}  // namespace thrustspace::alloc
