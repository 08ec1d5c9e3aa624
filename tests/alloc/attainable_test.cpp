#include "alloc/attainable.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <map>
#include <random>

#include "alloc/compare.h"
#include "geom/halfspace_volume.h"
#include "geom/layout_json.h"
#include "tests/layout_support.h"
#include "tests/test_support.h"

namespace thrustspace::alloc {
namespace {

struct Reaches {
  geom::AttainableSet ams;
  std::map<std::string, AllocatorReach> by_name;
};

Reaches All(const geom::Layout& layout, int samples) {
  Reaches out;
  geom::AttainableSetOptions options;
  options.vertices = false;
  out.ams = geom::attainable_set(layout, options);
  const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
  for (const char* name : {"pinv", "rpi", "direct", "lp", "qp"}) {
    out.by_name[name] = allocator_reach(name, problem, out.ams, samples);
  }
  return out;
}

// Three two-sided thrusters, torque columns (1,0,0), (0,1,0) and (0,0,0.01) [m], bounds [-1, 1] N:
// the AMS is the box 2 x 2 x 0.02 N·m, arms 100:1 (issue 18).
geom::Layout IllConditioned() {
  geom::Layout l;
  l.source = "ill-conditioned";
  const Eigen::Vector3d arms[] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 0.01}};
  for (int i = 0; i < 3; ++i) {
    geom::Thruster t;
    t.id = std::to_string(i + 1);
    t.torque_arm_m = arms[i];
    t.min_thrust_N = -1;
    t.max_thrust_N = 1;
    l.thrusters.push_back(t);
  }
  return l;
}

// A demand reproduced to 1e-9 of its size, with status exact.
void ExpectReproduced(const Allocator& allocator, const Eigen::VectorXd& m,
                      const std::string& what) {
  const Allocation a = allocator.allocate(m);
  EXPECT_EQ(a.status, AllocationStatus::kExact) << what << " " << m.transpose() << ": " << a.why;
  EXPECT_LE(a.residual.norm(), 1e-9 * std::max(m.norm(), 1e-300)) << what << " " << m.transpose();
}

TEST(AllocatorReach, LpDirectAndQpReproduceEveryAmsVertexAndRandomFacetPoints) {
  // The proof behind "exact (= AMS)", per layout: the AMS's vertices and points spread over
  // every facet (random convex combinations of its polygon) are reproduced to 1e-9.
  std::vector<geom::Layout> layouts = {IllConditioned()};
  for (const char* file : {"ghobadi2020-config1.json", "ghobadi2020-config2.json",
                           "ghobadi2020-config3.json", "spheres.json", "example-bus.json"}) {
    layouts.push_back(thrustspace::testing::LoadLayout(file));
  }
  std::mt19937 rng(18);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const geom::Layout& layout : layouts) {
    SCOPED_TRACE(layout.source);
    const geom::AttainableSet ams = geom::attainable_set(layout, {});
    const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
    for (const char* name : {"lp", "direct", "qp"}) {
      const std::unique_ptr<Allocator> allocator = make_allocator(name, problem);
      EXPECT_EQ(allocator_reach(name, problem, ams).method, "exact (= AMS)");
      for (int v = 0; v < ams.vertices.cols(); ++v) {
        ExpectReproduced(*allocator, ams.vertices.col(v), std::string(name) + " vertex");
      }
      for (const geom::AttainableFacet& f : ams.facets) {
        Eigen::Vector3d point = Eigen::Vector3d::Zero();
        double total = 0.0;
        for (int v : f.vertices) {
          const double w = unit(rng);
          point += w * ams.vertices.col(v);
          total += w;
        }
        ExpectReproduced(*allocator, point / total, std::string(name) + " facet point");
      }
    }
  }
}

// A jet stuck on (compare_allocators' stuck_on): each allocator commands the others and is given
// the demand minus the stuck torque. lp, direct and qp reproduce every vertex of the shifted AMS;
// pinv reaches its moved polytope (a ball of its radius inside, a point just past its nearest
// face outside) with the volume of the others' own pinv reach; rpi's bracket is proven.
TEST(AllocatorReach, WithAStuckJetEachAllocatorReachesItsShiftedSet) {
  std::mt19937 rng(4);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (const char* file : {"ghobadi2020-config1.json", "ghobadi2020-config3.json"}) {
    SCOPED_TRACE(file);
    const geom::Layout layout = thrustspace::testing::LoadLayout(file);
    const std::vector<int> stuck = {2};
    const AllocatorComparison c =
        compare_allocators(layout, geom::Space::kTorque, {}, 400, std::nullopt, stuck);
    geom::AttainableSetOptions shifted;
    shifted.stuck_on = stuck;
    const geom::AttainableSet ams = geom::attainable_set(layout, shifted);
    EXPECT_EQ(c.ams.inscribed_radius, ams.inscribed_radius);
    ASSERT_GT(ams.inscribed_radius, 0.0);
    const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque, stuck);
    const AllocatorComparison own = compare_allocators(layout, geom::Space::kTorque, stuck, 400);
    for (const AllocatorComparisonRow& row : c.rows) {
      SCOPED_TRACE(row.name);
      ASSERT_TRUE(row.reach) << row.skipped;
      const AllocatorReach& r = *row.reach;
      if (row.name == "enum") {
        EXPECT_EQ(r.method, "finite set");
        continue;
      }
      const std::unique_ptr<Allocator> allocator =
          with_stuck_on(make_allocator(row.name, problem), problem, stuck);
      if (r.method == "exact (= AMS)") {
        EXPECT_EQ(r.inscribed_radius, ams.inscribed_radius);
        for (int v = 0; v < ams.vertices.cols(); ++v) {
          ExpectReproduced(*allocator, ams.vertices.col(v), "shifted vertex");
        }
        continue;
      }
      // Volumes do not move with the shift.
      const AllocatorReach& unshifted = *own.rows[&row - &c.rows[0]].reach;
      EXPECT_NEAR(r.volume, unshifted.volume, 1e-9 * ams.volume);
      EXPECT_LE(r.inscribed_radius, r.inscribed_radius_upper);
      EXPECT_LE(r.inscribed_radius_upper, ams.inscribed_radius);
      for (int k = 0; k < 300 && r.inscribed_radius > 0.0; ++k) {
        const Eigen::Vector3d d =
            Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
        ExpectReproduced(*allocator, 0.999 * r.inscribed_radius * d, "inside the proven ball");
      }
      if (row.name == "pinv") {
        EXPECT_EQ(r.method, "exact");
        auto h = pinv_halfspaces(problem);
        ASSERT_TRUE(h);
        h->second += h->first * stuck_share(problem, stuck);
        Eigen::Index nearest = 0;
        (h->second.array() / h->first.rowwise().norm().array()).minCoeff(&nearest);
        const Eigen::Vector3d normal_out = h->first.row(nearest).normalized();
        EXPECT_NE(allocator->allocate(1.001 * r.inscribed_radius * normal_out).status,
                  AllocationStatus::kExact);
      }
    }
  }
}

TEST(AllocatorReach, QpIsTheExactMinimumNormSolutionOnIllConditionedArms) {
  // Issue 18: qp answered 0.49999967 N, "saturated", where 0.5 N is exact.
  const AllocationProblem problem = allocation_problem(IllConditioned(), geom::Space::kTorque);
  const Allocation a = make_allocator("qp", problem)->allocate(Eigen::Vector3d(0, 0, 0.005));
  EXPECT_EQ(a.status, AllocationStatus::kExact);
  EXPECT_NEAR(a.thrust_N[2], 0.5, 1e-15);
  // Arms 1000:1, and five random two-sided layouts: where B+ M is within the bounds, qp is B+ M
  // (minimum norm). (One-sided layouts: tests/alloc/box_qp_test.cpp, against CGAL's exact QP.)
  geom::Layout wide = IllConditioned();
  wide.thrusters[2].torque_arm_m = Eigen::Vector3d(0, 0, 0.001);
  std::vector<geom::Layout> layouts = {wide};
  std::mt19937 shapes(7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int k = 0; k < 5; ++k) {
    geom::Layout l = IllConditioned();
    l.source = "random two-sided " + std::to_string(k);
    for (int i = 0; i < 5; ++i) {
      geom::Thruster t = l.thrusters[0];
      t.id = std::to_string(10 + i);
      l.thrusters.push_back(t);
    }
    for (geom::Thruster& t : l.thrusters) {
      t.torque_arm_m = Eigen::Vector3d(gauss(shapes), gauss(shapes), 0.001 * gauss(shapes));
    }
    layouts.push_back(l);
  }
  for (const geom::Layout& layout : layouts) {
    SCOPED_TRACE(layout.source);
    const AllocationProblem p = allocation_problem(layout, geom::Space::kTorque);
    const Eigen::MatrixXd pinv = p.columns.completeOrthogonalDecomposition().pseudoInverse();
    std::mt19937 rng(5);
    std::normal_distribution<double> normal(0.0, 1.0);
    int inside = 0;
    for (int k = 0; k < 200; ++k) {
      Eigen::VectorXd t(p.thrusters());
      for (int i = 0; i < t.size(); ++i) {
        const double f = 0.3 + 0.4 * std::abs(std::tanh(normal(rng)));
        t[i] = p.min_thrust_N[i] + (p.max_thrust_N[i] - p.min_thrust_N[i]) * f;
      }
      const Eigen::VectorXd demand = p.columns * t;
      const Eigen::VectorXd least = pinv * demand;
      const bool within = ((least - p.min_thrust_N).array() > 0).all() &&
                          ((p.max_thrust_N - least).array() > 0).all();
      if (!within) continue;
      ++inside;
      const Allocation q = make_allocator("qp", p)->allocate(demand);
      EXPECT_EQ(q.status, AllocationStatus::kExact);
      EXPECT_LE((q.thrust_N - least).norm(), 1e-9 * least.norm()) << demand.transpose();
    }
    EXPECT_GT(inside, 20);
  }
}

TEST(AllocatorReach, PinvIsExactAndTheSmallestForCoupledLayouts) {
  // Configurations 2 and 3 couple the axes: pinv reaches only part of the AMS. Configuration 1
  // has one channel per direction, where B+ M plus the all-ones null vector is the minimum-fuel
  // solution itself: pinv reaches the whole cube (computed, ratio 1).
  const std::map<std::string, double> expected_ratio = {{"ghobadi2020-config1.json", 1.0},
                                                        {"ghobadi2020-config2.json", 2.0 / 3.0},
                                                        {"ghobadi2020-config3.json", 0.5291}};
  for (const auto& [file, ratio] : expected_ratio) {
    SCOPED_TRACE(file);
    const Reaches r = All(thrustspace::testing::LoadLayout(file), 600);
    const AllocatorReach& pinv = r.by_name.at("pinv");
    EXPECT_EQ(pinv.method, "exact");
    EXPECT_NEAR(pinv.volume_ratio, ratio, 1e-4);
    for (const auto& [name, reach] : r.by_name) {
      EXPECT_LE(reach.volume_ratio, reach.volume_ratio_upper) << name;
      EXPECT_LE(reach.volume_ratio_upper, 1.0) << name;
      EXPECT_LE(reach.inscribed_radius, reach.inscribed_radius_upper) << name;
      EXPECT_LE(reach.inscribed_radius_upper, r.ams.inscribed_radius) << name;
      if (name == "rpi") continue;  // rpi clamps instead of lifting by N: not comparable
      EXPECT_LE(pinv.volume, reach.volume_upper + 1e-9 * r.ams.volume) << name;
    }
    if (ratio < 1.0) {
      EXPECT_LT(pinv.volume, 0.9 * r.ams.volume);
    }
  }
}

// Every allocator's reported set against 10,000 demands uniform in the AMS (rejection in its
// bounding box): the share met lies within the proven bracket (four standard deviations of the
// binomial count), and for exact sets the polytope decides each demand.
TEST(AllocatorReach, RandomDemandsFallWithinEveryReportedSet) {
  for (const char* file :
       {"ghobadi2020-config2.json", "ghobadi2020-config3.json", "spheres.json"}) {
    SCOPED_TRACE(file);
    const geom::Layout layout = thrustspace::testing::LoadLayout(file);
    const geom::AttainableSet ams = geom::attainable_set(layout, {});
    const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
    const Eigen::Vector3d low = ams.vertices.rowwise().minCoeff(),
                          high = ams.vertices.rowwise().maxCoeff();
    std::mt19937 rng(10000);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Eigen::Vector3d> demands;
    while (demands.size() < 10000) {
      Eigen::Vector3d x;
      for (int r = 0; r < 3; ++r) x[r] = low[r] + (high[r] - low[r]) * unit(rng);
      bool inside = true;
      for (const geom::AttainableFacet& f : ams.facets) {
        inside = inside && f.normal.dot(x) < f.offset;
      }
      if (inside) demands.push_back(x);
    }
    for (const char* name : {"pinv", "rpi", "direct", "lp", "qp"}) {
      const AllocatorReach reach = allocator_reach(name, problem, ams);
      const std::unique_ptr<Allocator> allocator = make_allocator(name, problem);
      int met = 0;
      for (const Eigen::Vector3d& m : demands) {
        met += allocator->allocate(m).status == AllocationStatus::kExact;
        if (m.norm() < reach.inscribed_radius * (1 - 1e-9)) {
          EXPECT_EQ(allocator->allocate(m).status, AllocationStatus::kExact) << name;
        }
      }
      const double n = static_cast<double>(demands.size());
      const double share = met / n;
      const double sigma = std::sqrt(std::max(share * (1 - share), 1.0 / n) / n);
      SCOPED_TRACE(name);
      EXPECT_GE(share, reach.volume_ratio - 4 * sigma);
      EXPECT_LE(share, reach.volume_ratio_upper + 4 * sigma);
      if (reach.method == "exact (= AMS)") {
        EXPECT_EQ(met, static_cast<int>(demands.size()));
      }
    }
  }
}

// A coupled 6-D layout: 14 one-sided jets at seeded random points of a 1 m cube's surface,
// pointing in random directions, redrawn until they positively span the wrench space.
geom::Layout CoupledWrenchLayout() {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (;;) {
    geom::Layout l;
    l.source = "coupled-wrench";
    for (int i = 0; i < 14; ++i) {
      geom::Thruster t;
      t.id = std::to_string(i + 1);
      Eigen::Vector3d r(unit(rng), unit(rng), unit(rng));
      r[i % 3] = i % 2 ? 0.5 : -0.5;
      t.r_TB_B_m = r;
      t.u_T_B = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      t.max_thrust_N = 1.0;
      l.thrusters.push_back(t);
    }
    geom::AttainableSetOptions o;
    o.space = geom::Space::kWrench;
    if (geom::attainable_set(l, o).origin_interior) return l;
  }
}

// Uniform demands in the AMS's bounding box: the share pinv (or rpi) meets, times the box's
// volume, estimates its reach's volume independently of the polytopes (a binomial count).
struct VolumeEstimate {
  double volume = 0.0, sigma = 0.0;
};
VolumeEstimate EstimateReach(const Allocator& allocator, const AllocationProblem& p, int n) {
  const int d = p.dimension();
  Eigen::VectorXd low = Eigen::VectorXd::Zero(d), high = Eigen::VectorXd::Zero(d);
  for (int k = 0; k < p.thrusters(); ++k) {
    for (int r = 0; r < d; ++r) {
      const double a = p.columns(r, k) * p.min_thrust_N[k], b = p.columns(r, k) * p.max_thrust_N[k];
      low[r] += std::min(a, b);
      high[r] += std::max(a, b);
    }
  }
  std::mt19937_64 rng(66);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int met = 0;
  Eigen::VectorXd x(d);
  for (int i = 0; i < n; ++i) {
    for (int r = 0; r < d; ++r) x[r] = low[r] + (high[r] - low[r]) * unit(rng);
    met += allocator.allocate(x).status == AllocationStatus::kExact;
  }
  const double box = (high - low).prod();
  const double share = static_cast<double>(met) / n;
  return {box * share, box * std::sqrt(std::max(share * (1 - share), 1.0 / n) / n)};
}

TEST(AllocatorReach, PinvAndRpiInTheWrenchSpaceAreSixDimensionalPolytopeVolumes) {
  // SPHERES: pinv's polytope is the whole AMS, its volume from its 144 half-spaces equal to the
  // zonotope's determinant formula (two independent computations); rpi's patterns fill it.
  {
    const geom::Layout layout = thrustspace::testing::LoadLayout("spheres.json");
    geom::AttainableSetOptions o;
    o.space = geom::Space::kWrench;
    const geom::AttainableSet ams = geom::attainable_set(layout, o);
    const AllocationProblem problem = allocation_problem(layout, geom::Space::kWrench);
    const AllocatorReach pinv = allocator_reach("pinv", problem, ams);
    EXPECT_EQ(pinv.method, "exact");
    EXPECT_NEAR(pinv.volume, ams.volume, 1e-9 * ams.volume);
    const AllocatorReach rpi = allocator_reach("rpi", problem, ams);
    EXPECT_EQ(rpi.method, "exact");
    EXPECT_NEAR(rpi.volume, ams.volume, 1e-9 * ams.volume);
    EXPECT_EQ(rpi.inscribed_radius, ams.inscribed_radius);
  }
  // A coupled layout, where pinv reaches a part: its exact volume against a Monte Carlo count of
  // the demands pinv meets; rpi's proven bracket holds the count too.
  const geom::Layout layout = CoupledWrenchLayout();
  geom::AttainableSetOptions o;
  o.space = geom::Space::kWrench;
  const geom::AttainableSet ams = geom::attainable_set(layout, o);
  const AllocationProblem problem = allocation_problem(layout, geom::Space::kWrench);
#ifdef THRUSTSPACE_SANITIZED
  GTEST_SKIP() << "the coupled layout's 6-D pinv volume takes ~12 s in Release";
#endif
  const int n = 100000;
  const AllocatorReach pinv = allocator_reach("pinv", problem, ams);
  EXPECT_EQ(pinv.method, "exact");
  EXPECT_GT(pinv.volume, 0.0);
  EXPECT_LT(pinv.volume, 0.9 * ams.volume);
  const VolumeEstimate p = EstimateReach(*make_allocator("pinv", problem), problem, n);
  std::printf("coupled 6-D: AMS %.6g, pinv exact %.6g, estimate %.6g +- %.2g\n", ams.volume,
              pinv.volume, p.volume, p.sigma);
  EXPECT_NEAR(pinv.volume, p.volume, 4 * p.sigma);
  const AllocatorReach rpi = allocator_reach("rpi", problem, ams);
  const VolumeEstimate r = EstimateReach(*make_allocator("rpi", problem), problem, n);
  std::printf("coupled 6-D: rpi %s [%.6g, %.6g] (%d patterns), estimate %.6g +- %.2g\n",
              rpi.method.c_str(), rpi.volume, rpi.volume_upper, rpi.pieces, r.volume, r.sigma);
  EXPECT_GT(rpi.volume, 0.0);
  EXPECT_LE(rpi.volume, r.volume + 4 * r.sigma);
  EXPECT_GE(rpi.volume_upper, r.volume - 4 * r.sigma);
}

TEST(AllocatorReach, RpiIsBracketedByTheSaturationPatternsItFindsOnConfig3) {
  const geom::Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  const geom::AttainableSet ams = geom::attainable_set(layout, {});
  const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
  const AllocatorReach rpi = allocator_reach("rpi", problem, ams, 2000);
  std::printf("rpi on config 3: %s, %d patterns, volume [%.9g, %.9g], radius [%.9g, %.9g]\n",
              rpi.method.c_str(), rpi.pieces, rpi.volume, rpi.volume_upper, rpi.inscribed_radius,
              rpi.inscribed_radius_upper);
  EXPECT_GT(rpi.pieces, 1);
  EXPECT_LE(rpi.volume_upper - rpi.volume, 0.05 * ams.volume);
  // The radius's lower bound from the reached lower-saturation cones filling every direction at
  // the origin (one-sided jets): 0.502 of 0.923; every demand inside that ball is met.
  EXPECT_GT(rpi.inscribed_radius, 0.5);
  EXPECT_LE(rpi.inscribed_radius, rpi.inscribed_radius_upper);
  {
    const std::unique_ptr<Allocator> allocator = make_allocator("rpi", problem);
    std::mt19937 rng(502);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int k = 0; k < 5000; ++k) {
      const Eigen::Vector3d m = (1.0 - 1e-9) * rpi.inscribed_radius *
                                Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      EXPECT_EQ(allocator->allocate(m).status, AllocationStatus::kExact) << m.transpose();
    }
  }
  // More demands can only find more patterns: the bracket tightens or stays.
#ifdef THRUSTSPACE_SANITIZED
  const int more_samples = 3000;  // each demand is traced and allocated: ten times slower here
#else
  const int more_samples = 8000;
#endif
  const AllocatorReach more = allocator_reach("rpi", problem, ams, more_samples);
  EXPECT_GE(more.volume, rpi.volume - 1e-9 * ams.volume);
  EXPECT_LE(more.volume_upper, rpi.volume_upper + 1e-9 * ams.volume);
}

TEST(AllocatorReach, RpiRadiusIsProvenZeroWhereLowerBoundSaturationsAloneFail) {
  // One-sided thrusters (every lower bound 0): below the upper bounds rpi is positively
  // homogeneous, so a demand it misses with lower-bound saturations only is missed all the way
  // down its ray. Config 3 after two failures has such subsets: radius exactly 0 (lower = upper),
  // and the misses found along random directions persist at 1e-3 and 1e-6 of their size.
  const geom::Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  std::mt19937 rng(8);
  std::normal_distribution<double> normal(0.0, 1.0);
  int zero = 0, rays = 0;
  for (int a = 0; a < layout.size(); ++a) {
    for (int b = a + 1; b < layout.size(); ++b) {
      geom::AttainableSetOptions options;
      options.failed = {a, b};
      const geom::AttainableSet ams = geom::attainable_set(layout, options);
      if (!ams.origin_interior) continue;
      const AllocationProblem problem =
          allocation_problem(layout, geom::Space::kTorque, options.failed);
      const AllocatorReach rpi = allocator_reach("rpi", problem, ams, 200);
      EXPECT_LE(rpi.inscribed_radius, rpi.inscribed_radius_upper);
      if (rpi.inscribed_radius_upper > 0.0) continue;
      ++zero;
      EXPECT_EQ(rpi.inscribed_radius, 0.0);
      const std::unique_ptr<Allocator> allocator = make_allocator("rpi", problem);
      for (int k = 0; k < 300; ++k) {
        const Eigen::Vector3d m =
            0.5 * ams.inscribed_radius *
            Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
        if (allocator->allocate(m).status == AllocationStatus::kExact) continue;
        ++rays;
        EXPECT_NE(allocator->allocate(1e-3 * m).status, AllocationStatus::kExact);
        EXPECT_NE(allocator->allocate(1e-6 * m).status, AllocationStatus::kExact);
      }
    }
  }
  EXPECT_GT(zero, 0);
  EXPECT_GT(rays, 0);
}

TEST(AllocatorReach, EnumCoveringRadiusOfASphereIsExactOnSpheres) {
  // Paper 2's enum on SPHERES' torques (three blocks of 1681 commands): its reach is a finite set,
  // measured by how far a demand on the sphere can be from the nearest command.
  const geom::Layout layout = thrustspace::testing::LoadLayout("spheres.json");
  const geom::AttainableSet ams = geom::attainable_set(layout, {});
  const double radius = 0.5 * ams.inscribed_radius;
  const AllocatorComparison c = compare_allocators(layout, geom::Space::kTorque, {}, 50, radius);
  const AllocatorComparisonRow& row = c.rows.back();
  ASSERT_EQ(row.name, "enum");
  ASSERT_TRUE(row.reach) << row.skipped;
  EXPECT_TRUE(row.skipped.empty()) << row.skipped;
  const AllocatorReach& e = *row.reach;
  EXPECT_EQ(e.method, "finite set");
  EXPECT_GT(e.covering_radius, 0.0);
  EXPECT_LE(e.covering_radius, e.covering_radius_upper);
  EXPECT_LT(e.covering_radius_upper, radius);  // the net is fine enough to say something
  // Exact (issue 18 item 5): the commands near the sphere are few enough for the Delaunay path, and
  // the value lies in the net's bracket (checked inside too).
  EXPECT_TRUE(e.covering_exact);
  EXPECT_EQ(e.covering_radius, e.covering_radius_upper);
  // No demand on the sphere is farther than the upper bound from enum's nearest command.
  const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
  const std::unique_ptr<Allocator> enumeration = make_allocator("enum", problem);
  std::mt19937 rng(6);
  std::normal_distribution<double> normal(0.0, 1.0);
  double farthest = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d u =
        Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized() * radius;
    const double residual = enumeration->allocate(u).residual.norm();
    EXPECT_LE(residual, e.covering_radius_upper * (1 + 1e-12));
    farthest = std::max(farthest, residual);
  }
  std::printf("enum covering radius of the %.6g sphere: [%.6g, %.6g]; 3000 random demands: %.6g\n",
              radius, e.covering_radius, e.covering_radius_upper, farthest);
  // A sphere beyond the set: far more commands lie near it than the exact path takes; the net's
  // proven bracket stays.
  const AllocatorComparison wide =
      compare_allocators(layout, geom::Space::kTorque, {}, 50, 4.0 * ams.inscribed_radius);
  const AllocatorReach& w = *wide.rows.back().reach;
  EXPECT_FALSE(w.covering_exact);
  EXPECT_LT(w.covering_radius, w.covering_radius_upper);
}

// Paper 1's configurations: enum's search (2e5 commands on config 1, 3.8e10 on config 3) is too
// large to allocate at every net point, and its commands near the sphere are built instead: the
// exact covering radius. No demand on the sphere is farther from enum's own nearest command
// (the allocator's exhaustive search, Euclidean weights), and some come close to it.
TEST(AllocatorReach, EnumCoveringRadiusIsExactOnPaperOnesLayouts) {
  for (const char* name : {"ghobadi2020-config1.json", "ghobadi2020-config3.json"}) {
    SCOPED_TRACE(name);
    const geom::Layout layout = thrustspace::testing::LoadLayout(name);
    const AllocatorComparison c = compare_allocators(layout, geom::Space::kTorque, {}, 50, 0.1);
    const AllocatorComparisonRow& row = c.rows.back();
    ASSERT_EQ(row.name, "enum");
    ASSERT_TRUE(row.reach);
    EXPECT_TRUE(row.skipped.empty()) << row.skipped;
    ASSERT_TRUE(row.reach->covering_exact);
    const double exact = row.reach->covering_radius;
    EXPECT_GT(exact, 0.0);
    if (std::string(name) != "ghobadi2020-config1.json") continue;  // config 3: 3.8e10 per demand
    AllocatorOptions options;
    options.enum_max_combinations = 1e6;
    const std::unique_ptr<Allocator> enumeration =
        make_allocator("enum", allocation_problem(layout, geom::Space::kTorque), options);
    std::mt19937 rng(9);
    std::normal_distribution<double> normal;
    double farthest = 0.0;
    for (int k = 0; k < 200; ++k) {
      const Eigen::Vector3d u =
          0.1 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      farthest = std::max(farthest, enumeration->allocate(u).residual.norm());
    }
    EXPECT_LE(farthest, exact * (1.0 + 1e-9));
    EXPECT_GT(farthest, 0.5 * exact);
  }
}

TEST(AllocatorReach, NotPositivelySpanningReachesNothing) {
  const geom::Layout config2 = thrustspace::testing::LoadLayout("ghobadi2020-config2.json");
  geom::AttainableSetOptions options;
  options.failed = {config2.index_of("1"), config2.index_of("8")};
  const geom::AttainableSet ams = geom::attainable_set(config2, options);
  const AllocationProblem problem =
      allocation_problem(config2, geom::Space::kTorque, options.failed);
  EXPECT_EQ(allocator_reach("lp", problem, ams, 50).volume, 0.0);
}

// The comparison (alloc/compare.h): one row per allocator, in allocator_names() order, against
// the exact set; each row is what allocator_reach gives alone; a row that cannot apply says why in
// the library's words, naming no option.
TEST(CompareAllocators, OneRowPerAllocatorAgainstTheExactSet) {
  const geom::Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  const AllocatorComparison c = compare_allocators(layout, geom::Space::kTorque, {}, 100);
  EXPECT_EQ(c.ams.volume, geom::attainable_set(layout, {}).volume);
  ASSERT_EQ(c.rows.size(), allocator_names().size());
  const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    EXPECT_EQ(c.rows[k].name, allocator_names()[k]);
    if (c.rows[k].name == "enum" || !c.rows[k].reach) continue;
    EXPECT_EQ(c.rows[k].reach->volume_upper,
              allocator_reach(c.rows[k].name, problem, c.ams, 100).volume_upper)
        << c.rows[k].name;
  }
  // 24 independent thrusters: more enumeration commands than a comparison searches.
  std::vector<Eigen::Vector3d> columns;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  geom::Layout many;
  many.source = "many";
  for (int i = 0; i < 24; ++i) {
    geom::Thruster t;
    t.id = std::to_string(i + 1);
    t.torque_arm_m = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    t.max_thrust_N = 1;
    many.thrusters.push_back(t);
  }
  // 24 thrusters: enum's finitely many commands reach a set of zero volume, said so (no cap).
  const AllocatorComparison big = compare_allocators(many, geom::Space::kTorque, {}, 8);
  for (const AllocatorComparisonRow& row : big.rows) {
    if (row.name != "enum") continue;
    ASSERT_TRUE(row.reach);
    EXPECT_EQ(row.reach->method, "finite set");
    EXPECT_EQ(row.reach->volume, 0.0);
  }
}

// The failure sweep is the comparison on each subset, at unit thrust: its worst ratio per size is
// the smallest of compare_allocators over the subsets of that size (computed here one by one),
// and the required thrust is the sphere over the smallest radius.
TEST(CompareUnderFailures, IsTheComparisonOnEachSubset) {
  const geom::Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  std::size_t calls = 0, total = 0;
  const FailureSweep sweep = compare_under_failures(layout, geom::Space::kTorque, {}, 1, 1, 16,
                                                    [&](std::size_t done, std::size_t all) {
                                                      EXPECT_EQ(done, ++calls);
                                                      total = all;
                                                    });
  EXPECT_EQ(calls, 9u);  // none failed, then the 8 single failures
  EXPECT_EQ(total, 9u);
  EXPECT_EQ(sweep.worst.count(0), 1u);
  const geom::Layout unit = geom::unit_thrust_layout(layout);
  std::map<std::string, double> smallest_ratio, smallest_radius;
  for (int i = 0; i < layout.size(); ++i) {
    for (const AllocatorComparisonRow& row :
         compare_allocators(unit, geom::Space::kTorque, {i}, 16).rows) {
      if (!row.reach) continue;
      auto [it, fresh] = smallest_ratio.emplace(row.name, row.reach->volume_ratio);
      if (!fresh) it->second = std::min(it->second, row.reach->volume_ratio);
      if (row.reach->method == "finite set") continue;
      auto [r, first] = smallest_radius.emplace(row.name, row.reach->inscribed_radius);
      if (!first) r->second = std::min(r->second, row.reach->inscribed_radius);
    }
  }
  ASSERT_EQ(sweep.worst.count(1), 1u);
  for (const auto& [name, ratio] : smallest_ratio) {
    EXPECT_EQ(sweep.worst.at(1).at(name).ratio.lower, ratio) << name;
  }
  EXPECT_EQ(sweep.smallest_radius.count("enum"), 0u);
  for (const auto& [name, radius] : smallest_radius) {
    EXPECT_EQ(sweep.smallest_radius.at(name).lower, radius) << name;
  }
  // pinv and lp are exact in 3-D: a point value, sphere / radius.
  const Bracket lp = sweep.smallest_radius.at("lp");
  EXPECT_TRUE(lp.exact());
  EXPECT_EQ(required_thrust(0.5, lp).upper, 0.5 / lp.lower);
  EXPECT_EQ(required_thrust(0.5, lp).lower, 0.5 / lp.lower);
  // A radius proven 0 needs infinite thrust; a bracket [0, r] proves only sphere / r.
  EXPECT_EQ(required_thrust(0.5, {0.0, 0.0}).upper, HUGE_VAL);
  EXPECT_EQ(required_thrust(0.5, {0.0, 0.25}).lower, 2.0);
  EXPECT_EQ(required_thrust(0.5, {0.0, 0.25}).upper, HUGE_VAL);
}

// pinv's exact polytope as the figure draws it (issue 19: it was a jagged 642-direction sample):
// the mesh's volume is the reported one, and pinv meets the demand just inside each of its
// vertices and not just outside.
TEST(PinvPolytope, TheDrawnMeshIsTheExactReach) {
  const geom::Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
  const auto h = pinv_halfspaces(problem);
  ASSERT_TRUE(h);
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  geom::halfspace_intersection_mesh(h->first, h->second, vertices, triangles);
  ASSERT_GE(vertices.size(), 4u);
  double six_volume = 0.0;
  for (const std::array<int, 3>& t : triangles) {
    six_volume += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
  }
  const geom::AttainableSet ams = geom::attainable_set(layout, {});
  const AllocatorReach reach = allocator_reach("pinv", problem, ams, 100);
  EXPECT_EQ(reach.method, "exact");
  EXPECT_NEAR(six_volume / 6.0, reach.volume, 1e-9 * reach.volume);
  const std::unique_ptr<Allocator> pinv = make_allocator("pinv", problem);
  for (const Eigen::Vector3d& v : vertices) {
    EXPECT_EQ(pinv->allocate(0.999 * v).status, AllocationStatus::kExact) << v.transpose();
    EXPECT_NE(pinv->allocate(1.001 * v).status, AllocationStatus::kExact) << v.transpose();
  }
}

}  // namespace
}  // namespace thrustspace::alloc
