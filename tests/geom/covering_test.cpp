// The exact covering radius of a sphere by a finite set (geom/covering.h): closed forms, and a
// dense net of the sphere that brackets it on random sets.
#include "geom/covering.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "geom/icosphere.h"

namespace thrustspace::testing {
namespace {

double NearestDistance(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& s) {
  double best = INFINITY;
  for (const Eigen::Vector3d& p : points) best = std::min(best, (s - p).norm());
  return best;
}

TEST(SphereCovering, ClosedForms) {
  // The six points +-a e_k: the sphere's farthest points are the directions (+-1, +-1, +-1)/sqrt 3,
  // at sqrt(r^2 + a^2 - 2 r a / sqrt 3) from the nearest.
  for (double a : {0.5, 1.0, 2.0}) {
    std::vector<Eigen::Vector3d> octahedron;
    for (int k = 0; k < 3; ++k) {
      octahedron.push_back(a * Eigen::Vector3d::Unit(k));
      octahedron.push_back(-a * Eigen::Vector3d::Unit(k));
    }
    const double r = 1.0;
    EXPECT_NEAR(*geom::sphere_covering_radius(octahedron, r),
                std::sqrt(r * r + a * a - 2.0 * r * a / std::sqrt(3.0)), 1e-12);
  }
  // The cube's eight corners (+-1, +-1, +-1): farthest at the face centres' directions, r e_k, at
  // sqrt((r - 1)^2 + 2) from the four nearest corners.
  std::vector<Eigen::Vector3d> cube;
  for (int k = 0; k < 8; ++k) cube.emplace_back(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
  for (double r : {0.5, 1.7, 3.0}) {
    EXPECT_NEAR(*geom::sphere_covering_radius(cube, r), std::sqrt((r - 1) * (r - 1) + 2.0), 1e-12);
  }
  // A flat set spans no cells: not measured.
  EXPECT_FALSE(geom::sphere_covering_radius({Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                             Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, -1, 0)},
                                            1.0));
}

// On random sets (and on a grid, the degenerate case of enum's commands) the exact radius is at
// least the largest distance over a 40,962-point net of the sphere, and at most that plus the
// net's own covering radius (the distance to the set is 1-Lipschitz).
TEST(SphereCovering, BracketedByADenseNet) {
  const geom::Icosphere net = geom::icosphere(6);
  double net_radius = 0.0;  // the net's covering radius of the unit sphere, bounded per triangle
  for (const auto& t : net.triangles) {
    const Eigen::Vector3d a = net.vertices[t[0]], b = net.vertices[t[1]], c = net.vertices[t[2]];
    net_radius = std::max({net_radius, (a - b).norm(), (b - c).norm(), (c - a).norm()});
  }
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  std::vector<std::vector<Eigen::Vector3d>> sets;
  for (int n : {5, 12, 40, 200}) {
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < n; ++i) points.emplace_back(normal(rng), normal(rng), normal(rng));
    sets.push_back(points);
  }
  std::vector<Eigen::Vector3d> grid;
  for (int x = -3; x <= 3; ++x) {
    for (int y = -3; y <= 3; ++y) {
      for (int z = -2; z <= 2; ++z) grid.emplace_back(0.4 * x, 0.4 * y, 0.3 * z);
    }
  }
  sets.push_back(grid);
  for (std::size_t k = 0; k < sets.size(); ++k) {
    for (double r : {0.3, 1.0, 1.9}) {
      SCOPED_TRACE(std::to_string(k) + " r " + std::to_string(r));
      double lower = 0.0;
      for (const Eigen::Vector3d& u : net.vertices) {
        lower = std::max(lower, NearestDistance(sets[k], r * u));
      }
      const std::optional<double> exact = geom::sphere_covering_radius(sets[k], r);
      ASSERT_TRUE(exact);
      EXPECT_GE(*exact, lower * (1.0 - 1e-12));
      EXPECT_LE(*exact, lower + r * net_radius);
    }
  }
}

}  // namespace
}  // namespace thrustspace::testing
