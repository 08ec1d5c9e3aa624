#include "alloc/attainable.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "alloc/compare.h"
#include "geom/layout_json.h"
#include "tests/test_support.h"

namespace thrustspace::alloc {
namespace {

geom::Layout Load(const std::string& name) {
  return geom::load_layout(thrustspace::testing::LayoutPath(name));
}

struct Reaches {
  geom::AttainableSet ams;
  std::map<std::string, AllocatorReach> by_name;
};

Reaches All(const geom::Layout& layout, int samples) {
  Reaches out;
  geom::AttainableSetOptions options;
  options.vertices = false;
  out.ams = geom::attainable_set(layout, options);
  const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
  for (const char* name : {"pinv", "rpi", "direct", "lp", "qp"}) {
    out.by_name[name] = allocator_reach(name, problem, out.ams, samples);
  }
  return out;
}

TEST(AllocatorReach, PinvExactPolytopeAgreesWithSamplingWithinOnePercent) {
  for (const char* file :
       {"ghobadi2020-config1.json", "ghobadi2020-config2.json", "ghobadi2020-config3.json"}) {
    SCOPED_TRACE(file);
    const geom::Layout layout = Load(file);
    geom::AttainableSetOptions options;
    options.vertices = false;
    const geom::AttainableSet ams = geom::attainable_set(layout, options);
    const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
    const AllocatorReach exact = allocator_reach("pinv", problem, ams);
    EXPECT_EQ(exact.method, "exact polytope");
    const AllocatorReach sampled =
        sampled_reach(*make_allocator("pinv", problem), problem, ams, 2000);
    EXPECT_NEAR(sampled.volume, exact.volume, 0.01 * exact.volume);
    EXPECT_NEAR(sampled.inscribed_radius, exact.inscribed_radius, 0.02 * exact.inscribed_radius);
  }
}

TEST(AllocatorReach, PinvIsTheSmallestAndStrictlyInsideForCoupledLayouts) {
  // Configurations 2 and 3 couple the axes: pinv reaches only part of the AMS. Configuration 1
  // has one channel per direction, where B+ M plus the all-ones null vector is the minimum-fuel
  // solution itself: pinv reaches the whole cube (computed, ratio 1).
  const std::map<std::string, double> expected_ratio = {{"ghobadi2020-config1.json", 1.0},
                                                        {"ghobadi2020-config2.json", 2.0 / 3.0},
                                                        {"ghobadi2020-config3.json", 0.5291}};
  for (const auto& [file, ratio] : expected_ratio) {
    SCOPED_TRACE(file);
    const Reaches r = All(Load(file), 600);
    const AllocatorReach& pinv = r.by_name.at("pinv");
    EXPECT_NEAR(pinv.volume_ratio, ratio, 1e-4);
    for (const auto& [name, reach] : r.by_name) {
      EXPECT_LE(pinv.volume, reach.volume + reach.volume_error + 1e-9 * r.ams.volume) << name;
    }
    if (ratio < 1.0) {
      EXPECT_LT(pinv.volume, 0.9 * r.ams.volume);
    }
  }
}

TEST(AllocatorReach, DirectAndLpReachTheWholeAms) {
  // Shown, not assumed: along every sampled direction they reach the AMS boundary itself.
  for (const char* file : {"ghobadi2020-config2.json", "ghobadi2020-config3.json"}) {
    SCOPED_TRACE(file);
    const Reaches r = All(Load(file), 600);
    const AllocationProblem problem = allocation_problem(Load(file), geom::Space::kTorque);
    std::mt19937 rng(4);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (const char* name : {"direct", "lp"}) {
      const AllocatorReach& reach = r.by_name.at(name);
      EXPECT_NEAR(reach.volume_ratio, 1.0, 0.01) << name;
      // The sampled inscribed radius is an upper bound of the true one: at most 1% above.
      EXPECT_GE(reach.inscribed_radius, r.ams.inscribed_radius * (1 - 1e-9)) << name;
      EXPECT_LE(reach.inscribed_radius, r.ams.inscribed_radius * 1.01) << name;
      const std::unique_ptr<Allocator> allocator = make_allocator(name, problem);
      for (int k = 0; k < 200; ++k) {
        Eigen::Vector3d d(normal(rng), normal(rng), normal(rng));
        d.normalize();
        double boundary = HUGE_VAL;
        for (const geom::AttainableFacet& f : r.ams.facets) {
          if (f.normal.dot(d) > 0) boundary = std::min(boundary, f.offset / f.normal.dot(d));
        }
        EXPECT_EQ(allocator->allocate((1 - 1e-9) * boundary * d).status, AllocationStatus::kExact)
            << name << " " << d.transpose();
      }
    }
  }
}

TEST(AllocatorReach, NotPositivelySpanningReachesNothing) {
  const geom::Layout config2 = Load("ghobadi2020-config2.json");
  geom::AttainableSetOptions options;
  options.failed = {config2.index_of("1"), config2.index_of("8")};
  const geom::AttainableSet ams = geom::attainable_set(config2, options);
  const AllocationProblem problem =
      allocation_problem(config2, geom::Space::kTorque, options.failed);
  EXPECT_EQ(allocator_reach("lp", problem, ams, 50).volume, 0.0);
}

// The comparison (alloc/compare.h): one row per allocator, in allocator_names() order, against
// the exact set; each row is what allocator_reach gives alone; a row that cannot apply says why in
// the library's words, naming no option.
TEST(CompareAllocators, OneRowPerAllocatorAgainstTheExactSet) {
  const geom::Layout layout = Load("ghobadi2020-config3.json");
  const AllocatorComparison c = compare_allocators(layout, geom::Space::kTorque, {}, 100);
  EXPECT_EQ(c.ams.volume, geom::attainable_set(layout, {}).volume);
  ASSERT_EQ(c.rows.size(), allocator_names().size());
  const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    EXPECT_EQ(c.rows[k].name, allocator_names()[k]);
    if (c.rows[k].name == "enum" || !c.rows[k].reach) continue;
    EXPECT_EQ(c.rows[k].reach->volume, allocator_reach(c.rows[k].name, problem, c.ams, 100).volume)
        << c.rows[k].name;
  }
  // 24 independent thrusters: more enumeration commands than a comparison searches.
  std::vector<Eigen::Vector3d> columns;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  geom::Layout many;
  many.source = "many";
  for (int i = 0; i < 24; ++i) {
    geom::Thruster t;
    t.id = std::to_string(i + 1);
    t.torque_arm_m = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    t.max_thrust_N = 1;
    many.thrusters.push_back(t);
  }
  const AllocatorComparison big = compare_allocators(many, geom::Space::kTorque, {}, 8);
  for (const AllocatorComparisonRow& row : big.rows) {
    if (row.name != "enum") continue;
    EXPECT_FALSE(row.reach);
    EXPECT_THAT(row.skipped, ::testing::StartsWith("expected "));
    EXPECT_THAT(row.skipped, ::testing::Not(::testing::HasSubstr("make_allocator")));
  }
}

}  // namespace
}  // namespace thrustspace::alloc
