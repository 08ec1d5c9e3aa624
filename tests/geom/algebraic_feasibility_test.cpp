#include "geom/algebraic_feasibility.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "geom/layout_json.h"
#include "tests/geom/layout_builders.h"
#include "tests/test_support.h"

namespace thrustspace::geom {
namespace {

using testing::GeometricThruster;
using testing::MatrixLayout;

Eigen::VectorXd Ones(int n) { return Eigen::VectorXd::Ones(n); }

// Checks the certificate itself: B N = 0 (to rounding of the double copy) and N > 0.
void ExpectCertificate(const Layout& layout, Space space, const AlgebraicFeasibility& f) {
  ASSERT_TRUE(f.positive_null_vector.has_value());
  const Eigen::VectorXd& n = *f.positive_null_vector;
  EXPECT_DOUBLE_EQ(n.cwiseAbs().maxCoeff(), 1.0);
  const Eigen::MatrixXd b = effectiveness_matrix(layout, space);
  EXPECT_LT((b * n).norm(), 1e-14 * (1.0 + b.norm()));
  for (int j = 0; j < n.size(); ++j) {
    if (!layout.thrusters[j].is_two_sided()) {
      EXPECT_GT(n[j], 0.0) << j;
    }
  }
}

// Paper 1, Table 5: all three configurations have full rank 3 and a positive null space whose
// vector has all components equal (0.5 and 1.5 there; normalised to 1 here).
TEST(AlgebraicFeasibility, PaperTable5ConfigurationsAreFullRankWithEqualNullVector) {
  for (const char* file :
       {"ghobadi2020-config1.json", "ghobadi2020-config2.json", "ghobadi2020-config3.json"}) {
    SCOPED_TRACE(file);
    const Layout layout = load_layout(thrustspace::testing::LayoutPath(file));
    const AlgebraicFeasibility f = algebraic_feasibility(layout, Space::kTorque);
    EXPECT_EQ(f.rank, 3);
    EXPECT_TRUE(f.full_rank);
    ASSERT_TRUE(f.positive_null_vector.has_value());
    EXPECT_EQ(*f.positive_null_vector, Ones(layout.size()));
    EXPECT_TRUE(f.is_positively_spanning);
  }
}

TEST(AlgebraicFeasibility, SpheresHasRank3TorqueAndRank6Wrench) {
  const Layout layout = load_layout(thrustspace::testing::LayoutPath("spheres.json"));
  const AlgebraicFeasibility torque = algebraic_feasibility(layout, Space::kTorque);
  const AlgebraicFeasibility force = algebraic_feasibility(layout, Space::kForce);
  const AlgebraicFeasibility wrench = algebraic_feasibility(layout, Space::kWrench);
  EXPECT_EQ(torque.rank, 3);
  EXPECT_EQ(force.rank, 3);
  EXPECT_EQ(wrench.rank, 6);
  EXPECT_EQ(wrench.dimension, 6);
  // Twelve thrusters are the minimum for full 6-DOF actuation (paper 2, section 1).
  EXPECT_TRUE(wrench.is_positively_spanning);
  EXPECT_EQ(*wrench.positive_null_vector, Ones(12));
}

TEST(AlgebraicFeasibility, TetrahedronIsTheMinimalPositivelySpanningSet) {
  const Layout layout = MatrixLayout({{1, 1, 1}, {-1, -1, 1}, {-1, 1, -1}, {1, -1, -1}});
  const AlgebraicFeasibility f = algebraic_feasibility(layout, Space::kTorque);
  EXPECT_TRUE(f.is_positively_spanning);
  EXPECT_EQ(*f.positive_null_vector, Ones(4));
}

TEST(AlgebraicFeasibility, UnequalWeightsAreFoundAndNormalised) {
  // 2 a + b + c + d = 0 with a = (1,0,0): the null vector is (1, 1/2, 1/2, 1/2) up to scale.
  const Layout layout = MatrixLayout({{1, 0, 0}, {-2, 1, 0}, {0, -1, 1}, {0, 0, -1}});
  const AlgebraicFeasibility f = algebraic_feasibility(layout, Space::kTorque);
  EXPECT_TRUE(f.is_positively_spanning);
  ExpectCertificate(layout, Space::kTorque, f);
}

TEST(AlgebraicFeasibility, HalfSpaceLayoutHasFullRankButNoPositiveNullVector) {
  // Every column has z >= 0: no torque with negative z is reachable.
  const Layout layout = MatrixLayout({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, -1, 0}});
  const AlgebraicFeasibility f = algebraic_feasibility(layout, Space::kTorque);
  EXPECT_TRUE(f.full_rank);
  EXPECT_FALSE(f.positive_null_vector.has_value());
  EXPECT_FALSE(f.is_positively_spanning);
}

TEST(AlgebraicFeasibility, CoplanarColumnsAreRankTwo) {
  const Layout layout = MatrixLayout({{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {1, 1, 0}});
  const AlgebraicFeasibility f = algebraic_feasibility(layout, Space::kTorque);
  EXPECT_EQ(f.rank, 2);
  EXPECT_FALSE(f.full_rank);
  EXPECT_FALSE(f.is_positively_spanning);
}

TEST(AlgebraicFeasibility, ParallelAntiparallelPairIsRankOne) {
  const Layout layout = MatrixLayout({{0.3, 0, 0}, {-0.3, 0, 0}, {0.6, 0, 0}});
  EXPECT_EQ(algebraic_feasibility(layout, Space::kTorque).rank, 1);
}

TEST(AlgebraicFeasibility, ZeroLeverAndDuplicateThrustersDoNotBreakTheTest) {
  // A thruster through the centre of mass has a zero torque column; a duplicate adds nothing new.
  Layout layout = MatrixLayout({{1, 1, 1}, {-1, -1, 1}, {-1, 1, -1}, {1, -1, -1}, {1, 1, 1}});
  layout.thrusters.push_back(GeometricThruster("zero-lever", {0.5, 0, 0}, {1, 0, 0}));
  const AlgebraicFeasibility f = algebraic_feasibility(layout, Space::kTorque);
  EXPECT_EQ(f.rank, 3);
  EXPECT_TRUE(f.is_positively_spanning);
  ExpectCertificate(layout, Space::kTorque, f);
}

TEST(AlgebraicFeasibility, RankIsExactNotATolerance) {
  // The tetrahedron squashed to z = +-1e-300: singular values 1 and 1e-300, so any tolerance on
  // them calls it rank 2; exactly it is rank 3 and still positively spans (a + b + c + d = 0).
  const Layout squashed = MatrixLayout({{1, 0, 0}, {0, 1, 0}, {-1, -1, 1e-300}, {0, 0, -1e-300}});
  const AlgebraicFeasibility f = algebraic_feasibility(squashed, Space::kTorque);
  EXPECT_EQ(f.rank, 3);
  EXPECT_TRUE(f.is_positively_spanning);

  // Doubling is exact in binary, so these columns are exactly parallel: rank 1 ...
  EXPECT_EQ(
      algebraic_feasibility(MatrixLayout({{0.1, 0.2, 0.3}, {0.2, 0.4, 0.6}}), Space::kTorque).rank,
      1);
  // ... while 3 * 0.1 is not 0.3 in binary: the given doubles are not parallel, rank 2.
  EXPECT_EQ(algebraic_feasibility(MatrixLayout({{0.1, 0.2, 0.3}, {0.1 * 3, 0.2 * 3, 0.3 * 3}}),
                                  Space::kTorque)
                .rank,
            2);
}

TEST(AlgebraicFeasibility, TwoSidedActuatorsNeedOnlyFullRank) {
  const Layout layout = MatrixLayout({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, -1.0, 1.0);
  const AlgebraicFeasibility f = algebraic_feasibility(layout, Space::kTorque);
  EXPECT_TRUE(f.is_positively_spanning);
  EXPECT_FALSE(f.positive_null_vector.has_value());
}

TEST(AlgebraicFeasibility, MixedTwoSidedAndOneSided) {
  // Two-sided x and y actuators with a one-sided +z thruster cannot make -z ...
  Layout layout = MatrixLayout({{1, 0, 0}, {0, 1, 0}}, -1.0, 1.0);
  Layout plus_z = MatrixLayout({{0, 0, 1}});
  layout.thrusters.push_back(plus_z.thrusters[0]);
  layout.thrusters.back().id = "3";
  EXPECT_TRUE(algebraic_feasibility(layout, Space::kTorque).full_rank);
  EXPECT_FALSE(algebraic_feasibility(layout, Space::kTorque).is_positively_spanning);
  // ... a tilted one-sided -z thruster completes it; its x, y are cancelled by the two-sided ones.
  Layout minus_z = MatrixLayout({{0.5, -0.25, -1}});
  layout.thrusters.push_back(minus_z.thrusters[0]);
  layout.thrusters.back().id = "4";
  const AlgebraicFeasibility f = algebraic_feasibility(layout, Space::kTorque);
  EXPECT_TRUE(f.is_positively_spanning);
  ExpectCertificate(layout, Space::kTorque, f);
  EXPECT_EQ((*f.positive_null_vector)[2], 1.0);
  EXPECT_EQ((*f.positive_null_vector)[3], 1.0);
  EXPECT_EQ((*f.positive_null_vector)[0], -0.5);
}

TEST(AlgebraicFeasibility, LargeLayoutsSkipTheLpButStillDecideExactly) {
  // 126 thrusters (21 on each of +-x, +-y, +-z): beyond the exact LP's limit the decision comes
  // from the exact hyperplane test.
  std::vector<Eigen::Vector3d> columns;
  for (int k = 0; k < 21; ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      columns.push_back(Eigen::Vector3d::Unit(axis));
      columns.push_back(-Eigen::Vector3d::Unit(axis));
    }
  }
  Layout layout = MatrixLayout({});
  for (const Eigen::Vector3d& c : columns) {
    Thruster t;
    t.id = std::to_string(layout.thrusters.size() + 1);
    t.torque_arm_m = c;
    t.max_thrust_N = 1;
    layout.thrusters.push_back(t);
  }
  ASSERT_GT(layout.size(), kMaxExactLpThrusters);
  const AlgebraicFeasibility f = algebraic_feasibility(layout, Space::kTorque);
  EXPECT_TRUE(f.null_vector_skipped);
  EXPECT_FALSE(f.positive_null_vector.has_value());
  EXPECT_TRUE(f.is_positively_spanning);
  layout.thrusters.erase(std::remove_if(layout.thrusters.begin(), layout.thrusters.end(),
                                        [](const Thruster& t) { return (*t.torque_arm_m)[2] < 0; }),
                         layout.thrusters.end());
  while (layout.size() <= kMaxExactLpThrusters) layout.thrusters.push_back(layout.thrusters[0]);
  EXPECT_FALSE(algebraic_feasibility(layout, Space::kTorque).is_positively_spanning);
}

TEST(AlgebraicFeasibility, NoThrustersIsRankZeroAndNotSpanning) {
  const Layout empty;
  const AlgebraicFeasibility f = algebraic_feasibility(empty, Space::kTorque);
  EXPECT_EQ(f.rank, 0);
  EXPECT_FALSE(f.is_positively_spanning);
}

}  // namespace
}  // namespace thrustspace::geom
