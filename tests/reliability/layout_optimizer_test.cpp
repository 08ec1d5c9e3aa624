#include "reliability/layout_optimizer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "geom/input_error.h"
#include "geom/redundancy.h"

namespace thrustspace::reliability {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

OptimizerOptions Small(unsigned seed) {
  OptimizerOptions o;
  o.thrusters = 8;
  o.redundancy = 2;
  o.population = 40;
  o.generations = 12;
  o.polish_evaluations = 200;
  o.threads = 2;
  o.seed = seed;
  return o;
}

TEST(LayoutOptimizer, ReliabilityFromActiveStatesIsPaperEquations23And24) {
  const double r = std::exp(-1e-4 * 400.0);
  EXPECT_NEAR(reliability_from_active_states({1, 8, 16, 8, 2}, 8, r), 0.9829762, 5e-8);    // Eq. 23
  EXPECT_NEAR(reliability_from_active_states({1, 8, 28, 40, 20}, 8, r), 0.9991049, 5e-8);  // Eq. 24
}

TEST(LayoutOptimizer, VariablesMapToTheCylinderOfTableTwo) {
  OptimizerOptions o = Small(1);
  std::vector<double> x(4 * o.thrusters, 0.0);
  x[0] = M_PI / 2;         // thruster 1 at theta = 90 deg
  x[1] = M_PI / 2;         // pushing straight up (alpha = 90 deg)
  x[3 * o.thrusters] = 1;  // on the +z side
  const geom::Layout layout = layout_from_variables(x, o);
  ASSERT_EQ(layout.size(), 8);
  EXPECT_NEAR((*layout.thrusters[0].r_TB_B_m - Eigen::Vector3d(0, 0.3, 0.3)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((*layout.thrusters[0].u_T_B - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(layout.thrusters[1].r_TB_B_m->z(), -0.3, 0.0);  // integer 0: the -z side
  for (const geom::Thruster& t : layout.thrusters) {
    EXPECT_NEAR(t.r_TB_B_m->head<2>().norm(), 0.3, 1e-15);
    EXPECT_NEAR(t.u_T_B->norm(), 1.0, 1e-15);
  }
}

TEST(LayoutOptimizer, FrontIsFeasibleSortedAndReproducible) {
  const OptimizerResult a = optimize_layout(Small(7));
  ASSERT_FALSE(a.front.empty());
  EXPECT_EQ(a.evaluations, 40u * 13u);  // initial population + 12 generations
  // The polish's 200, then 1 to 8 rounds of the z-side moves: 8 jets, each polished for
  // max(20, 200 / 8) = 25 evaluations after its own.
  ASSERT_GE(a.polish_evaluations, 200u + 8u * 26u);
  EXPECT_EQ((a.polish_evaluations - 200u) % (8u * 26u), 0u);
  EXPECT_LE((a.polish_evaluations - 200u) / (8u * 26u), 8u);
  for (std::size_t k = 0; k < a.front.size(); ++k) {
    const OptimizedLayout& f = a.front[k];
    // The hard constraint, re-checked independently on the written layout.
    EXPECT_GE(geom::redundancy(f.layout, geom::Space::kTorque).level, 2);
    EXPECT_GE(f.redundancy_level, 2);
    EXPECT_GT(f.required_thrust_N, 0.0);
    if (k > 0) {  // best reliability first; a front trades it against thrust
      EXPECT_LE(f.reliability, a.front[k - 1].reliability);
      EXPECT_LT(f.required_thrust_N, a.front[k - 1].required_thrust_N);
    }
  }
  const OptimizerResult b = optimize_layout(Small(7));  // same seed, threads and all
  ASSERT_EQ(a.front.size(), b.front.size());
  for (std::size_t k = 0; k < a.front.size(); ++k) {
    EXPECT_EQ(a.front[k].variables, b.front[k].variables);
  }
  const OptimizerResult c = optimize_layout(Small(8));
  EXPECT_NE(c.front.front().variables, a.front.front().variables);
}

// OptimizerOptions::batch_evaluator (what optimize --mpi plugs in): a serial evaluator gives the
// front and the evaluation count that pagmo's thread_bfe gives, and sees every batch.
TEST(LayoutOptimizer, ABatchEvaluatorReplacesTheThreadEvaluator) {
  const OptimizerResult threads = optimize_layout(Small(7));
  OptimizerOptions o = Small(7);
  std::size_t batches = 0, evaluated = 0;
  o.batch_evaluator = [&](const std::vector<std::vector<double>>& xs,
                          const std::function<std::vector<double>(const std::vector<double>&)>& f) {
    ++batches;
    std::vector<std::vector<double>> out;
    for (const std::vector<double>& x : xs) out.push_back(f(x));
    evaluated += xs.size();
    return out;
  };
  const OptimizerResult hooked = optimize_layout(o);
  EXPECT_EQ(batches, 13u);  // the initial population and 12 generations
  EXPECT_EQ(evaluated, 40u * 13u);
  EXPECT_EQ(hooked.evaluations, threads.evaluations);
  ASSERT_EQ(hooked.front.size(), threads.front.size());
  for (std::size_t k = 0; k < hooked.front.size(); ++k) {
    EXPECT_EQ(hooked.front[k].variables, threads.front[k].variables);
  }
}

TEST(LayoutOptimizer, UnreachableRedundancyGivesAnEmptyFront) {
  OptimizerOptions o = Small(3);
  o.thrusters = 6;
  o.redundancy = 2;  // 6 thrusters cannot survive every double failure in 3-D
  o.generations = 4;
  const OptimizerResult r = optimize_layout(o);
  EXPECT_TRUE(r.front.empty());
  EXPECT_EQ(r.feasible_in_final_population, 0);
}

TEST(LayoutOptimizer, BadOptionsNameTheirField) {
  using E = geom::InputError;
  OptimizerOptions o = Small(1);
  o.population = 50;
  EXPECT_THAT(
      [&] { optimize_layout(o); },
      ThrowsMessage<E>(HasSubstr("OptimizerOptions::population: expected a multiple of 4")));
  o = Small(1);
  o.thrusters = 30;
  EXPECT_THAT([&] { optimize_layout(o); },
              ThrowsMessage<E>(HasSubstr("OptimizerOptions::thrusters")));
  o = Small(1);
  o.redundancy = 5;
  EXPECT_THAT([&] { optimize_layout(o); },
              ThrowsMessage<E>(HasSubstr("OptimizerOptions::redundancy")));
  o = Small(1);
  o.sphere_radius_Nm = 0.0;
  EXPECT_THAT([&] { optimize_layout(o); },
              ThrowsMessage<E>(HasSubstr("OptimizerOptions::sphere_radius_Nm")));
}

}  // namespace
}  // namespace thrustspace::reliability
