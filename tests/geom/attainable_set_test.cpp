#include "geom/attainable_set.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "geom/polytope_check.h"
#include "tests/geom/layout_builders.h"
#include "tests/layout_support.h"
#include "tests/test_support.h"

namespace thrustspace::geom {
namespace {

using testing::GeometricThruster;
using testing::MatrixLayout;

constexpr double kRelative = 1e-12;  // [-] conversion of exact values to double

void ExpectChecksPass(const Layout& layout, const AttainableSetOptions& options = {}) {
  const PolytopeCheck check = check_attainable_set(layout, options);
  EXPECT_TRUE(check.ok()) << check.message;
  EXPECT_TRUE(check.closed_form_matches);
}

TEST(AttainableSet, Config1IsACubeOfHalfWidth063) {
  // Three thrusters of 0.7 N at 0.3 m per direction: each axis spans [-0.63, 0.63] N·m.
  const AttainableSet set =
      attainable_set(thrustspace::testing::LoadLayout("ghobadi2020-config1.json"));
  EXPECT_EQ(set.dimension, 3);
  EXPECT_EQ(set.generators, 3);
  EXPECT_EQ(set.facets.size(), 6u);
  EXPECT_EQ(set.vertices.cols(), 8);
  const double half = 3 * 0.7 * 0.3;
  EXPECT_NEAR(set.volume, std::pow(2 * half, 3), kRelative);
  EXPECT_NEAR(set.inscribed_radius, half, kRelative);
  EXPECT_TRUE(set.origin_interior);
  for (const AttainableFacet& f : set.facets) {
    EXPECT_EQ(f.at_max.size(), 3u);
    EXPECT_EQ(f.at_min.size(), 3u);
    EXPECT_EQ(f.free.size(), 12u);
  }
}

TEST(AttainableSet, PaperConfigurationsAgreeWithClosedFormMeshAndHull) {
  for (const char* file :
       {"ghobadi2020-config1.json", "ghobadi2020-config2.json", "ghobadi2020-config3.json"}) {
    SCOPED_TRACE(file);
    const Layout layout = thrustspace::testing::LoadLayout(file);
    const PolytopeCheck check = check_attainable_set(layout, {}, 18);
    EXPECT_TRUE(check.ok()) << check.message;
    EXPECT_TRUE(check.hull_matches.value_or(false));
    EXPECT_TRUE(check.mesh_volume_matches.value_or(false));
  }
}

TEST(AttainableSet, Config3CoversTheMissionSphereAndConfig2LosesItWithoutThrusters1And8) {
  AttainableSetOptions sphere;
  sphere.sphere_radius = 0.1;
  const AttainableSet config3 =
      attainable_set(thrustspace::testing::LoadLayout("ghobadi2020-config3.json"), sphere);
  EXPECT_TRUE(*config3.sphere_covered);
  EXPECT_EQ(config3.facets.size(), 56u);  // 28 planes of generator pairs, two sides each

  // Paper 1, Fig. 9: configuration 2 after failing thrusters 1 and 8 no longer contains the
  // origin in its interior.
  const Layout config2 = thrustspace::testing::LoadLayout("ghobadi2020-config2.json");
  AttainableSetOptions failed = sphere;
  failed.failed = {config2.index_of("1"), config2.index_of("8")};
  const AttainableSet broken = attainable_set(config2, failed);
  EXPECT_EQ(broken.dimension, 3);
  EXPECT_FALSE(broken.origin_interior);
  EXPECT_EQ(broken.inscribed_radius, 0.0);
  EXPECT_FALSE(*broken.sphere_covered);
  ExpectChecksPass(config2, failed);
}

TEST(AttainableSet, SphereOnTheBoundaryIsCoveredExactly) {
  // Opposite unit columns with 0.5 N: the cube [-0.5, 0.5]^3, inscribed radius exactly 0.5.
  const Layout layout =
      MatrixLayout({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}, 0.0, 0.5);
  AttainableSetOptions options;
  options.sphere_radius = 0.5;
  EXPECT_TRUE(*attainable_set(layout, options).sphere_covered);
  options.sphere_radius = std::nextafter(0.5, 1.0);
  EXPECT_FALSE(*attainable_set(layout, options).sphere_covered);
  EXPECT_EQ(attainable_set(layout).inscribed_radius, 0.5);
}

TEST(AttainableSet, FacetsReportThrustersAtMaxMinAndFree) {
  // Cube from +-x, +-y, +-z: on the +x facet thruster 1 is at max, 2 at min, the rest free.
  const Layout layout =
      MatrixLayout({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}});
  const AttainableSet set = attainable_set(layout);
  bool found = false;
  for (const AttainableFacet& f : set.facets) {
    if (f.normal.isApprox(Eigen::Vector3d(1, 0, 0))) {
      found = true;
      EXPECT_EQ(std::vector<int>(f.at_max.begin(), f.at_max.end()), std::vector<int>{0});
      EXPECT_EQ(std::vector<int>(f.at_min.begin(), f.at_min.end()), std::vector<int>{1});
      EXPECT_EQ(std::vector<int>(f.free.begin(), f.free.end()), (std::vector<int>{2, 3, 4, 5}));
      EXPECT_DOUBLE_EQ(f.offset, 1.0);
      EXPECT_EQ(f.vertices.size(), 4u);
      for (int v : f.vertices) EXPECT_DOUBLE_EQ(set.vertices(0, v), 1.0);
    }
  }
  EXPECT_TRUE(found);
}

// --- the degenerate catalogue: each against the closed form, CGAL's mesh and the hull ----------

TEST(AttainableSetDegenerate, ParallelColumnsMerge) {
  const Layout layout = MatrixLayout({{1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, -1, -1}});
  const AttainableSet set = attainable_set(layout);
  EXPECT_EQ(set.generators, 4);
  ExpectChecksPass(layout);
}

TEST(AttainableSetDegenerate, AntiparallelColumnsMerge) {
  const Layout layout =
      MatrixLayout({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -3, 0}, {0, 0, 1}, {0, 0, -1}});
  const AttainableSet set = attainable_set(layout);
  EXPECT_EQ(set.generators, 3);
  EXPECT_DOUBLE_EQ(set.volume, 2.0 * 4.0 * 2.0);
  ExpectChecksPass(layout);
}

TEST(AttainableSetDegenerate, ThreeOrMoreCoplanarColumnsMakeAZonogonFacet) {
  // Four columns in the xy-plane: the +-z facets are octagons (a 2-D zonotope of 4 generators),
  // not parallelograms; losing one of its vertices would under-report the volume.
  const Layout layout =
      MatrixLayout({{1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, -1, 0}, {0, 0, 1}, {0, 0, -1}});
  const AttainableSet set = attainable_set(layout);
  int octagons = 0;
  for (const AttainableFacet& f : set.facets) octagons += f.vertices.size() == 8 ? 1 : 0;
  EXPECT_EQ(octagons, 2);
  ExpectChecksPass(layout);
}

TEST(AttainableSetDegenerate, RankTwoIsAFlatPolygonWithArea) {
  // e_x, e_y and (1,1,0) at [0, 1] N: a hexagon of area |e_x^e_y| + |e_x^d| + |e_y^d| = 3.
  const Layout layout = MatrixLayout({{1, 0, 0}, {0, 1, 0}, {1, 1, 0}});
  const AttainableSet set = attainable_set(layout);
  EXPECT_EQ(set.dimension, 2);
  EXPECT_EQ(set.volume, 0.0);
  EXPECT_DOUBLE_EQ(set.measure, 3.0);
  EXPECT_EQ(set.vertices.cols(), 6);
  EXPECT_TRUE(set.facets.empty());
  EXPECT_FALSE(set.origin_interior);
  EXPECT_EQ(set.inscribed_radius, 0.0);
  ExpectChecksPass(layout);
}

TEST(AttainableSetDegenerate, RankOneIsASegmentWithLength) {
  const Layout layout = MatrixLayout({{1, 0, 0}, {-2, 0, 0}, {3, 0, 0}});
  const AttainableSet set = attainable_set(layout);
  EXPECT_EQ(set.dimension, 1);
  EXPECT_DOUBLE_EQ(set.measure, 6.0);
  EXPECT_EQ(set.vertices.cols(), 2);
  ExpectChecksPass(layout);
}

TEST(AttainableSetDegenerate, ZeroColumnsAndRankZero) {
  Layout layout = MatrixLayout({{1, 1, 1}, {-1, -1, 1}, {-1, 1, -1}, {1, -1, -1}});
  const double volume = attainable_set(layout).volume;
  layout.thrusters.push_back(GeometricThruster("zero-lever", {0.5, 0, 0}, {1, 0, 0}));
  EXPECT_EQ(attainable_set(layout).volume, volume);
  ExpectChecksPass(layout);

  const Layout nothing = MatrixLayout({{0, 0, 0}, {0, 0, 0}});
  const AttainableSet point = attainable_set(nothing);
  EXPECT_EQ(point.dimension, 0);
  EXPECT_EQ(point.vertices.cols(), 1);
  EXPECT_EQ(point.vertices.col(0), Eigen::Vector3d::Zero());
  ExpectChecksPass(nothing);
}

TEST(AttainableSetDegenerate, DuplicatedThrusters) {
  const Layout layout = MatrixLayout(
      {{1, 1, 1}, {1, 1, 1}, {-1, -1, 1}, {-1, 1, -1}, {1, -1, -1}, {1, -1, -1}, {1, -1, -1}});
  EXPECT_EQ(attainable_set(layout).generators, 4);
  ExpectChecksPass(layout);
}

TEST(AttainableSetDegenerate, TwoSidedBounds) {
  const Layout layout = MatrixLayout({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}}, -1.0, 1.0);
  const AttainableSet set = attainable_set(layout);
  EXPECT_TRUE(set.origin_interior);
  ExpectChecksPass(layout);
}

TEST(AttainableSetDegenerate, NearlyDegenerateIsStillExact) {
  // Columns 1e-300 off a plane: exactly rank 3; the volume is tiny but the facets are right.
  const Layout layout =
      MatrixLayout({{1, 0, 0}, {0, 1, 0}, {-1, -1, 1e-300}, {0, 0, -1e-300}, {1, 1, 0}});
  const AttainableSet set = attainable_set(layout);
  EXPECT_EQ(set.dimension, 3);
  ExpectChecksPass(layout);
}

// Random layouts: small-integer lattices (parallel, antiparallel, coplanar and rank-deficient
// cases are common), random doubles, mixed bounds. Seeded.
class AttainableSetRandom : public ::testing::TestWithParam<int> {};

TEST_P(AttainableSetRandom, ClosedFormMeshAndHullAgree) {
  std::mt19937 rng(1000 + GetParam());
  const bool lattice = GetParam() % 3 != 0;
  std::uniform_int_distribution<int> count(1, 11);
  std::uniform_int_distribution<int> small(-2, 2);
  std::uniform_real_distribution<double> real(-1.0, 1.0);
  std::uniform_int_distribution<int> bounds(0, 3);
  Layout layout;
  layout.source = "random";
  const int n = count(rng);
  for (int i = 0; i < n; ++i) {
    Thruster t;
    t.id = std::to_string(i + 1);
    t.torque_arm_m = lattice ? Eigen::Vector3d(small(rng), small(rng), small(rng))
                             : Eigen::Vector3d(real(rng), real(rng), real(rng));
    const int b = bounds(rng);
    t.min_thrust_N = b == 3 ? -0.5 : 0.0;
    t.max_thrust_N = b == 0 ? 0.25 : b == 1 ? 1.0 : 0.7;
    layout.thrusters.push_back(t);
  }
  ExpectChecksPass(layout);
}

INSTANTIATE_TEST_SUITE_P(Seeds, AttainableSetRandom, ::testing::Range(0, 120));

// --- wrench space (6-D) ---------------------------------------------------------------------

TEST(AttainableSetWrench, SpheresIsAParallelotopeMatchingItsInverse) {
  const Layout layout = thrustspace::testing::LoadLayout("spheres.json");
  for (double scale : {1.0, 0.1}) {
    SCOPED_TRACE(scale);
    AttainableSetOptions options;
    options.space = Space::kWrench;
    options.force_scale_m = scale;
    const AttainableSet set = attainable_set(layout, options);
    EXPECT_EQ(set.dimension, 6);
    EXPECT_EQ(set.generators, 6);  // six back-to-back pairs merge into six lines
    EXPECT_EQ(set.facets.size(), 12u);
    EXPECT_TRUE(set.origin_interior);
    // Independent: Z = G [-1/2, 1/2]^6 with G the merged generators; facet c has normal row c of
    // G^-1 and distance 1 / (2 |row c|).
    Eigen::MatrixXd wrench = effectiveness_matrix(layout, Space::kWrench);
    wrench.topRows(3) *= scale;
    Eigen::MatrixXd g(6, 6);
    const int pairs[6][2] = {{0, 6}, {1, 7}, {2, 8}, {3, 9}, {4, 10}, {5, 11}};
    for (int c = 0; c < 6; ++c) g.col(c) = wrench.col(pairs[c][0]) * 0.24;
    const Eigen::MatrixXd inverse = g.inverse();
    double radius = 1e300;
    for (int c = 0; c < 6; ++c) radius = std::min(radius, 0.5 / inverse.row(c).norm());
    EXPECT_NEAR(set.inscribed_radius, radius, 1e-12 * radius);
    EXPECT_NEAR(set.volume, std::abs(g.determinant()), 1e-12 * std::abs(g.determinant()));
    ExpectChecksPass(layout, options);
  }
}

TEST(AttainableSetWrench, RandomGeometricLayoutsMatchTheSixDimensionalClosedForm) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> real(-1.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    Layout layout;
    layout.source = "random";
    const int n = 7 + trial % 3;
    for (int i = 0; i < n; ++i) {
      layout.thrusters.push_back(GeometricThruster(std::to_string(i + 1),
                                                   {real(rng), real(rng), real(rng)},
                                                   {real(rng), real(rng), real(rng)}, 0.5));
    }
    AttainableSetOptions options;
    options.space = Space::kWrench;
    options.force_scale_m = 0.3;
    const AttainableSet set = attainable_set(layout, options);
    EXPECT_EQ(set.dimension, 6);
    ExpectChecksPass(layout, options);
  }
}

TEST(AttainableSetWrench, SpheresLosesFullActuationAfterOneFailure) {
  const Layout layout = thrustspace::testing::LoadLayout("spheres.json");
  AttainableSetOptions options;
  options.space = Space::kWrench;
  options.failed = {0};
  const AttainableSet set = attainable_set(layout, options);
  EXPECT_EQ(set.dimension, 6);
  EXPECT_FALSE(set.origin_interior);
  ExpectChecksPass(layout, options);
}

TEST(AttainableSetOptionsCheck, TooManyDirectionsAreRefusedUpFront) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  Layout layout;
  layout.source = "huge.json";
  for (int i = 0; i < 601; ++i) {  // kMaxClasses3 + 1
    Thruster t;
    t.id = std::to_string(i);
    t.torque_arm_m = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    t.max_thrust_N = 1;
    layout.thrusters.push_back(t);
  }
  EXPECT_THAT([&] { attainable_set(layout); },
              ::testing::ThrowsMessage<InputError>(::testing::AllOf(
                  ::testing::HasSubstr("huge.json"), ::testing::HasSubstr("601 directions"))));
}

TEST(AttainableSetOptionsCheck, BadOptionsAreInputErrors) {
  const Layout layout = MatrixLayout({{1, 0, 0}});
  AttainableSetOptions failed;
  failed.failed = {3};
  EXPECT_THROW(attainable_set(layout, failed), InputError);
  AttainableSetOptions sphere;
  sphere.sphere_radius = 0.0;
  EXPECT_THROW(attainable_set(layout, sphere), InputError);
  AttainableSetOptions force;
  force.space = Space::kForce;
  EXPECT_THROW(attainable_set(layout, force), InputError);
}

}  // namespace
}  // namespace thrustspace::geom
