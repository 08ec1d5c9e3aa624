#include "alloc/sim/failure_sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "alloc/sim/simulation.h"
#include "geom/audit.h"
#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "tests/test_support.h"

namespace thrustspace::alloc::sim {
namespace {

using ::testing::HasSubstr;

geom::Layout SweepConfig(int k) {
  return geom::load_layout(
      thrustspace::testing::LayoutPath("ghobadi2020-config" + std::to_string(k) + ".json"));
}

// Issue 22: configuration 3 covers the 0.1 N·m sphere after any two failures, yet two pairs
// diverge in the closed loop. The sweep finds exactly those, and each of its runs is the single run
// of `simulate --fail` and the exact static record of the same subset.
TEST(FailureSweep, Config3PairsOneFiveAndFiveEightDivergeThoughStaticallyCovered) {
  const geom::Layout layout = SweepConfig(3);
  FailureSweepOptions options;
  options.max_failures = 2;
  options.sphere_radius = 0.1;
  const FailureSweep sweep = fly_every_failure(layout, Scenario{}, options);
  ASSERT_EQ(sweep.runs.size(), 37u);  // 1 + 8 + 28
  EXPECT_EQ(sweep.passed, 35);
  EXPECT_EQ(sweep.disagreements, 2);
  std::vector<std::vector<int>> disagree;
  for (const FailureRun& run : sweep.runs) {
    EXPECT_TRUE(run.static_pass()) << ::testing::PrintToString(run.failed);
    if (!run.agrees()) disagree.push_back(run.failed);
  }
  EXPECT_EQ(disagree, (std::vector<std::vector<int>>{{0, 4}, {4, 7}}));  // ids {1,5}, {5,8}
  ASSERT_EQ(sweep.by_failures.size(), 3u);
  EXPECT_EQ(sweep.by_failures[2].runs, 28);
  EXPECT_EQ(sweep.by_failures[2].passed, 26);
  EXPECT_EQ(sweep.by_failures[2].disagreements, 2);
  // Runs are in subset order: by size, then ids.
  EXPECT_TRUE(sweep.runs[0].failed.empty());
  EXPECT_EQ(sweep.runs[1].failed, std::vector<int>{0});
  EXPECT_EQ(sweep.runs[9].failed, (std::vector<int>{0, 1}));
  // Cross-checks: the single run and the exact static record, for a few subsets.
  geom::AuditOptions audit;
  audit.sphere_radius = 0.1;
  for (std::size_t k : {std::size_t{0}, std::size_t{5}, std::size_t{13}, std::size_t{33}}) {
    const FailureRun& run = sweep.runs[k];
    Scenario alone;
    for (int i : run.failed) alone.failed_ids.push_back(layout.thrusters[i].id);
    const SimulationResult r = simulate(layout, alone);
    EXPECT_EQ(run.passed, r.passed);
    EXPECT_EQ(run.propellant_kg, r.propellant_kg);
    EXPECT_EQ(run.final_error_deg, r.final_error_deg);
    uint64_t mask = 0;
    for (int i : run.failed) mask |= uint64_t{1} << i;
    const geom::SubsetRecord record = geom::exact_subset_record(layout, audit, mask);
    EXPECT_EQ(run.static_covered, record.covered);
    EXPECT_EQ(run.static_radius_Nm, record.inscribed_radius);
  }
}

TEST(FailureSweep, SameRunsOnOneThreadAndOnThree) {
  FailureSweepOptions options;
  options.max_failures = 1;
  options.threads = 1;
  std::size_t calls = 0;
  options.progress = [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_LE(done, total);
  };
  const FailureSweep one = fly_every_failure(SweepConfig(2), Scenario{}, options);
  options.threads = 3;
  const FailureSweep three = fly_every_failure(SweepConfig(2), Scenario{}, options);
  EXPECT_EQ(calls, 2 * one.runs.size());
  ASSERT_EQ(one.runs.size(), three.runs.size());
  for (std::size_t k = 0; k < one.runs.size(); ++k) {
    EXPECT_EQ(one.runs[k].failed, three.runs[k].failed);
    EXPECT_EQ(one.runs[k].propellant_kg, three.runs[k].propellant_kg);
    EXPECT_EQ(one.runs[k].reason, three.runs[k].reason);
  }
}

TEST(FailureSweep, BadBoundsAndMissingInputsAreNamed) {
  FailureSweepOptions options;
  options.max_failures = 9;
  EXPECT_THAT([&] { fly_every_failure(SweepConfig(3), Scenario{}, options, "--fail-all"); },
              ::testing::ThrowsMessage<geom::InputError>(
                  HasSubstr("--fail-all: expected a number of failures in [0, 8]")));
  geom::Layout no_inertia = SweepConfig(3);
  no_inertia.spacecraft.inertia_kgm2.reset();
  options.max_failures = 1;
  EXPECT_THROW(fly_every_failure(no_inertia, Scenario{}, options), geom::InputError);
}

}  // namespace
}  // namespace thrustspace::alloc::sim
