#include "geom/audit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "tests/geom/layout_builders.h"
#include "tests/layout_support.h"
#include "tests/test_support.h"

namespace thrustspace::geom {
namespace {

using testing::GeometricThruster;
using testing::MatrixLayout;

uint64_t Mask(const Layout& layout, std::initializer_list<const char*> ids) {
  uint64_t mask = 0;
  for (const char* id : ids) mask |= uint64_t{1} << layout.index_of(id);
  return mask;
}

// Runs the fast audit with records and checks every record (or every `stride`-th) against the
// exact per-subset path.
void ExpectFastMatchesExact(const Layout& layout, AuditOptions options, uint64_t stride = 1) {
  std::vector<SubsetRecord> records;
  options.on_records = [&](const std::vector<SubsetRecord>& batch) {
    records.insert(records.end(), batch.begin(), batch.end());
  };
  const AuditSummary summary = audit(layout, options);
  ASSERT_EQ(records.size(), summary.subsets_checked);
  const SubsetRecord nominal = exact_subset_record(layout, options, 0);
  for (std::size_t k = 0; k < records.size(); k += stride) {
    const SubsetRecord exact = exact_subset_record(layout, options, records[k].failed);
    EXPECT_EQ(compare_records(records[k], exact, nominal.ams_volume, nominal.inscribed_radius), "")
        << "subset mask " << records[k].failed;
  }
}

TEST(Audit, PaperTable9Configurations2And3) {
  const AuditSummary c2 = audit(thrustspace::testing::LoadLayout("ghobadi2020-config2.json"), {});
  EXPECT_EQ(c2.active_states_by_failures, (std::vector<uint64_t>{1, 8, 16, 8, 2, 0, 0, 0, 0}));
  EXPECT_EQ(c2.subsets_checked, 256u);
  EXPECT_EQ(c2.redundancy_level, 1);
  const AuditSummary c3 = audit(thrustspace::testing::LoadLayout("ghobadi2020-config3.json"), {});
  EXPECT_EQ(c3.active_states_by_failures, (std::vector<uint64_t>{1, 8, 28, 40, 20, 0, 0, 0, 0}));
  EXPECT_EQ(c3.redundancy_level, 2);
}

TEST(Audit, Config1HasSevenToTheSixActiveStates) {
  const AuditSummary c1 = audit(thrustspace::testing::LoadLayout("ghobadi2020-config1.json"), {});
  EXPECT_EQ(c1.subsets_checked, 262144u);
  EXPECT_EQ(c1.active_states_by_failures,
            (std::vector<uint64_t>{1, 18, 153, 810, 2970, 7938, 15849, 23814, 26730, 21870, 12393,
                                   4374, 729, 0, 0, 0, 0, 0, 0}));
  uint64_t total = 0;
  for (uint64_t a : c1.active_states_by_failures) total += a;
  EXPECT_EQ(total, 117649u);  // 7^6: every channel keeps one of its three thrusters
  EXPECT_EQ(c1.redundancy_level, 2);
}

TEST(Audit, Config2DiesWithoutThrusters1And8AndConfig3SurvivesEveryDoubleFailure) {
  const Layout config2 = thrustspace::testing::LoadLayout("ghobadi2020-config2.json");
  AuditOptions options;
  std::vector<SubsetRecord> records;
  options.on_records = [&](const std::vector<SubsetRecord>& batch) {
    records.insert(records.end(), batch.begin(), batch.end());
  };
  audit(config2, options);
  const uint64_t one_eight = Mask(config2, {"1", "8"});
  const auto it = std::find_if(records.begin(), records.end(),
                               [&](const SubsetRecord& r) { return r.failed == one_eight; });
  ASSERT_NE(it, records.end());
  EXPECT_FALSE(it->active);

  AuditOptions doubles;
  doubles.max_failures = 2;
  const AuditSummary c3 =
      audit(thrustspace::testing::LoadLayout("ghobadi2020-config3.json"), doubles);
  EXPECT_EQ(c3.subsets_checked, 1u + 8u + 28u);
  EXPECT_EQ(c3.active_states_by_failures, (std::vector<uint64_t>{1, 8, 28}));
}

TEST(Audit, FastPathMatchesTheExactPathOnEverySubsetOfConfigs2And3) {
  AuditOptions options;
  options.sphere_radius = 0.1;
  ExpectFastMatchesExact(thrustspace::testing::LoadLayout("ghobadi2020-config2.json"), options);
  ExpectFastMatchesExact(thrustspace::testing::LoadLayout("ghobadi2020-config3.json"), options);
}

TEST(Audit, FastPathMatchesTheExactPathOnASampleOfConfig1) {
  AuditOptions options;
  options.sphere_radius = 0.1;
  ExpectFastMatchesExact(thrustspace::testing::LoadLayout("ghobadi2020-config1.json"), options,
                         4099);
}

TEST(Audit, RecordsComeInDeterministicOrderWhateverTheThreads) {
  const Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  std::vector<uint64_t> one, four;
  AuditOptions a;
  a.threads = 1;
  a.on_records = [&](const std::vector<SubsetRecord>& batch) {
    for (const SubsetRecord& r : batch) one.push_back(r.failed);
  };
  audit(layout, a);
  AuditOptions b;
  b.threads = 4;
  b.on_records = [&](const std::vector<SubsetRecord>& batch) {
    for (const SubsetRecord& r : batch) four.push_back(r.failed);
  };
  audit(layout, b);
  EXPECT_EQ(one, four);
  EXPECT_EQ(one, audit_subsets(8, std::nullopt));
}

TEST(Audit, SmallestVolumeByFailuresStartsAtTheNominalAms) {
  const Layout config3 = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  const AuditSummary s = audit(config3, {});
  const SubsetRecord nominal = exact_subset_record(config3, {}, 0);
  EXPECT_NEAR(s.smallest_volume_by_failures[0], nominal.ams_volume, 1e-12 * nominal.ams_volume);
  for (std::size_t k = 1; k < s.smallest_volume_by_failures.size(); ++k) {
    EXPECT_LE(s.smallest_volume_by_failures[k], s.smallest_volume_by_failures[k - 1]);
  }
  EXPECT_EQ(s.smallest_volume_by_failures.back(), 0.0);  // nothing left
}

TEST(Audit, WorstRadiusAndCoverage) {
  AuditOptions options;
  options.sphere_radius = 0.1;
  const AuditSummary c3 =
      audit(thrustspace::testing::LoadLayout("ghobadi2020-config3.json"), options);
  ASSERT_TRUE(c3.covered_states_by_failures.has_value());
  // Every double failure leaves config 3 covering the 0.1 N·m sphere (2.8 N thrusters).
  EXPECT_EQ((*c3.covered_states_by_failures)[2], 28u);
  ASSERT_GE(c3.worst_inscribed_radius_by_failures.size(), 3u);
  EXPECT_GT(c3.worst_inscribed_radius_by_failures[2].inscribed_radius, 0.1);
  EXPECT_EQ(c3.worst_inscribed_radius_by_failures[5].inscribed_radius, 0.0);
}

TEST(Audit, RequiredThrustIsTheExactWorstCaseRadiusAtUnitThrust) {
  // Config 1: after any two failures the worst channel keeps one thruster of 0.3 m: at unit thrust
  // the worst inscribed radius is 0.3 * 1 N, so 0.1 N·m needs 1/3 N.
  AuditOptions options;
  options.sphere_radius = 0.1;
  const AuditSummary c1 =
      audit(thrustspace::testing::LoadLayout("ghobadi2020-config1.json"), options);
  EXPECT_EQ(c1.tolerate, 2);
  ASSERT_TRUE(c1.required_thrust_N.has_value());
  EXPECT_NEAR(*c1.required_thrust_N, 0.1 / 0.3, 1e-12);
  // Config 2 cannot tolerate two failures at any thrust.
  EXPECT_FALSE(audit(thrustspace::testing::LoadLayout("ghobadi2020-config2.json"), options)
                   .required_thrust_N.has_value());
  // Tolerating one failure it can.
  AuditOptions one = options;
  one.tolerate = 1;
  EXPECT_TRUE(audit(thrustspace::testing::LoadLayout("ghobadi2020-config2.json"), one)
                  .required_thrust_N.has_value());
}

TEST(Audit, RequiredThrustMatchesExhaustiveScaling) {
  // The sized thrust just covers the sphere for the worst subset: scale config 3 to it and the
  // audit's coverage count over <= 2 failures is complete, while 1% less thrust is not.
  Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  AuditOptions options;
  options.sphere_radius = 0.1;
  const double thrust = *audit(layout, options).required_thrust_N;
  AuditOptions doubles = options;
  doubles.max_failures = 2;
  for (Thruster& t : layout.thrusters) t.max_thrust_N = thrust * (1 + 1e-9);
  EXPECT_EQ((*audit(layout, doubles).covered_states_by_failures)[2], 28u);
  for (Thruster& t : layout.thrusters) t.max_thrust_N = thrust * 0.99;
  EXPECT_LT((*audit(layout, doubles).covered_states_by_failures)[2], 28u);
}

class AuditRandom : public ::testing::TestWithParam<int> {};

TEST_P(AuditRandom, FastMatchesExactOnRandomAndDegenerateLayouts) {
  std::mt19937 rng(900 + GetParam());
  std::uniform_int_distribution<int> kind(0, 4);
  const Layout layout = testing::RandomLatticeLayout(rng, 3, 8, [&](Thruster& t, std::mt19937& r) {
    const int k = kind(r);
    t.max_thrust_N = k == 0 ? 0.5 : 1.0;
    t.min_thrust_N = k == 1 ? -1.0 : 0.0;
  });
  AuditOptions options;
  options.sphere_radius = 0.5;
  ExpectFastMatchesExact(layout, options);
}

INSTANTIATE_TEST_SUITE_P(Seeds, AuditRandom, ::testing::Range(0, 30));

TEST(Audit, WrenchSpaceSpheresFailsOnEverySingleFailure) {
  AuditOptions options;
  options.space = Space::kWrench;
  options.max_failures = 2;
  const Layout spheres = thrustspace::testing::LoadLayout("spheres.json");
  const AuditSummary s = audit(spheres, options);
  EXPECT_EQ(s.active_states_by_failures, (std::vector<uint64_t>{1, 0, 0}));
  EXPECT_EQ(s.redundancy_level, 0);
  ExpectFastMatchesExact(spheres, options, 7);
}

TEST(Audit, GuardRails) {
  Layout big;
  big.source = "big.json";
  for (int i = 0; i < 31; ++i) {
    big.thrusters.push_back(GeometricThruster(std::to_string(i), {1, 0, 0}, {0, 1, 0}));
  }
  EXPECT_THAT([&] { audit(big, {}); }, ::testing::ThrowsMessage<InputError>(
                                           ::testing::HasSubstr("AuditOptions::max_failures")));
  AuditOptions limited;
  limited.max_failures = 1;
  EXPECT_EQ(audit(big, limited).subsets_checked, 32u);
  Layout positive_min = MatrixLayout({{1, 0, 0}}, 0.1, 1.0);
  EXPECT_THROW(audit(positive_min, {}), InputError);
}

TEST(Audit, LimitedSubsetsAreBySizeThenLexicographic) {
  EXPECT_EQ(audit_subsets(3, 2), (std::vector<uint64_t>{0, 1, 2, 4, 3, 5, 6}));
  EXPECT_EQ(audit_subsets(64, 1).size(), 65u);
  EXPECT_EQ(audit_subsets(64, 2).size(), 1u + 64u + 2016u);
}

}  // namespace
}  // namespace thrustspace::geom
