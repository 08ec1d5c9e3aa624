#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "geom/layout.h"

namespace thrustspace::reliability {

// Paper 1's layout search (Tables 2 and 3) as a multi-objective problem for pagmo2's NSGA-II.
// Each of the N thrusters sits on a cylinder of `radius_m` at a location angle theta in [-pi, pi],
// at z = +z_arm_m or -z_arm_m (an integer variable), and pushes along the direction of elevation
// alpha in [-pi/2, pi/2] and azimuth beta in [-pi, pi]: u = (cos a cos b, cos a sin b, sin a). Its
// torque column is r x u about the cylinder's centre. Objectives, both minimised, with every
// thruster at 1 N:
//   1. the layout's unreliability 1 - R, R = sum_k a_k r^(N-k) (1-r)^k from the exact active states
//      a_k (the audit), r = exp(-failure_rate t) (paper 1 Eqs. 21-24);
//   2. the common max thrust [N] that covers the required sphere after any `redundancy` failures
//      (the audit's exact sizing).
// Constraint (hard): exact redundancy level >= `redundancy`. A layout that misses it gets
// objectives worse than every feasible one, graded by how far it misses; the front holds feasible
// layouts only.
struct OptimizerOptions {
  int thrusters = 8;
  int redundancy = 2;             // K
  double sphere_radius_Nm = 0.1;  // [N·m] required torque sphere
  double radius_m = 0.3;          // [m] cylinder radius (paper 1 Table 2)
  double z_arm_m = 0.3;           // [m] axial position +-z (paper 1 Table 2)
  double failure_rate_per_s = 1e-4;
  double duration_s = 400.0;
  int population = 500;  // a multiple of 4, >= 8 (NSGA-II)
  int generations = 25;
  double crossover = 0.8;  // paper 1 Table 3's crossover fraction
  unsigned seed = 1;
  int threads = 0;  // 0: all hardware threads
  // After NSGA-II: a seeded (1+1) evolution strategy on the angles of the most reliable front
  // layout, lowering its required thrust without losing reliability or redundancy, for this many
  // evaluations (0: none). The front is rebuilt from the population and the polished layouts.
  int polish_evaluations = 4000;
  // Called after every generation with (generation, generations, best reliability so far).
  std::function<void(int, int, double)> on_generation;
  // NSGA-II's batch fitness evaluation (pagmo2's bfe): given the population's decision vectors
  // and the fitness of one, their fitnesses in order. Null: pagmo's thread_bfe on this process.
  // A distributed evaluator (optimize --mpi) runs the same search on every process in lockstep,
  // each process receiving every fitness, so that all take the same steps.
  using BatchEvaluator = std::function<std::vector<std::vector<double>>(
      const std::vector<std::vector<double>>&,
      const std::function<std::vector<double>(const std::vector<double>&)>&)>;
  BatchEvaluator batch_evaluator;
};

struct OptimizedLayout {
  geom::Layout layout;            // geometric form, every max thrust = required_thrust_N
  std::vector<double> variables;  // theta, alpha, beta per thruster, then the z sides
  int redundancy_level = -1;
  std::vector<uint64_t> active_states_by_failures;
  uint64_t active_states = 0;  // all of them
  double reliability = 0.0;
  double required_thrust_N = 0.0;  // [N]
};

struct OptimizerResult {
  std::vector<OptimizedLayout> front;  // non-dominated, feasible, by reliability (best first)
  unsigned long long evaluations = 0;  // NSGA-II's
  unsigned long long polish_evaluations = 0;  // the polish's
  int feasible_in_final_population = 0;
  // (reliability, required thrust [N]) of every feasible final member, for the trade-off plot.
  std::vector<std::pair<double, double>> feasible_points;
};

// Throws geom::InputError for options out of range (naming the flag: --thrusters, --population...).
inline constexpr double kMaxOptimizerEvaluations = 1e6;

// Throws geom::InputError naming the first option out of range (also done by optimize_layout).
void check_optimizer_options(const OptimizerOptions& options);

OptimizerResult optimize_layout(const OptimizerOptions& options);

// The layout for a variable vector (exposed for tests and for re-evaluation).
geom::Layout layout_from_variables(const std::vector<double>& x, const OptimizerOptions& options);

// Reliability from active states by number of failures with one thruster reliability r.
double reliability_from_active_states(const std::vector<uint64_t>& active, int thrusters, double r);

}  // namespace thrustspace::reliability
