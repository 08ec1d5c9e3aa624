#include "reliability/layout_reliability.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "reliability/cut_set_bdd.h"
#include "tests/test_support.h"

namespace thrustspace::reliability {
namespace {

constexpr double kAgree = 1e-12;  // enumeration against cut sets + BDD

geom::Layout Load(const std::string& name) {
  return geom::load_layout(thrustspace::testing::LayoutPath(name));
}

geom::Layout MatrixLayout(const std::vector<Eigen::Vector3d>& columns,
                          const std::vector<double>& rates) {
  geom::Layout layout;
  layout.source = "test";
  layout.mission.duration_s = 400;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    geom::Thruster t;
    t.id = std::to_string(i + 1);
    t.torque_arm_m = columns[i];
    t.max_thrust_N = 1;
    t.failure_rate_per_s = rates[i % rates.size()];
    layout.thrusters.push_back(t);
  }
  return layout;
}

// k thrusters on each of +-x, +-y, +-z.
geom::Layout ChannelLayout(int k) {
  std::vector<Eigen::Vector3d> columns;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {1, -1}) {
      for (int j = 0; j < k; ++j) columns.push_back(sign * 0.3 * Eigen::Vector3d::Unit(axis));
    }
  }
  return MatrixLayout(columns, {1e-4});
}

double Both(const geom::Layout& layout, double* enumeration = nullptr) {
  ReliabilityOptions e;
  e.method = Method::kEnumeration;
  ReliabilityOptions c;
  c.method = Method::kCutSets;
  const double by_states = layout_reliability(layout, e).layout_reliability;
  const double by_cuts = layout_reliability(layout, c).layout_reliability;
  EXPECT_NEAR(by_states, by_cuts, kAgree);
  if (enumeration) *enumeration = by_states;
  return by_cuts;
}

TEST(LayoutReliability, PaperConfigurations) {
  // Paper 1, "Result and discussion": 0.9996, 0.9829 (its R rounded to 0.9607), 0.9991.
  const double r1 = Both(Load("ghobadi2020-config1.json"));
  const double f = 1 - std::exp(-0.04);
  EXPECT_NEAR(r1, std::pow(1 - f * f * f, 6), 1e-15);
  EXPECT_NEAR(r1, 0.999638, 5e-7);
  EXPECT_NEAR(Both(Load("ghobadi2020-config2.json")), 0.982976, 5e-7);
  EXPECT_NEAR(Both(Load("ghobadi2020-config3.json")), 0.999105, 5e-7);
}

TEST(LayoutReliability, Eq23And24AreTheEqualRateCase) {
  const double r = std::exp(-0.04), f = 1 - r;
  const LayoutReliability c2 = layout_reliability(Load("ghobadi2020-config2.json"), {});
  EXPECT_EQ(c2.method, "enumeration");
  EXPECT_EQ(*c2.active_states_by_failures, (std::vector<uint64_t>{1, 8, 16, 8, 2, 0, 0, 0, 0}));
  EXPECT_NEAR(c2.layout_reliability,
              std::pow(r, 8) + 8 * std::pow(r, 7) * f + 16 * std::pow(r, 6) * f * f +
                  8 * std::pow(r, 5) * f * f * f + 2 * std::pow(r, 4) * std::pow(f, 4),
              1e-14);
  const LayoutReliability c3 = layout_reliability(Load("ghobadi2020-config3.json"), {});
  EXPECT_NEAR(c3.layout_reliability,
              std::pow(r, 8) + 8 * std::pow(r, 7) * f + 28 * std::pow(r, 6) * f * f +
                  40 * std::pow(r, 5) * f * f * f + 20 * std::pow(r, 4) * std::pow(f, 4),
              1e-14);
}

TEST(LayoutReliability, Eq20BesideTheExactResultForConfig1) {
  const LayoutReliability c1 = layout_reliability(Load("ghobadi2020-config1.json"), {});
  ASSERT_TRUE(c1.channel_closed_form.has_value());
  EXPECT_EQ(c1.channels, 6);
  EXPECT_EQ(c1.thrusters_per_channel, 3);
  EXPECT_NEAR(*c1.channel_closed_form, c1.layout_reliability, 1e-15);
  EXPECT_FALSE(layout_reliability(Load("ghobadi2020-config3.json"), {}).channel_closed_form);
}

TEST(LayoutReliability, ChannelLayoutOfSevenPerChannelByCutSets) {
  // 42 thrusters: only the cut-set method can run; it must give (1 - F^7)^6.
  const geom::Layout layout = ChannelLayout(7);
  ReliabilityOptions options;
  const LayoutReliability r = layout_reliability(layout, options);
  EXPECT_EQ(r.method, "cut-sets");
  const double f = 1 - std::exp(-0.04);
  EXPECT_NEAR(r.layout_reliability, std::pow(1 - std::pow(f, 7), 6), 1e-12);
  EXPECT_EQ(r.minimal_cut_sets.size(), 6u);
}

TEST(LayoutReliability, OwnFailureRatesPerThruster) {
  // The tetrahedron needs all four thrusters: R = product of e^(-lambda_i t).
  const geom::Layout tetra =
      MatrixLayout({{1, 1, 1}, {-1, -1, 1}, {-1, 1, -1}, {1, -1, -1}}, {1e-4, 2e-4, 5e-5, 1e-5});
  const double expected = std::exp(-(1e-4 + 2e-4 + 5e-5 + 1e-5) * 400);
  double enumeration = 0.0;
  EXPECT_NEAR(Both(tetra, &enumeration), expected, 1e-15);
  // Birnbaum importance of a series system: the product of the others' reliabilities.
  const LayoutReliability r = layout_reliability(tetra, {});
  for (const ThrusterImportance& imp : r.importance) {
    const double own = std::exp(-(*tetra.thrusters[imp.thruster].failure_rate_per_s) * 400);
    EXPECT_NEAR(imp.birnbaum, expected / own, 1e-14);
  }
  // The most important thruster is the one whose partners are the most reliable: the least
  // reliable thruster itself (rate 2e-4, index 1).
  EXPECT_EQ(r.importance.front().thruster, 1);
  // MTTF of a series system: 1 / sum of rates.
  EXPECT_NEAR(r.mttf_s, 1.0 / (1e-4 + 2e-4 + 5e-5 + 1e-5), 1e-6 / (3.6e-4));
}

TEST(LayoutReliability, MttfOfConfig1MatchesItsPolynomialIntegral) {
  // R(t) = (1 - (1 - x)^3)^6 with x = e^(-lambda t); MTTF = (1/lambda) int_0^1 x^5 (3 - 3x + x^2)^6
  // dx, a polynomial integral done here by exact expansion.
  std::vector<double> poly = {1};  // (3 - 3x + x^2)^6
  for (int k = 0; k < 6; ++k) {
    std::vector<double> next(poly.size() + 2, 0.0);
    for (std::size_t i = 0; i < poly.size(); ++i) {
      next[i] += 3 * poly[i];
      next[i + 1] -= 3 * poly[i];
      next[i + 2] += poly[i];
    }
    poly = next;
  }
  double integral = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) integral += poly[i] / (i + 6);
  const LayoutReliability c1 = layout_reliability(Load("ghobadi2020-config1.json"), {});
  EXPECT_NEAR(c1.mttf_s, integral / 1e-4, 1e-6 * integral / 1e-4);
}

TEST(LayoutReliability, CurveRunsFromOneToTheMissionValue) {
  ReliabilityOptions options;
  options.curve_points = 11;
  const LayoutReliability r = layout_reliability(Load("ghobadi2020-config3.json"), options);
  ASSERT_EQ(r.curve.size(), 11u);
  EXPECT_EQ(r.curve.front().first, 0.0);
  EXPECT_DOUBLE_EQ(r.curve.front().second, 1.0);
  EXPECT_EQ(r.curve.back().first, 400.0);
  EXPECT_NEAR(r.curve.back().second, r.layout_reliability, 1e-14);
  for (std::size_t k = 1; k < r.curve.size(); ++k) {
    EXPECT_LT(r.curve[k].second, r.curve[k - 1].second);
  }
}

class RandomReliability : public ::testing::TestWithParam<int> {};

TEST_P(RandomReliability, EnumerationAndCutSetsAgree) {
  std::mt19937 rng(77 + GetParam());
  std::uniform_int_distribution<int> small(-2, 2);
  std::uniform_int_distribution<int> count(4, 12);
  std::uniform_real_distribution<double> rate(1e-5, 1e-3);
  std::vector<Eigen::Vector3d> columns;
  std::vector<double> rates;
  const int n = count(rng);
  for (int i = 0; i < n; ++i) {
    columns.emplace_back(small(rng), small(rng), small(rng));
    rates.push_back(rate(rng));
  }
  Both(MatrixLayout(columns, rates));
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomReliability, ::testing::Range(0, 25));

TEST(LayoutReliability, SpheresInWrenchSpaceIsASeriesSystem) {
  geom::Layout spheres = Load("spheres.json");
  for (geom::Thruster& t : spheres.thrusters) t.failure_rate_per_s = 1e-4;
  ReliabilityOptions options;
  options.space = geom::Space::kWrench;
  options.duration_s = 400;
  EXPECT_NEAR(layout_reliability(spheres, options).layout_reliability, std::exp(-12 * 0.04), 1e-14);
}

TEST(LayoutReliability, MissingValuesNameTheField) {
  geom::Layout spheres = Load("spheres.json");
  ReliabilityOptions options;
  options.duration_s = 400;
  EXPECT_THAT([&] { layout_reliability(spheres, options); },
              ::testing::ThrowsMessage<geom::InputError>(
                  ::testing::HasSubstr("thrusters[0].failure_rate_per_s")));
  for (geom::Thruster& t : spheres.thrusters) t.failure_rate_per_s = 1e-4;
  EXPECT_THAT(
      [&] { layout_reliability(spheres, {}); },
      ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("mission.duration_s")));
  ReliabilityOptions enumerate;
  enumerate.method = Method::kEnumeration;
  EXPECT_THAT([&] { layout_reliability(ChannelLayout(5), enumerate); },
              ::testing::ThrowsMessage<geom::InputError>(
                  ::testing::HasSubstr("ReliabilityOptions::method")));
}

TEST(CutSetBdd, DisjointAndOverlappingCutSets) {
  const CutSetBdd none(3, {});
  EXPECT_EQ(none.failure_probability({0.5, 0.5, 0.5}), 0.0);
  const CutSetBdd always(3, {{}});
  EXPECT_EQ(always.failure_probability({0.1, 0.1, 0.1}), 1.0);
  // {0,1} or {1,2}: P = q0 q1 + q1 q2 - q0 q1 q2.
  const CutSetBdd overlapping(3, {{0, 1}, {1, 2}});
  const double q0 = 0.1, q1 = 0.2, q2 = 0.3;
  EXPECT_NEAR(overlapping.failure_probability({q0, q1, q2}), q0 * q1 + q1 * q2 - q0 * q1 * q2,
              1e-16);
}

TEST(CutSetBdd, GradientIsTheBirnbaumDifference) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> probability(0.0, 0.5);
  const CutSetBdd bdd(6, {{0, 1}, {1, 2, 3}, {3, 4}, {0, 5}, {2, 4, 5}});
  std::vector<double> q(6);
  for (double& x : q) x = probability(rng);
  const std::vector<double> gradient = bdd.failure_gradient(q);
  for (int i = 0; i < 6; ++i) {
    std::vector<double> works = q, failed = q;
    works[i] = 0.0;
    failed[i] = 1.0;
    EXPECT_NEAR(gradient[i], bdd.failure_probability(failed) - bdd.failure_probability(works),
                1e-15);
  }
}

// Issue 25 item 8: 200 thrusters used to run the BDD construction without end. Now the diagram's
// size is bounded as it is built, and the refusal carries a proven bracket on the answer.
TEST(LayoutReliability, TwoHundredRandomThrustersAreRefusedWithAProvenBracket) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> columns;
  for (int i = 0; i < 200; ++i) columns.emplace_back(normal(rng), normal(rng), normal(rng));
  const geom::Layout layout = MatrixLayout(columns, {1e-4});
  ReliabilityOptions options;
  options.method = Method::kCutSets;
  EXPECT_THAT([&] { layout_reliability(layout, options); },
              ::testing::ThrowsMessage<geom::InputError>(::testing::AllOf(
                  ::testing::HasSubstr("at most 500000 nodes"), ::testing::HasSubstr("cut sets"),
                  ::testing::HasSubstr("unreliability lies in ["))));
}

// The bracket of that refusal, against the exact diagram on random small cut-set families.
TEST(LayoutReliability, UnreliabilityBracketHoldsTheExactValue) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> probability(0.0, 0.3);
  std::uniform_int_distribution<int> size(1, 4), member(0, 7), count(1, 12);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::vector<int>> cuts(count(rng));
    for (auto& cut : cuts) {
      const int k = size(rng);
      for (int j = 0; j < k; ++j) cut.push_back(member(rng));
      std::sort(cut.begin(), cut.end());
      cut.erase(std::unique(cut.begin(), cut.end()), cut.end());
    }
    std::vector<double> q(8);
    for (double& x : q) x = probability(rng);
    const double exact = CutSetBdd(8, cuts).failure_probability(q);
    const auto [low, high] = unreliability_bracket(cuts, q);
    EXPECT_LE(low, exact) << "trial " << trial;
    EXPECT_GE(high, exact) << "trial " << trial;
  }
  // Tiny products do not round the upper bound to zero.
  EXPECT_GT(unreliability_bracket({{0, 1, 2, 3}}, {1e-90, 1e-90, 1e-90, 1e-90}).second, 0.0);
}

}  // namespace
}  // namespace thrustspace::reliability
