#include "alloc/sim/lyapunov.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <bit>
#include <cmath>
#include <random>

#include "geom/effectiveness.h"
#include "geom/layout_json.h"
#include "tests/test_support.h"

namespace thrustspace::alloc::sim {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

TEST(Lyapunov, SwitchingWeightsSolveTheLyapunovEquation) {
  // Per axis A = [0 1; -k2 -k1]: A^T P + P A = -q I with P = [p11 p12; p12 p22] positive definite.
  for (const auto& [k1, k2, q] :
       {std::tuple{3.44e-2, 3.7e-4, 5e4}, std::tuple{3.31, 0.47, 1.0}, std::tuple{0.5, 2.0, 7.0}}) {
    const auto [p12, p22] = lyapunov_switching_weights(k1, k2, q);
    const double p11 = k2 * p22 + k1 * p12;
    Eigen::Matrix2d a, p;
    a << 0, 1, -k2, -k1;
    p << p11, p12, p12, p22;
    const Eigen::Matrix2d residual = a.transpose() * p + p * a + q * Eigen::Matrix2d::Identity();
    EXPECT_LT(residual.norm(), 1e-9 * p.norm()) << k1 << " " << k2;
    EXPECT_GT(p.determinant(), 0.0);
    EXPECT_GT(p11, 0.0);
  }
}

TEST(Lyapunov, ReferenceModelMatchesItsClosedForm) {
  // x'' + k1 x' + k2 x = 0, x(0) = 1, x'(0) = 0, overdamped (attitude, Table 3) and underdamped.
  for (const auto& [k1, k2] :
       {std::pair{3.31, 0.47}, std::pair{3.44e-2, 3.7e-4}, std::pair{0.2, 4.0}}) {
    ReferenceAxis m{1.0, 0.0};
    const double h = 0.01;
    const int steps = 30000;
    for (int k = 0; k < steps; ++k) m.Advance(k1, k2, h);
    const double t = steps * h;
    // Roots of s^2 + k1 s + k2 (complex when underdamped).
    const std::complex<double> disc = std::sqrt(std::complex<double>(k1 * k1 - 4 * k2, 0.0));
    const std::complex<double> r1 = (-k1 + disc) / 2.0, r2 = (-k1 - disc) / 2.0;
    const std::complex<double> c1 = -r2 / (r1 - r2), c2 = r1 / (r1 - r2);
    const double exact = (c1 * std::exp(r1 * t) + c2 * std::exp(r2 * t)).real();
    EXPECT_NEAR(m.x, exact, 1e-9) << k1 << " " << k2;
  }
}

TEST(Lyapunov, PatternSearchRecoversTheGainsOfAModelTrajectory) {
  // Samples every 0.1 s of a model with known gains over a few of its time constants (position-
  // and attitude-like), the fit started 2x and 0.5x away.
  for (const auto& [k1, k2, steps] : {std::tuple{0.05, 1e-3, 40000}, std::tuple{2.5, 0.8, 3000}}) {
    ReferenceAxis m{-3.0, 0.01};
    std::vector<double> t, x;
    for (int k = 0; k <= steps; ++k) {
      if (k % 10 == 0) {
        t.push_back(k * 0.01);
        x.push_back(m.x);
      }
      m.Advance(k1, k2, 0.01);
    }
    const ReferenceFit fit = fit_reference_axis(t, x, 0.01, 2.0 * k1, 0.5 * k2, 0.01);
    EXPECT_NEAR(fit.k1, k1, 1e-3 * k1);
    EXPECT_NEAR(fit.k2, k2, 1e-3 * k2);
    EXPECT_LT(fit.rms, 1e-4);
    EXPECT_GT(fit.evaluations, 4);
    EXPECT_LT(fit.evaluations, 3000);  // converged, not stopped by the cap
  }
}

// SPHERES' twelve thrusters at full thrust: the selection against an independent brute force.
TEST(Lyapunov, SelectionIsTheSmallestAdmissibleSet) {
  const geom::Layout layout = geom::load_layout(testing::LayoutPath("spheres.json"));
  const Eigen::MatrixXd wrench = geom::effectiveness_matrix(layout, geom::Space::kWrench);
  Eigen::MatrixXd columns(6, layout.size());
  for (int i = 0; i < layout.size(); ++i) {
    columns.col(i) = layout.thrusters[i].max_thrust_N * wrench.col(i);
  }
  const LyapunovSelection selection(columns, std::vector<bool>(layout.size(), true));
  // Nothing to do: no thruster.
  LyapunovDemand idle;
  EXPECT_EQ(selection.select(idle), 0u);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double u_on = layout.thrusters[0].max_thrust_N;
  int admissible_cases = 0;
  for (int trial = 0; trial < 300; ++trial) {
    LyapunovDemand d;
    for (int k = 0; k < 6; ++k) {
      d.s[k] = unit(random);
      // Ideal wrenches up to 1.5x one thruster's force and torque: Eq. 29 holds or is breached.
      const double scale = k < 3 ? u_on : columns.col(0).tail<3>().norm();
      d.ideal[k] = 1.5 * scale * unit(random);
    }
    d.weight_force = 5e4;
    const std::uint32_t mask = selection.select(d);
    // Brute force: the admissible sets and the least count among them.
    int least = 99;
    for (std::uint32_t m = 0; m < (1u << layout.size()); ++m) {
      if (selection.admissible(m, d)) least = std::min(least, std::popcount(m));
    }
    if (least < 99) {
      ++admissible_cases;
      EXPECT_TRUE(selection.admissible(mask, d)) << trial;
      EXPECT_EQ(std::popcount(mask), least) << trial;
    } else {
      EXPECT_FALSE(selection.admissible(mask, d)) << trial;
    }
    // Within Eq. 29 (|F̄_i| <= u_on, |M̄_i| <= d u_on) a set always exists: one thruster per
    // channel, pushing and turning against s.
    bool within = true;
    for (int k = 0; k < 6; ++k) {
      within = within && std::abs(d.ideal[k]) <= (k < 3 ? u_on : columns.col(0).tail<3>().norm());
    }
    if (within) EXPECT_LE(least, 3) << trial;
  }
  EXPECT_GT(admissible_cases, 50);
  EXPECT_LT(admissible_cases, 300);  // some demands breach Eq. 29 beyond any set
}

}  // namespace
}  // namespace thrustspace::alloc::sim
