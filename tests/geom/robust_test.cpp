// Issue 21: the certified guarantee under uncertainty, its margins and the Monte Carlo.
#include "geom/robust.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geom/attainable_set.h"
#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "tests/geom/layout_builders.h"
#include "tests/layout_support.h"

namespace thrustspace::geom {
namespace {

constexpr double kPiRobust = 3.14159265358979323846;

double ExactRadiusOf(const Layout& layout, Space space = Space::kTorque,
                     const std::vector<int>& failed = {}) {
  AttainableSetOptions o;
  o.space = space;
  o.failed = failed;
  o.vertices = false;
  return attainable_set(layout, o).inscribed_radius;
}

// Six thrusters along +-x, +-y, +-z (force space: the cube [-1, 1]^3).
Layout CubeLayout(double cone_deg) {
  Layout layout;
  layout.name = layout.source = "cube";
  const Eigen::Vector3d axes[] = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                                  Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY(),
                                  Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};
  for (int k = 0; k < 6; ++k) {
    Thruster t = testing::GeometricThruster(std::to_string(k + 1), axes[k], axes[k]);
    t.errors.direction_error_deg = cone_deg;
    layout.thrusters.push_back(t);
  }
  return layout;
}

void ExpectAdmissibleAndExact(const Layout& layout, const RobustBracket& b,
                              const RobustOptions& o) {
  EXPECT_EQ(admissibility(layout, b.witness), "");
  AttainableSetOptions a;
  a.space = o.space;
  a.failed = o.failed;
  a.vertices = false;
  EXPECT_NEAR(attainable_set(realised_layout(layout, b.witness), a).inscribed_radius,
              b.witness_upper, 1e-12 * std::max(1.0, b.witness_upper));
  EXPECT_LE(b.guaranteed_lower, b.witness_upper);
}

TEST(Robust, ZeroUncertaintyGivesTheExactRadiusOnEveryShippedLayout) {
  for (const std::string& name : thrustspace::testing::ListedLayouts()) {
    SCOPED_TRACE(name);
    const Layout layout = thrustspace::testing::LoadLayout(name);
    ASSERT_FALSE(layout.has_uncertainty());
    for (Space space : {Space::kTorque, Space::kForce}) {
      if (!has_space(layout, space)) continue;
      RobustOptions o;
      o.space = space;
      const RobustBracket b = certified_radius(layout, o);
      EXPECT_TRUE(b.exact);
      EXPECT_EQ(b.guaranteed_lower, ExactRadiusOf(layout, space));
      EXPECT_EQ(b.witness_upper, b.guaranteed_lower);
      // A vanishing uncertainty takes the branch-and-bound path: the bracket holds the exact
      // radius and is within the gap.
      Layout tiny = layout;
      for (Thruster& t : tiny.thrusters) t.errors.thrust_error_fraction = 1e-12;
      const RobustBracket c = certified_radius(tiny, o);
      EXPECT_FALSE(c.exact);
      EXPECT_TRUE(c.converged) << c.relative_gap;
      EXPECT_LE(c.guaranteed_lower, b.guaranteed_lower * (1.0 + 1e-9));
      EXPECT_GE(c.witness_upper, b.guaranteed_lower * (1.0 - 1e-9));
      ExpectAdmissibleAndExact(tiny, c, o);
    }
  }
}

// The worst misalignment of the cube is analytic: at u with angle phi from +x and 45 deg between
// +y and +z, where the y and z thrusters can just be turned away (sin phi = sqrt 2 sin beta), the
// x thruster turned by beta away gives h(u) = cos(phi + beta), the least over the sphere.
TEST(Robust, CubeSymmetricWorstMisalignmentIsAnalytic) {
  for (double beta_deg : {1.0, 5.0, 15.0}) {
    SCOPED_TRACE(beta_deg);
    const double beta = beta_deg * kPiRobust / 180.0;
    const double analytic = std::cos(std::asin(std::sqrt(2.0) * std::sin(beta)) + beta);
    const Layout layout = CubeLayout(beta_deg);
    RobustOptions o;
    o.space = Space::kForce;
    o.relative_gap = 1e-4;  // below the drawn layout's own distance, so a witness is built
    const RobustBracket b = certified_radius(layout, o);
    EXPECT_TRUE(b.converged);
    EXPECT_LE(b.guaranteed_lower, analytic);
    EXPECT_GE(b.witness_upper, analytic - 1e-12);
    EXPECT_NEAR(b.witness_upper, analytic, 1e-9) << "the witness is the analytic worst case";
    ExpectAdmissibleAndExact(layout, b, o);
  }
}

// A centre of mass that sits at one point c1 of a path is the layout with its centre moved there:
// the lever arms r - c1.
TEST(Robust, CentreOfMassAtAPathPointIsTheMovedCentre) {
  Layout layout = thrustspace::testing::LoadLayout("example-bus-geometric.json");
  const Eigen::Vector3d c1(0.03, -0.02, 0.05);
  layout.uncertainty.center_of_mass_path_m = {{100.0, c1}};
  ASSERT_TRUE(layout.has_uncertainty());
  Layout moved = layout;
  moved.uncertainty = {};
  moved.center_of_mass_m = c1;
  const double expected = ExactRadiusOf(moved);
  const RobustBracket b = certified_radius(layout, {});
  EXPECT_NEAR(b.witness_upper, expected, 1e-12);
  EXPECT_LE(b.guaranteed_lower, expected);
  EXPECT_GE(b.guaranteed_lower, 0.99 * expected);
  ExpectAdmissibleAndExact(layout, b, {});
  ASSERT_TRUE(b.witness.time_s);
  EXPECT_EQ(*b.witness.time_s, 100.0);
}

// A centre-of-mass box: every corner is a realisation, so none may be below the lower bound; the
// matrix form of the same layout (torque_arm_m + force_direction) moves its arms by -dc x d and
// gets the same bracket to within the gap.
TEST(Robust, CentreOfMassBoxBoundsEveryCornerInBothForms) {
  Layout layout = thrustspace::testing::LoadLayout("example-bus-geometric.json");
  layout.uncertainty.center_of_mass_box_m = Eigen::Vector3d(0.02, 0.01, 0.03);
  Layout matrix = layout;
  for (Thruster& t : matrix.thrusters) {
    t.torque_arm_m = (*t.r_TB_B_m - layout.center_of_mass_m).cross(*t.u_T_B);
    t.r_TB_B_m.reset();
  }
  const RobustBracket b = certified_radius(layout, {});
  const RobustBracket m = certified_radius(matrix, {});
  EXPECT_TRUE(b.converged);
  EXPECT_TRUE(m.converged);
  ExpectAdmissibleAndExact(layout, b, {});
  ExpectAdmissibleAndExact(matrix, m, {});
  double least_corner = 1e300;
  for (int corner = 0; corner < 8; ++corner) {
    Layout at = layout;
    at.uncertainty = {};
    for (int j = 0; j < 3; ++j) {
      at.center_of_mass_m[j] +=
          ((corner >> j) & 1 ? 1.0 : -1.0) * layout.uncertainty.center_of_mass_box_m[j];
    }
    least_corner = std::min(least_corner, ExactRadiusOf(at));
  }
  EXPECT_LE(b.guaranteed_lower, least_corner);
  EXPECT_LE(m.guaranteed_lower, least_corner);
  EXPECT_LE(b.witness_upper, least_corner + 1e-12);
  EXPECT_LT(std::abs(b.witness_upper - m.witness_upper), 0.01 * b.witness_upper);
}

// Paper 1's configuration 3 after the double failure {1,4} has radius 0.100399 N·m against the
// mission's 0.1: a thrust error scales every column by at most (1 - e), so the margin is
// e* = 1 - 0.1 / 0.100399, and the direction margin is small too.
TEST(Robust, ThrustMarginOfConfiguration3IsTheRadiusRatio) {
  const Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  MarginOptions o;
  o.sphere_radius = 0.1;
  o.max_failures = 2;
  o.parameters = {MarginParameter::kThrustError, MarginParameter::kDirectionError};
  const std::vector<Margin> margins = tolerance_margins(layout, o);
  ASSERT_EQ(margins.size(), 6u);
  const double r0 = ExactRadiusOf(layout);
  const double r2 = ExactRadiusOf(layout, Space::kTorque, {0, 3});
  for (const Margin& m : margins) {
    SCOPED_TRACE(std::string(margin_parameter_name(m.parameter)) +
                 " k=" + std::to_string(m.failures));
    ASSERT_TRUE(m.covered_as_drawn);
    ASSERT_TRUE(m.not_tolerated);
    EXPECT_LT(m.tolerated, *m.not_tolerated);
    EXPECT_LE(*m.not_tolerated - m.tolerated, 2.1e-3 * *m.not_tolerated);
    if (m.parameter == MarginParameter::kThrustError && m.failures == 0) {
      EXPECT_LE(m.tolerated, 1.0 - 0.1 / r0);
      EXPECT_GE(*m.not_tolerated, 1.0 - 0.1 / r0 - 2e-3);
    }
    if (m.parameter == MarginParameter::kThrustError && m.failures == 2) {
      EXPECT_LE(m.tolerated, 1.0 - 0.1 / r2);
      EXPECT_GE(*m.not_tolerated, 1.0 - 0.1 / r2);
      EXPECT_EQ(m.limiting_failed, (std::vector<int>{0, 3}));
    }
    // Proven at `tolerated` for the limiting subset; at not_tolerated a witness misses the sphere
    // when the margin says so.
    RobustOptions check;
    check.failed = m.limiting_failed;
    check.sphere_radius = 0.1;
    check.stop_when_decided = true;
    const Layout at = with_uniform_error(layout, m.parameter, m.tolerated);
    EXPECT_EQ(*certified_radius(at, check).verdict, RobustVerdict::kGuaranteed);
    if (m.violation_proven) {
      const Layout beyond = with_uniform_error(layout, m.parameter, *m.not_tolerated);
      EXPECT_EQ(*certified_radius(beyond, check).verdict, RobustVerdict::kViolated);
    }
  }
  // More failures tolerate no more.
  EXPECT_LE(margins[1].tolerated, margins[0].tolerated);
  EXPECT_LE(margins[2].tolerated, margins[1].tolerated);
}

TEST(Robust, CentreOfMassMarginNeedsForceDirections) {
  const Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config2.json");
  MarginOptions o;
  o.sphere_radius = 0.1;
  o.parameters = {MarginParameter::kCenterOfMassOffset};
  const std::vector<Margin> margins = tolerance_margins(layout, o);
  ASSERT_EQ(margins.size(), 1u);
  EXPECT_FALSE(margins[0].not_applicable.empty());
}

TEST(Robust, MonteCarloIsSeededAdmissibleAndAboveTheBound) {
  Layout layout = thrustspace::testing::LoadLayout("example-bus-geometric.json");
  for (Thruster& t : layout.thrusters) {
    t.errors = {2.0, 0.05, 0.003};
  }
  layout.uncertainty.center_of_mass_path_m = {{0.0, {0, 0, 0}}, {400.0, {0.0, 0.0, 0.04}}};
  layout.uncertainty.center_of_mass_box_m = Eigen::Vector3d::Constant(0.005);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(
        admissibility(layout, sample_realisation(layout, 7, i, ThrustErrorDistribution::kGaussian)),
        "");
  }
  MonteCarloOptions o;
  o.samples = 400;
  o.seed = 7;
  o.sphere_radius = 0.2;
  o.threads = 1;
  const MonteCarloResult one = monte_carlo(layout, o);
  o.threads = 2;
  const MonteCarloResult two = monte_carlo(layout, o);
  EXPECT_EQ(one.inscribed_radius, two.inscribed_radius) << "the same on any thread count";
  EXPECT_EQ(one.volume, two.volume);
  o.seed = 8;
  EXPECT_NE(monte_carlo(layout, o).inscribed_radius, one.inscribed_radius);
  const RobustBracket b = certified_radius(layout, {});
  ExpectAdmissibleAndExact(layout, b, {});
  for (double r : one.inscribed_radius) EXPECT_GE(r, b.guaranteed_lower);
  EXPECT_EQ(one.inscribed_radius[one.worst_index],
            *std::min_element(one.inscribed_radius.begin(), one.inscribed_radius.end()));
}

TEST(Robust, ClopperPearsonMatchesItsClosedForms) {
  // 0 of n: upper = 1 - (alpha/2)^(1/n); n of n: lower = (alpha/2)^(1/n).
  auto [lo0, hi0] = clopper_pearson(0, 10);
  EXPECT_EQ(lo0, 0.0);
  EXPECT_NEAR(hi0, 1.0 - std::pow(0.025, 0.1), 1e-9);
  auto [lo1, hi1] = clopper_pearson(10, 10);
  EXPECT_NEAR(lo1, std::pow(0.025, 0.1), 1e-9);
  EXPECT_EQ(hi1, 1.0);
  auto [lo, hi] = clopper_pearson(50, 100);  // symmetric about 1/2
  EXPECT_NEAR(lo + hi, 1.0, 1e-9);
  EXPECT_NEAR(lo, 0.3983, 5e-4);
}

TEST(Robust, TwoSidedActuatorsAndFailuresStayBelowTheirWitness) {
  Layout layout = testing::MatrixLayout({{1, 0, 0}, {0, 1, 0}, {0, 0, 0.01}}, -1.0, 1.0);
  for (Thruster& t : layout.thrusters) t.errors = {3.0, 0.02, 0.0};
  const RobustBracket b = certified_radius(layout, {});
  ExpectAdmissibleAndExact(layout, b, {});
  EXPECT_TRUE(b.converged);
  // The ill-conditioned axis: 0.01 N·m of reach, tilted columns leak into it.
  EXPECT_LT(b.witness_upper, 0.01);
  RobustOptions failed;
  failed.failed = {2};
  const RobustBracket f = certified_radius(layout, failed);
  EXPECT_EQ(f.guaranteed_lower, 0.0);
  EXPECT_EQ(f.witness_upper, 0.0);
}

TEST(Robust, RefusesTheWrenchSpaceAndALayoutWithoutIt) {
  const Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  RobustOptions o;
  o.space = Space::kWrench;
  EXPECT_THROW(certified_radius(layout, o), InputError);
  o.space = Space::kForce;
  EXPECT_THROW(certified_radius(layout, o), InputError);
  MonteCarloOptions mc;
  mc.samples = 0;
  EXPECT_THROW(monte_carlo(layout, mc), InputError);
}

TEST(Robust, LayoutFileReadsTheUncertaintyWithPerThrusterOverrides) {
  const Layout layout = layout_from_json_text(
      R"({"format": "thrustspace-layout/1", "defaults": {"max_thrust_N": 1},
          "uncertainty": {"direction_error_deg": 0.5, "thrust_error_fraction": 0.02,
                          "position_error_m": 0.001, "center_of_mass_box_m": [0.01, 0, 0.02],
                          "center_of_mass_path_m": [{"t_s": 0, "position_m": [0, 0, 0]},
                                                    {"t_s": 300, "position_m": [0, 0, 0.05]}]},
          "thrusters": [{"position_m": [1, 0, 0], "direction": [0, 1, 0]},
                        {"position_m": [-1, 0, 0], "direction": [0, -1, 0],
                         "uncertainty": {"direction_error_deg": 2}}]})",
      "u.json", "");
  EXPECT_EQ(layout.thrusters[0].errors.direction_error_deg, 0.5);
  EXPECT_EQ(layout.thrusters[1].errors.direction_error_deg, 2.0);
  EXPECT_EQ(layout.thrusters[1].errors.thrust_error_fraction, 0.02);
  EXPECT_EQ(layout.thrusters[1].errors.position_error_m, 0.001);
  EXPECT_EQ(layout.uncertainty.center_of_mass_box_m, Eigen::Vector3d(0.01, 0, 0.02));
  ASSERT_EQ(layout.uncertainty.center_of_mass_path_m.size(), 2u);
  EXPECT_EQ(layout.uncertainty.center_of_mass_path_m[1].t_s, 300.0);
  EXPECT_EQ(center_of_mass_at(layout, 150.0), Eigen::Vector3d(0, 0, 0.025));
  EXPECT_TRUE(layout.has_uncertainty());
}

}  // namespace
}  // namespace thrustspace::geom
