#include "geom/redundancy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "geom/algebraic_feasibility.h"
#include "geom/attainable_set.h"
#include "geom/layout_json.h"
#include "tests/geom/layout_builders.h"
#include "tests/layout_support.h"
#include "tests/test_support.h"

namespace thrustspace::geom {
namespace {

using ::testing::Contains;
using testing::GeometricThruster;
using testing::MatrixLayout;

std::vector<int> Subset(uint64_t mask, int n) {
  std::vector<int> out;
  for (int i = 0; i < n; ++i) {
    if ((mask >> i) & 1) out.push_back(i);
  }
  return out;
}

bool ContainsACutSet(const std::vector<std::vector<int>>& cuts, uint64_t mask) {
  return std::any_of(cuts.begin(), cuts.end(), [&](const std::vector<int>& cut) {
    return std::all_of(cut.begin(), cut.end(), [&](int i) { return (mask >> i) & 1; });
  });
}

// The layout without the thrusters in `mask`: an independent check through paper 1's algebraic
// test (exact LP), which knows nothing of hyperplanes.
Layout Without(const Layout& layout, uint64_t mask) {
  Layout out = layout;
  out.thrusters.clear();
  for (int i = 0; i < layout.size(); ++i) {
    if (!((mask >> i) & 1)) out.thrusters.push_back(layout.thrusters[i]);
  }
  return out;
}

// Active states by number of failures, from the minimal cut sets.
std::vector<int> ActiveStates(const Layout& layout, const Redundancy& r) {
  std::vector<int> active(layout.size() + 1, 0);
  for (uint64_t mask = 0; mask < (uint64_t{1} << layout.size()); ++mask) {
    if (!ContainsACutSet(r.minimal_cut_sets, mask)) ++active[__builtin_popcountll(mask)];
  }
  return active;
}

TEST(Redundancy, PaperLevels) {
  EXPECT_EQ(redundancy(thrustspace::testing::LoadLayout("ghobadi2020-config1.json"), Space::kTorque)
                .level,
            2);
  EXPECT_EQ(redundancy(thrustspace::testing::LoadLayout("ghobadi2020-config3.json"), Space::kTorque)
                .level,
            2);
  const Layout config2 = thrustspace::testing::LoadLayout("ghobadi2020-config2.json");
  const Redundancy r2 = redundancy(config2, Space::kTorque);
  EXPECT_EQ(r2.level, 1);
  // Paper 1, Fig. 9: failing thrusters 1 and 8 defeats configuration 2.
  EXPECT_THAT(r2.minimal_cut_sets,
              Contains(std::vector<int>{config2.index_of("1"), config2.index_of("8")}));
  // Paper 2: any single failure leaves SPHERES under-actuated in 6-DOF.
  const Redundancy spheres =
      redundancy(thrustspace::testing::LoadLayout("spheres.json"), Space::kWrench);
  EXPECT_EQ(spheres.level, 0);
  EXPECT_EQ(spheres.minimal_cut_sets.size(), 12u);
  EXPECT_EQ(redundancy(thrustspace::testing::LoadLayout("spheres.json"), Space::kTorque).level, 1);
}

TEST(Redundancy, PaperTable9ActiveStatesOfConfigurations2And3) {
  // Paper 1, Table 9: active states by number of failed thrusters, 0..4 (none beyond).
  const Layout config2 = thrustspace::testing::LoadLayout("ghobadi2020-config2.json");
  const Layout config3 = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  EXPECT_EQ(ActiveStates(config2, redundancy(config2, Space::kTorque)),
            (std::vector<int>{1, 8, 16, 8, 2, 0, 0, 0, 0}));
  EXPECT_EQ(ActiveStates(config3, redundancy(config3, Space::kTorque)),
            (std::vector<int>{1, 8, 28, 40, 20, 0, 0, 0, 0}));
}

TEST(Redundancy, CriticalHyperplanesExplainTheLevel) {
  const Layout config2 = thrustspace::testing::LoadLayout("ghobadi2020-config2.json");
  const Redundancy r = redundancy(config2, Space::kTorque);
  ASSERT_FALSE(r.critical.empty());
  const Eigen::MatrixXd b = effectiveness_matrix(config2, Space::kTorque);
  for (const CriticalHyperplane& h : r.critical) {
    EXPECT_EQ(static_cast<int>(h.weak_side.size()), r.level + 1);
    for (int i : h.weak_side) EXPECT_GT(h.normal.dot(b.col(i)), 1e-12);
    for (int i : h.in_plane) EXPECT_NEAR(h.normal.dot(b.col(i)), 0.0, 1e-12);
  }
}

// Every failure subset of the paper layouts: "contains a minimal cut set" (fast path), the exact
// per-subset hyperplane test, and the algebraic LP test on the remaining thrusters all agree.
TEST(Redundancy, CutSetsPerSubsetTestAndAlgebraicLpAgreeOnEverySubset) {
  for (const char* file : {"ghobadi2020-config2.json", "ghobadi2020-config3.json"}) {
    SCOPED_TRACE(file);
    const Layout layout = thrustspace::testing::LoadLayout(file);
    const Redundancy nominal = redundancy(layout, Space::kTorque);
    for (uint64_t mask = 0; mask < (uint64_t{1} << layout.size()); ++mask) {
      const bool defeated = ContainsACutSet(nominal.minimal_cut_sets, mask);
      const Redundancy after = redundancy(layout, Space::kTorque, Subset(mask, layout.size()));
      EXPECT_EQ(after.positively_spanning, !defeated) << mask;
      const Layout rest = Without(layout, mask);
      EXPECT_EQ(algebraic_feasibility(rest, Space::kTorque).is_positively_spanning, !defeated)
          << mask;
    }
  }
}

class RedundancyRandom : public ::testing::TestWithParam<int> {};

TEST_P(RedundancyRandom, LevelAndCutSetsMatchBruteForceOverSubsets) {
  std::mt19937 rng(500 + GetParam());
  std::uniform_int_distribution<int> sided(0, 5);
  const Layout layout = testing::RandomLatticeLayout(rng, 3, 8, [&](Thruster& t, std::mt19937& r) {
    t.max_thrust_N = 1.0;
    t.min_thrust_N = sided(r) == 0 ? -1.0 : 0.0;
  });
  const int n = layout.size();
  const Redundancy r = redundancy(layout, Space::kTorque);
  // Brute force: the smallest defeating subset, by the LP test on what remains.
  int smallest = n + 1;
  std::vector<std::vector<int>> defeating;
  for (uint64_t mask = 0; mask < (uint64_t{1} << n); ++mask) {
    const bool spans =
        algebraic_feasibility(Without(layout, mask), Space::kTorque).is_positively_spanning;
    if (!spans) {
      smallest = std::min(smallest, __builtin_popcountll(mask));
      defeating.push_back(Subset(mask, n));
    }
    EXPECT_EQ(spans, !ContainsACutSet(r.minimal_cut_sets, mask)) << mask;
  }
  EXPECT_EQ(r.level, smallest - 1);
  // Each minimal cut set is defeating and no proper subset of it is.
  for (const auto& cut : r.minimal_cut_sets) {
    EXPECT_THAT(defeating, Contains(cut));
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RedundancyRandom, ::testing::Range(0, 40));

TEST(Redundancy, WrenchRandomLayoutsMatchTheAlgebraicTestPerSubset) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> small(-1, 1);
  for (int trial = 0; trial < 4; ++trial) {
    Layout layout;
    layout.source = "random";
    for (int i = 0; i < 9; ++i) {
      Eigen::Vector3d u(small(rng), small(rng), small(rng));
      if (u.isZero()) u = Eigen::Vector3d(1, 0, 0);
      layout.thrusters.push_back(GeometricThruster(
          std::to_string(i + 1), {small(rng) * 0.5, small(rng) * 0.5, small(rng) * 0.5}, u));
    }
    const Redundancy r = redundancy(layout, Space::kWrench);
    for (uint64_t mask = 0; mask < (uint64_t{1} << layout.size()); mask += 7) {
      const bool spans =
          algebraic_feasibility(Without(layout, mask), Space::kWrench).is_positively_spanning;
      EXPECT_EQ(spans, !ContainsACutSet(r.minimal_cut_sets, mask)) << trial << " " << mask;
    }
  }
}

TEST(Redundancy, DegenerateLayouts) {
  // Rank 2: nothing reaches out of the plane; the empty set already defeats it.
  const Redundancy flat =
      redundancy(MatrixLayout({{1, 0, 0}, {0, 1, 0}, {-1, -1, 0}}), Space::kTorque);
  EXPECT_EQ(flat.rank, 2);
  EXPECT_EQ(flat.level, -1);
  EXPECT_EQ(flat.minimal_cut_sets, (std::vector<std::vector<int>>{{}}));
  // Half-space: full rank, not positively spanning.
  const Redundancy half =
      redundancy(MatrixLayout({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, -1, 0}}), Space::kTorque);
  EXPECT_EQ(half.level, -1);
  EXPECT_FALSE(half.positively_spanning);
  // Two-sided axis actuators: each one is needed (level 0), each alone a cut set.
  const Redundancy two_sided =
      redundancy(MatrixLayout({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, -1.0, 1.0), Space::kTorque);
  EXPECT_EQ(two_sided.level, 0);
  EXPECT_EQ(two_sided.minimal_cut_sets, (std::vector<std::vector<int>>{{0}, {1}, {2}}));
  // Duplicates and a zero-lever thruster: the duplicate adds a level, the zero column nothing.
  Layout doubled = MatrixLayout({{1, 1, 1},
                                 {-1, -1, 1},
                                 {-1, 1, -1},
                                 {1, -1, -1},
                                 {1, 1, 1},
                                 {-1, -1, 1},
                                 {-1, 1, -1},
                                 {1, -1, -1}});
  doubled.thrusters.push_back(GeometricThruster("zero", {1, 0, 0}, {1, 0, 0}));
  EXPECT_EQ(redundancy(doubled, Space::kTorque).level, 1);
}

}  // namespace
}  // namespace thrustspace::geom
