// The d-dimensional half-space intersection volume against closed forms, the 3-D routine, and
// degenerate inputs (redundant, repeated and many-through-one-vertex planes).
#include "geom/halfspace_volume.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>

namespace thrustspace::geom {
namespace {

double Factorial(int d) {
  double f = 1.0;
  for (int i = 2; i <= d; ++i) f *= i;
  return f;
}

// The box low <= x <= high as rows.
void Box(const Eigen::VectorXd& low, const Eigen::VectorXd& high, Eigen::MatrixXd& a,
         Eigen::VectorXd& b) {
  const int d = static_cast<int>(low.size());
  a = Eigen::MatrixXd::Zero(2 * d, d);
  b.resize(2 * d);
  for (int i = 0; i < d; ++i) {
    a(2 * i, i) = 1.0;
    b[2 * i] = high[i];
    a(2 * i + 1, i) = -1.0;
    b[2 * i + 1] = -low[i];
  }
}

TEST(HalfspaceVolumeD, BoxesInTwoToSevenDimensions) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.1, 2.0);
  for (int d = 2; d <= 7; ++d) {
    Eigen::VectorXd low(d), high(d);
    double expected = 1.0;
    for (int i = 0; i < d; ++i) {
      low[i] = -u(rng);
      high[i] = u(rng);
      expected *= high[i] - low[i];
    }
    Eigen::MatrixXd a;
    Eigen::VectorXd b;
    Box(low, high, a, b);
    EXPECT_NEAR(halfspace_intersection_volume_d(a, b), expected, 1e-12 * expected) << d;
  }
}

TEST(HalfspaceVolumeD, CrossPolytopeAndSimplexInSixDimensions) {
  const int d = 6;
  // |x|_1 <= 1: 2^d planes, volume 2^d / d!.
  Eigen::MatrixXd a(1 << d, d);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(1 << d);
  for (int s = 0; s < (1 << d); ++s) {
    for (int i = 0; i < d; ++i) a(s, i) = (s >> i) & 1 ? 1.0 : -1.0;
  }
  EXPECT_NEAR(halfspace_intersection_volume_d(a, b), 64.0 / Factorial(d), 1e-13);
  // x_i >= -1, sum x_i <= 1: volume (d + 1)^d / d!.
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(d + 1, d);
  Eigen::VectorXd t = Eigen::VectorXd::Ones(d + 1);
  for (int i = 0; i < d; ++i) s(i, i) = -1.0;
  s.row(d).setOnes();
  EXPECT_NEAR(halfspace_intersection_volume_d(s, t), std::pow(7.0, 6) / Factorial(d), 1e-10);
}

TEST(HalfspaceVolumeD, RedundantRepeatedAndDegeneratePlanesChangeNothing) {
  const int d = 6;
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  Box(-Eigen::VectorXd::Ones(d), Eigen::VectorXd::Ones(d), a, b);
  // Every plane twice, planes outside the cube, and x_i + x_j <= 2 (through a 4-face of the cube:
  // many more than d planes meet at each of its vertices).
  std::vector<Eigen::VectorXd> rows;
  std::vector<double> bounds;
  for (int k = 0; k < a.rows(); ++k) {
    rows.emplace_back(a.row(k).transpose());
    bounds.push_back(b[k]);
    rows.emplace_back(a.row(k).transpose());
    bounds.push_back(b[k]);
    rows.emplace_back(a.row(k).transpose());
    bounds.push_back(3.0);
  }
  for (int i = 0; i < d; ++i) {
    for (int j = i + 1; j < d; ++j) {
      for (double si : {-1.0, 1.0}) {
        for (double sj : {-1.0, 1.0}) {
          Eigen::VectorXd r = Eigen::VectorXd::Zero(d);
          r[i] = si;
          r[j] = sj;
          rows.push_back(r);
          bounds.push_back(2.0);
        }
      }
    }
  }
  Eigen::MatrixXd big(rows.size(), d);
  Eigen::VectorXd bb(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    big.row(static_cast<Eigen::Index>(k)) = rows[k].transpose();
    bb[static_cast<Eigen::Index>(k)] = bounds[k];
  }
  EXPECT_NEAR(halfspace_intersection_volume_d(big, bb), 64.0, 1e-12);
  // Cutting a corner off with x_1 + x_2 <= 1 removes the prism (1/2) * 1 * 1 * 2^4 = 8.
  big.conservativeResize(big.rows() + 1, d);
  bb.conservativeResize(bb.size() + 1);
  big.row(big.rows() - 1).setZero();
  big(big.rows() - 1, 0) = big(big.rows() - 1, 1) = 1.0;
  bb[bb.size() - 1] = 1.0;
  EXPECT_NEAR(halfspace_intersection_volume_d(big, bb), 64.0 - 8.0, 1e-12);
}

TEST(HalfspaceVolumeD, AgreesWithTheThreeDimensionalRoutine) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.2, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    const int k = 8 + trial;
    Eigen::MatrixXd a(k, 3);
    Eigen::VectorXd b(k);
    for (int i = 0; i < k; ++i) {
      a.row(i) = Eigen::RowVector3d(n(rng), n(rng), n(rng));
      b[i] = u(rng);
    }
    Eigen::MatrixXd boxed(k + 6, 3);
    Eigen::VectorXd bounds(k + 6);
    Eigen::MatrixXd ba;
    Eigen::VectorXd bbox;
    Box(-5.0 * Eigen::VectorXd::Ones(3), 5.0 * Eigen::VectorXd::Ones(3), ba, bbox);
    boxed << a, ba;
    bounds << b, bbox;
    const double expected = halfspace_intersection_volume(boxed, bounds);
    EXPECT_NEAR(halfspace_intersection_volume_d(boxed, bounds), expected, 1e-10 * expected)
        << trial;
  }
}

TEST(HalfspaceVolumeD, RefusesUnboundedAndOriginOutside) {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  Box(-Eigen::VectorXd::Ones(4), Eigen::VectorXd::Ones(4), a, b);
  // Drop x_4 <= 1: unbounded.
  Eigen::MatrixXd open = a.topRows(7);
  Eigen::VectorXd ob = b.head(7);
  EXPECT_EQ(halfspace_intersection_volume_d(open, ob), -1.0);
  // The origin on a facet (b = 0 somewhere): refused, not guessed.
  b[0] = 0.0;
  EXPECT_EQ(halfspace_intersection_volume_d(a, b), -1.0);
}

}  // namespace
}  // namespace thrustspace::geom
