#include "alloc/allocator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "geom/attainable_set.h"
#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "tests/layout_support.h"
#include "tests/test_support.h"

namespace thrustspace::alloc {
namespace {

constexpr double kReproduce = 1e-9;  // [N·m] torque reproduced by direct and lp

void ExpectInBounds(const AllocationProblem& p, const Allocation& a) {
  for (int i = 0; i < p.thrusters(); ++i) {
    EXPECT_GE(a.thrust_N[i], p.min_thrust_N[i]) << i;
    EXPECT_LE(a.thrust_N[i], p.max_thrust_N[i]) << i;
    if (p.failed[i]) {
      EXPECT_EQ(a.thrust_N[i], 0.0) << i;
    }
  }
}

// Random torques inside the AMS: a random direction scaled to a random fraction of the boundary.
std::vector<Eigen::VectorXd> InsideTorques(const geom::AttainableSet& ams, int count,
                                           unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> fraction(0.0, 0.999);
  std::vector<Eigen::VectorXd> out;
  while (static_cast<int>(out.size()) < count) {
    Eigen::VectorXd d(ams.ambient_dimension);
    for (int k = 0; k < d.size(); ++k) d[k] = normal(rng);
    d.normalize();
    double boundary = HUGE_VAL;
    for (const geom::AttainableFacet& f : ams.facets) {
      if (f.normal.dot(d) > 0) boundary = std::min(boundary, f.offset / f.normal.dot(d));
    }
    out.push_back(fraction(rng) * boundary * d);
  }
  return out;
}

class ReproducesInsideTheAms
    : public ::testing::TestWithParam<std::tuple<const char*, const char*>> {};

TEST_P(ReproducesInsideTheAms, NominalAndAfterFailures) {
  const auto [file, name] = GetParam();
  const geom::Layout layout = thrustspace::testing::LoadLayout(file);
  // Nominal, and after every single failure that leaves the origin interior.
  std::vector<std::vector<int>> subsets = {{}};
  for (int i = 0; i < layout.size(); ++i) subsets.push_back({i});
  for (const std::vector<int>& failed : subsets) {
    geom::AttainableSetOptions options;
    options.failed = failed;
    options.vertices = false;
    const geom::AttainableSet ams = geom::attainable_set(layout, options);
    if (!ams.origin_interior) continue;
    const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque, failed);
    const std::unique_ptr<Allocator> allocator = make_allocator(name, problem);
    for (const Eigen::VectorXd& m : InsideTorques(ams, 60, 3 + failed.size())) {
      const Allocation a = allocator->allocate(m);
      EXPECT_EQ(a.status, AllocationStatus::kExact) << name << " " << m.transpose();
      EXPECT_LT((problem.columns * a.thrust_N - m).norm(), kReproduce);
      ExpectInBounds(problem, a);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PaperLayouts, ReproducesInsideTheAms,
                         ::testing::Combine(::testing::Values("ghobadi2020-config1.json",
                                                              "ghobadi2020-config2.json",
                                                              "ghobadi2020-config3.json"),
                                            ::testing::Values("direct", "lp")));

TEST(Allocators, NoneEverLeavesTheBoundsOrUsesAFailedThruster) {
  const geom::Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  std::mt19937 rng(9);
  std::normal_distribution<double> normal(0.0, 2.0);
  for (const std::vector<int>& failed : {std::vector<int>{}, {0}, {1, 4}, {0, 1, 2}}) {
    const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque, failed);
    for (const char* name : {"pinv", "rpi", "direct", "lp", "qp"}) {
      const std::unique_ptr<Allocator> allocator = make_allocator(name, problem);
      for (int k = 0; k < 40; ++k) {
        const Eigen::Vector3d m(normal(rng), normal(rng), normal(rng));
        const Allocation a = allocator->allocate(m);
        ExpectInBounds(problem, a);
        EXPECT_LT((a.achieved - problem.columns * a.thrust_N).norm(), 1e-12);
        if (a.status != AllocationStatus::kExact) {
          EXPECT_FALSE(a.why.empty());
        }
      }
    }
  }
}

TEST(Allocators, DirectAndLpKeepTheDirectionWhenSaturated) {
  const geom::Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
  const Eigen::Vector3d far(30.0, -10.0, 5.0);
  for (const char* name : {"direct", "lp"}) {
    const Allocation a = make_allocator(name, problem)->allocate(far);
    EXPECT_EQ(a.status, AllocationStatus::kSaturated);
    EXPECT_NEAR(a.achieved.normalized().dot(far.normalized()), 1.0, 1e-9) << name;
  }
  // Both stop at the same boundary point: the AMS along that direction.
  EXPECT_NEAR((make_allocator("direct", problem)->allocate(far).achieved -
               make_allocator("lp", problem)->allocate(far).achieved)
                  .norm(),
              0.0, 1e-8);
}

TEST(Allocators, PinvOffsetsByTheAllEqualNullVector) {
  // Config 3's columns sum to zero: pinv's thrust is B+ M plus the smallest multiple of all ones
  // that lifts every thruster to 0, so at least one thruster is exactly off.
  const AllocationProblem problem = allocation_problem(
      thrustspace::testing::LoadLayout("ghobadi2020-config3.json"), geom::Space::kTorque);
  const Allocation a = make_allocator("pinv", problem)->allocate(Eigen::Vector3d(0.2, 0.1, -0.1));
  EXPECT_EQ(a.status, AllocationStatus::kExact);
  EXPECT_NEAR(a.thrust_N.minCoeff(), 0.0, 1e-15);
}

TEST(Allocators, PinvDecidesRankExactly) {
  // Failing 5 of config 3's thrusters leaves 3 columns; one more leaves rank 2: an out-of-plane
  // torque is then reported, not amplified by a near-singular inverse.
  const geom::Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config1.json");
  // Config 1 without every +-z thruster: rank 2.
  const AllocationProblem problem =
      allocation_problem(layout, geom::Space::kTorque, {12, 13, 14, 15, 16, 17});
  const Allocation a = make_allocator("pinv", problem)->allocate(Eigen::Vector3d(0.1, 0.1, 0.1));
  EXPECT_EQ(a.status, AllocationStatus::kSaturated);
  EXPECT_THAT(a.why, ::testing::HasSubstr("rank 2"));
  EXPECT_NEAR(a.achieved[0], 0.1, 1e-12);
  EXPECT_NEAR(a.achieved[2], 0.0, 1e-15);
}

TEST(Allocators, EnumOnOneSpheresChannel) {
  // Paper 2's channel x: thrusters 0, 1 (+x) and 6, 7 (-x) as two back-to-back pairs
  // (0 with 6, 1 with 7): 41 x 41 = 1681 commands.
  geom::Layout spheres = thrustspace::testing::LoadLayout("spheres.json");
  geom::Layout channel = spheres;
  channel.thrusters = {spheres.thrusters[0], spheres.thrusters[1], spheres.thrusters[6],
                       spheres.thrusters[7]};
  const AllocationProblem problem = allocation_problem(channel, geom::Space::kWrench);
  const std::unique_ptr<Allocator> enumeration = make_allocator("enum", problem);
  // Force 0.06 N along +x with no torque: both +x thrusters at a quarter of 0.12 N... or one pair.
  Eigen::VectorXd wrench = Eigen::VectorXd::Zero(6);
  wrench[0] = 0.06;
  const Allocation a = enumeration->allocate(wrench);
  EXPECT_EQ(a.status, AllocationStatus::kExact);
  EXPECT_NEAR(a.thrust_N[0] + a.thrust_N[1] - a.thrust_N[2] - a.thrust_N[3], 0.06, 1e-12);
  for (int i : {0, 1}) EXPECT_TRUE(a.thrust_N[i] == 0.0 || a.thrust_N[i + 2] == 0.0);
  // A failed thruster leaves 41 x 21 = 861 commands and still never fires its partner with it.
  const AllocationProblem failed = allocation_problem(channel, geom::Space::kWrench, {0});
  const Allocation b = make_allocator("enum", failed)->allocate(wrench);
  EXPECT_EQ(b.thrust_N[0], 0.0);
  // Coupled groups too many to search are refused with a clear message (config 3: 21^8).
  EXPECT_THAT(
      [&] {
        make_allocator(
            "enum", allocation_problem(thrustspace::testing::LoadLayout("ghobadi2020-config3.json"),
                                       geom::Space::kTorque));
      },
      ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("combinations")));
}

TEST(Allocators, EnumSearchesSpheresChannelsAsIndependentBlocks) {
  // The whole SPHERES wrench problem: three channels (Fx, My), (Fy, Mz), (Fz, Mx) of two pairs
  // each, searched one by one. The result must equal a search of each channel on its own.
  const geom::Layout spheres = thrustspace::testing::LoadLayout("spheres.json");
  const AllocationProblem problem = allocation_problem(spheres, geom::Space::kWrench, {9});
  AllocatorOptions options;
  options.enum_axis_weights = Eigen::VectorXd::Ones(6);
  options.enum_axis_weights.tail(3).setConstant(2.0 / (0.0965 * 0.0965));
  const std::unique_ptr<Allocator> whole = make_allocator("enum", problem, options);
  Eigen::VectorXd wrench(6);
  wrench << 0.013, -0.021, 0.004, -0.0011, 0.0007, 0.0019;
  const Allocation a = whole->allocate(wrench);
  const int channels[3][4] = {{0, 1, 6, 7}, {2, 3, 8, 9}, {4, 5, 10, 11}};
  for (const auto& members : channels) {
    geom::Layout channel = spheres;
    channel.thrusters.clear();
    std::vector<int> failed;
    for (int k = 0; k < 4; ++k) {
      channel.thrusters.push_back(spheres.thrusters[members[k]]);
      if (members[k] == 9) failed.push_back(k);
    }
    const Allocation b =
        make_allocator("enum", allocation_problem(channel, geom::Space::kWrench, failed), options)
            ->allocate(wrench);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(a.thrust_N[members[k]], b.thrust_N[k]) << members[k];
  }
  EXPECT_EQ(a.thrust_N[9], 0.0);
  // A brute-force check of one channel: no level pair has a smaller weighted error.
  const double w = options.enum_axis_weights[4];
  const double best =
      std::pow(a.achieved[0] - wrench[0], 2) + w * std::pow(a.achieved[4] - wrench[4], 2);
  for (int p = -20; p <= 20; ++p) {
    for (int q = -20; q <= 20; ++q) {
      const double f = 0.12 * (p + q) / 20.0;
      const double m = 0.0965 * 0.12 * (p - q) / 20.0;
      EXPECT_GE(std::pow(f - wrench[0], 2) + w * std::pow(m - wrench[4], 2), best - 1e-15);
    }
  }
  // Heavier torque weights trade force error for torque error.
  AllocatorOptions force_only;
  force_only.enum_axis_weights = Eigen::VectorXd::Ones(6);
  force_only.enum_axis_weights.tail(3).setZero();
  const Allocation c = make_allocator("enum", problem, force_only)->allocate(wrench);
  EXPECT_LE(std::abs(c.residual[0]), std::abs(a.residual[0]) + 1e-15);
}

TEST(Allocators, LpCostAndQpWeightsSteerTheSolution) {
  // Config 1 has three identical thrusters per channel: a high cost on thruster 1 moves +x torque
  // to thrusters 2 and 3; a preferred thrust pulls qp's solution toward it.
  const AllocationProblem problem = allocation_problem(
      thrustspace::testing::LoadLayout("ghobadi2020-config1.json"), geom::Space::kTorque);
  AllocatorOptions costly;
  costly.lp_cost = Eigen::VectorXd::Ones(18);
  costly.lp_cost[0] = 10.0;
  const Allocation lp = make_allocator("lp", problem, costly)->allocate(Eigen::Vector3d(0.1, 0, 0));
  EXPECT_EQ(lp.status, AllocationStatus::kExact);
  EXPECT_NEAR(lp.thrust_N[0], 0.0, 1e-12);
  AllocatorOptions preferred;
  preferred.qp_thrust_weight = 1e-3;
  preferred.qp_preferred_thrust = Eigen::VectorXd::Zero(18);
  preferred.qp_preferred_thrust[0] = 0.7;
  const Allocation qp =
      make_allocator("qp", problem, preferred)->allocate(Eigen::Vector3d(0.1, 0, 0));
  EXPECT_GT(qp.thrust_N[0], qp.thrust_N[1]);
  AllocatorOptions wrong;
  wrong.qp_axis_weights = Eigen::VectorXd::Ones(2);
  EXPECT_THROW(make_allocator("qp", problem, wrong), geom::InputError);
}

TEST(Allocators, UnknownNameAndSpaces) {
  const geom::Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
  EXPECT_THAT(
      [&] { make_allocator("magic", problem); },
      ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("make_allocator(name)")));
  EXPECT_THROW(allocation_problem(layout, geom::Space::kForce), geom::InputError);
}

TEST(Allocators, NotPositivelySpanningIsInfeasibleForDirect) {
  const geom::Layout config2 = thrustspace::testing::LoadLayout("ghobadi2020-config2.json");
  const AllocationProblem problem = allocation_problem(
      config2, geom::Space::kTorque, {config2.index_of("1"), config2.index_of("8")});
  const Allocation a = make_allocator("direct", problem)->allocate(Eigen::Vector3d(0.01, 0, 0));
  EXPECT_EQ(a.status, AllocationStatus::kInfeasible);
  EXPECT_THAT(a.why, ::testing::HasSubstr("origin"));
}

}  // namespace
}  // namespace thrustspace::alloc
