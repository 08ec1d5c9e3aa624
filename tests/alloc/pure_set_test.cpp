// geom/pure_set.h against an independent LP per direction: the support of the exact slice in a
// direction c, max over its vertices of c . x, equals max c . (B_keep u) subject to
// B_zero u = 0 and u within its bounds (GLPK, double), for the reference layouts nominal and after
// each single failure.
#include "geom/pure_set.h"

#include <glpk.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "alloc/allocator.h"
#include "alloc/compare.h"
#include "geom/audit.h"
#include "geom/effectiveness.h"
#include "geom/halfspace_volume.h"
#include "geom/input_error.h"
#include "tests/layout_support.h"

namespace thrustspace::geom {
namespace {

// Loads the matrix, solves quietly and frees the problem: the optimum, or nullopt.
std::optional<double> Solve(glp_prob* lp, std::vector<int>& ia, std::vector<int>& ja,
                            std::vector<double>& ar) {
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  glp_simplex(lp, &parm);
  const int status = glp_get_status(lp);
  const double value = glp_get_obj_val(lp);
  glp_delete_prob(lp);
  if (status != GLP_OPT) return std::nullopt;
  return value;
}

// max c . (B_keep u) s.t. B_zero u = 0, min_i <= u_i <= max_i (failed: 0); nullopt if infeasible.
// `stuck`: held at max_thrust_N.
std::optional<double> LpSupport(const Layout& layout, PureKind kind, const std::vector<int>& failed,
                                const Eigen::Vector3d& c, const std::vector<int>& stuck = {}) {
  const Eigen::MatrixXd w = effectiveness_matrix(layout, Space::kWrench);
  const int keep = kind == PureKind::kTorque ? 3 : 0, zero = 3 - keep;
  const int n = layout.size();
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MAX);
  glp_add_rows(lp, 3);
  glp_add_cols(lp, n);
  for (int r = 0; r < 3; ++r) glp_set_row_bnds(lp, r + 1, GLP_FX, 0.0, 0.0);
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0.0};
  for (int i = 0; i < n; ++i) {
    const bool dead = std::find(failed.begin(), failed.end(), i) != failed.end();
    const bool held = std::find(stuck.begin(), stuck.end(), i) != stuck.end();
    const Thruster& t = layout.thrusters[i];
    if (held) {
      glp_set_col_bnds(lp, i + 1, GLP_FX, t.max_thrust_N, t.max_thrust_N);
    } else {
      glp_set_col_bnds(lp, i + 1, dead ? GLP_FX : GLP_DB, dead ? 0.0 : t.min_thrust_N,
                       dead ? 0.0 : t.max_thrust_N);
    }
    glp_set_obj_coef(lp, i + 1, c.dot(w.block<3, 1>(keep, i)));
    for (int r = 0; r < 3; ++r) {
      ia.push_back(r + 1);
      ja.push_back(i + 1);
      ar.push_back(w(zero + r, i));
    }
  }
  return Solve(lp, ia, ja, ar);
}

void CheckAgainstLp(const Layout& layout, PureKind kind, const std::vector<int>& failed) {
  PureSetOptions options;
  options.kind = kind;
  options.failed = failed;
  const PureSet s = pure_set(layout, options);
  ASSERT_NE(s.status, PureStatus::kEmpty);
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  double size = 0.0;
  for (int v = 0; v < s.vertices.cols(); ++v) size = std::max(size, s.vertices.col(v).norm());
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d c = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const std::optional<double> lp = LpSupport(layout, kind, failed, c);
    ASSERT_TRUE(lp);
    const double support = (c.transpose() * s.vertices).maxCoeff();
    EXPECT_NEAR(support, *lp, 1e-9 * size) << "direction " << c.transpose();
  }
  if (s.status == PureStatus::kFlat) {
    // Flat: the LP finds no width across the polygon's plane.
    EXPECT_EQ(s.dimension, 2);
    EXPECT_GT(s.measure, 0.0);
    const std::optional<double> up = LpSupport(layout, kind, failed, s.plane_normal);
    const std::optional<double> down = LpSupport(layout, kind, failed, -s.plane_normal);
    EXPECT_NEAR(*up + *down, 0.0, 1e-9 * size);
    return;
  }
  // Every facet is tight: the LP's support along its normal is its offset.
  for (int f = 0; f < s.facets; ++f) {
    const std::optional<double> lp = LpSupport(layout, kind, failed, s.facet_normals.col(f));
    ASSERT_TRUE(lp);
    EXPECT_NEAR(*lp, s.facet_offsets[f], 1e-9 * size);
  }
  // Each facet's polygon lies on its plane and has at least three vertices.
  ASSERT_EQ(s.facet_polygons.size(), static_cast<std::size_t>(s.facets));
  for (int f = 0; f < s.facets; ++f) {
    EXPECT_GE(s.facet_polygons[f].size(), 3u);
    for (int v : s.facet_polygons[f]) {
      EXPECT_NEAR(s.facet_normals.col(f).dot(s.vertices.col(v)), s.facet_offsets[f], 1e-12 * size);
    }
  }
  // The exact volume against the double half-space volume of its facets; the ball against them.
  EXPECT_NEAR(s.volume, halfspace_intersection_volume(s.facet_normals.transpose(), s.facet_offsets),
              1e-9 * s.volume);
  if (s.origin_interior) {
    EXPECT_NEAR(s.inscribed_radius, s.facet_offsets.minCoeff(), 1e-12 * size);
  }
}

TEST(PureSet, MatchesAnLpPerDirectionNominalAndAfterEachFailure) {
  for (const char* file : {"spheres.json", "example-bus-geometric.json"}) {
    const Layout layout = thrustspace::testing::LoadLayout(file);
    for (PureKind kind : {PureKind::kTorque, PureKind::kForce}) {
      SCOPED_TRACE(std::string(file) + " pure " + pure_kind_name(kind));
      CheckAgainstLp(layout, kind, {});
      for (int i = 0; i < layout.size(); ++i) {
        SCOPED_TRACE("failed " + layout.thrusters[i].id);
        const PureSet s = pure_set(layout, {kind, {i}, std::nullopt, PureMethod::kAuto});
        if (s.status != PureStatus::kEmpty && s.dimension >= 2) {
          CheckAgainstLp(layout, kind, {i});
        } else {
          // Not a polytope: empty exactly when the LP finds no zero-force command.
          const bool feasible = LpSupport(layout, kind, {i}, Eigen::Vector3d::UnitX()).has_value();
          EXPECT_EQ(s.status == PureStatus::kEmpty, !feasible) << pure_status_name(s.status);
        }
      }
    }
  }
}

// The two exact methods, facets of W and projection by LPs, give the same polytope (vertex for
// vertex, the same volume bits) on the full-rank layouts, nominal and after each single failure.
TEST(PureSet, FacetsAndProjectionAgree) {
  for (const char* file : {"spheres.json", "example-bus-geometric.json"}) {
    const Layout layout = thrustspace::testing::LoadLayout(file);
    if (pure_set(layout, {}).wrench_rank < 6) continue;
    for (PureKind kind : {PureKind::kTorque, PureKind::kForce}) {
      for (int i = -1; i < layout.size(); ++i) {
        SCOPED_TRACE(std::string(file) + " " + pure_kind_name(kind) + " failed " +
                     std::to_string(i));
        const std::vector<int> failed = i < 0 ? std::vector<int>{} : std::vector<int>{i};
        const PureSet a = pure_set(layout, {kind, failed, 0.01, PureMethod::kFacets});
        const PureSet b = pure_set(layout, {kind, failed, 0.01, PureMethod::kProjection});
        ASSERT_EQ(a.status, b.status);
        EXPECT_EQ(a.volume, b.volume);
        EXPECT_EQ(a.inscribed_radius, b.inscribed_radius);
        EXPECT_EQ(a.sphere_covered, b.sphere_covered);
        EXPECT_EQ(a.facets, b.facets);
        EXPECT_EQ(a.vertices.cols(), b.vertices.cols());
      }
    }
  }
}

// SPHERES: twelve thrusters in six opposed pairs; with all twelve, pure torque and pure force
// reach around the origin; one failure leaves the opposite pair's partner uncompensated.
TEST(PureSet, SpheresNominalValues) {
  const Layout layout = thrustspace::testing::LoadLayout("spheres.json");
  const PureSet torque = pure_set(layout, {PureKind::kTorque, {}, 1e-3});
  EXPECT_EQ(torque.wrench_rank, 6);
  EXPECT_TRUE(torque.origin_interior);
  EXPECT_GT(torque.inscribed_radius, 0.0);
  ASSERT_TRUE(torque.sphere_covered);
  EXPECT_EQ(*torque.sphere_covered, 1e-3 <= torque.inscribed_radius);
  std::printf("SPHERES pure torque: volume %.6g, radius %.6g, %d facets (W: %d); ", torque.volume,
              torque.inscribed_radius, torque.facets, torque.wrench_facets);
  const PureSet force = pure_set(layout, {PureKind::kForce, {}, std::nullopt});
  std::printf("pure force: volume %.6g, radius %.6g, %d facets\n", force.volume,
              force.inscribed_radius, force.facets);
  EXPECT_TRUE(force.origin_interior);
}

// Degenerate layouts are first-class: a slice that is a point, one that is empty, and a wrench
// set that is flat, each named as such (no crash, no volume).
TEST(PureSet, DegenerateSlicesAreNamed) {
  Layout lander;
  lander.source = "lander";
  // Six jets, all with a +z force component, at distinct positions (wrench rank 6): zero net
  // force needs every jet off, so pure torque is the single point 0.
  const double p[6][3] = {{1, 0, 0},  {-1, 0, 0},    {0, 1, 0},
                          {0, -1, 0}, {0.5, 0.5, 1}, {-0.5, 0.3, -1}};
  const double d[6][3] = {{0.3, 0, 1},  {0, 0.3, 1},   {-0.3, 0, 1},
                          {0, -0.3, 1}, {0.2, 0.2, 1}, {-0.2, 0.1, 1}};
  for (int i = 0; i < 6; ++i) {
    Thruster t;
    t.id = std::to_string(i + 1);
    t.r_TB_B_m = Eigen::Vector3d(p[i][0], p[i][1], p[i][2]);
    t.u_T_B = Eigen::Vector3d(d[i][0], d[i][1], d[i][2]).normalized();
    t.max_thrust_N = 1.0;
    lander.thrusters.push_back(t);
  }
  const PureSet point = pure_set(lander, {PureKind::kTorque, {}, 0.1});
  EXPECT_EQ(point.wrench_rank, 6);
  EXPECT_EQ(point.status, PureStatus::kFlat);
  EXPECT_EQ(point.volume, 0.0);
  EXPECT_EQ(point.sphere_covered, std::optional<bool>(false));
  // The same jets with a minimum thrust: no command gives zero force at all.
  Layout idling = lander;
  for (Thruster& t : idling.thrusters) t.min_thrust_N = 0.1;
  EXPECT_EQ(pure_set(idling, {PureKind::kTorque, {}, std::nullopt}).status, PureStatus::kEmpty);
  // Three jets: the wrench set has rank 3 < 6, so the slice comes by projection: still a point.
  Layout three = lander;
  three.thrusters.resize(3);
  const PureSet flat_w = pure_set(three, {PureKind::kTorque, {}, std::nullopt});
  EXPECT_EQ(flat_w.wrench_rank, 3);
  EXPECT_EQ(flat_w.method, PureMethod::kProjection);
  EXPECT_EQ(flat_w.status, PureStatus::kFlat);
  EXPECT_THROW(pure_set(three, {PureKind::kTorque, {}, std::nullopt, PureMethod::kFacets}),
               InputError);
  // Both methods agree where both apply (the lander's point; the idle jets' empty set).
  EXPECT_EQ(pure_set(lander, {PureKind::kTorque, {}, 0.1, PureMethod::kProjection}).status,
            PureStatus::kFlat);
  EXPECT_EQ(pure_set(idling, {PureKind::kTorque, {}, std::nullopt, PureMethod::kProjection}).status,
            PureStatus::kEmpty);
  // A torque-only layout has no force to hold at zero: the library names what is missing.
  Layout matrix;
  matrix.source = "matrix.json";
  for (int i = 0; i < 6; ++i) {
    Thruster t;
    t.id = std::to_string(i + 1);
    t.torque_arm_m = Eigen::Vector3d::Unit(i % 3) * (i < 3 ? 1.0 : -1.0);
    t.max_thrust_N = 1.0;
    matrix.thrusters.push_back(t);
  }
  EXPECT_THROW(pure_set(matrix, {}), InputError);
  EXPECT_THROW(pure_set(lander, {PureKind::kTorque, {}, -1.0}), InputError);
}

// The failure audit of pure sets: each row is the subsets' own pure_set, and the required thrust
// it gives covers the sphere exactly when every thruster is given it.
TEST(PureAudit, RowsAreTheSubsetsAndTheRequiredThrustCovers) {
  const Layout layout = thrustspace::testing::LoadLayout("spheres.json");
  PureAuditOptions options;
  options.kind = PureKind::kForce;
  options.max_failures = 1;
  options.sphere_radius = 0.1;
  uint64_t seen = 0;
  options.on_subset = [&](uint64_t mask, const PureSet& set) {
    ++seen;
    const PureSet alone = pure_set(layout, {PureKind::kForce, mask_indices(mask), 0.1});
    EXPECT_EQ(set.volume, alone.volume);
    EXPECT_EQ(set.inscribed_radius, alone.inscribed_radius);
  };
  const PureAudit a = pure_audit(layout, options);
  EXPECT_EQ(seen, 13u);
  ASSERT_EQ(a.rows.size(), 2u);
  EXPECT_EQ(a.rows[1].subsets, 12u);
  EXPECT_EQ(a.rows[0].worst_radius, pure_set(layout, {PureKind::kForce}).inscribed_radius);
  ASSERT_TRUE(a.required_thrust_N);
  // Every thruster at the required common max thrust: the sphere is covered (on the boundary).
  Layout sized = layout;
  for (Thruster& t : sized.thrusters) {
    t.min_thrust_N *= *a.required_thrust_N / t.max_thrust_N;
    t.max_thrust_N = *a.required_thrust_N;
  }
  const PureSet at = pure_set(sized, {PureKind::kForce, {}, 0.1});
  EXPECT_TRUE(*at.sphere_covered);
  EXPECT_NEAR(at.inscribed_radius, 0.1, 1e-15);
  // One failure leaves 0 on the boundary of some slice: no thrust covers the sphere then.
  options.tolerate = 1;
  const PureAudit one = pure_audit(layout, options);
  EXPECT_EQ(one.worst_radius, 0.0);
  EXPECT_FALSE(*one.sphere_covered);
  EXPECT_EQ(*one.required_thrust_N, HUGE_VAL);
  options.tolerate = 2;  // beyond max_failures
  EXPECT_THROW(pure_audit(layout, options), InputError);
}

// compare --pure's claims, checked by allocating: lp, direct and qp meet 6-D demands (0, x) for
// points x of the pure set (zero force to round-off); pinv meets them inside its exact reach and
// leaves its bounds just outside it.
// A jet stuck on: both exact methods give the same slice of the shifted wrench set, and its
// support along every direction is the LP's with that jet held at max.
TEST(PureSet, StuckOnJetIsTheSliceOfTheShiftedSet) {
  std::mt19937 rng(17);
  std::normal_distribution<double> normal(0.0, 1.0);
  int full = 0;
  for (const char* file : {"spheres.json", "example-bus-geometric.json"}) {
    const Layout layout = thrustspace::testing::LoadLayout(file);
    const bool rank6 = pure_set(layout, {}).wrench_rank == 6;
    for (PureKind kind : {PureKind::kTorque, PureKind::kForce}) {
      for (int i = 0; i < layout.size(); i += 3) {
        SCOPED_TRACE(std::string(file) + " " + pure_kind_name(kind) + " stuck " +
                     std::to_string(i));
        PureSetOptions options{kind, {}, std::nullopt, PureMethod::kProjection};
        options.stuck_on = {i};
        const PureSet b = pure_set(layout, options);
        EXPECT_EQ(b.stuck_on, std::vector<int>{i});
        if (rank6) {
          options.method = PureMethod::kFacets;
          const PureSet a = pure_set(layout, options);
          ASSERT_EQ(a.status, b.status);
          EXPECT_EQ(a.volume, b.volume);
          EXPECT_EQ(a.inscribed_radius, b.inscribed_radius);
          EXPECT_EQ(a.vertices.cols(), b.vertices.cols());
        }
        if (b.status != PureStatus::kFull) continue;
        ++full;
        double size = 0.0;
        for (int v = 0; v < b.vertices.cols(); ++v) size = std::max(size, b.vertices.col(v).norm());
        for (int k = 0; k < 40; ++k) {
          const Eigen::Vector3d c =
              Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
          const std::optional<double> lp = LpSupport(layout, kind, {}, c, {i});
          ASSERT_TRUE(lp);
          EXPECT_NEAR((c.transpose() * b.vertices).maxCoeff(), *lp, 1e-9 * size);
        }
      }
    }
  }
  EXPECT_GT(full, 4);
}

// pinv with a stuck jet: given (0, x) minus the stuck wrench on the others, it reaches exactly
// pinv_pure_set with that jet stuck (random two-sided jets, whose pinv reach has an interior).
TEST(PureSet, PinvReachWithAStuckJetIsItsShiftedRows) {
  std::mt19937 rng(8);
  std::normal_distribution<double> normal(0.0, 1.0);
  Layout two_sided;
  two_sided.source = "two-sided";
  for (int i = 0; i < 9; ++i) {
    Thruster t;
    t.id = std::to_string(i + 1);
    t.r_TB_B_m = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    t.u_T_B = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    t.max_thrust_N = 1.0;
    t.min_thrust_N = -1.0;
    two_sided.thrusters.push_back(t);
  }
  two_sided.thrusters[0].max_thrust_N = 0.2;  // a small stuck jet leaves an interior
  PureSetOptions options{PureKind::kTorque};
  options.stuck_on = {0};
  const PureSet reach = pinv_pure_set(two_sided, options);
  ASSERT_EQ(reach.status, PureStatus::kFull);
  EXPECT_LE(reach.volume, pure_set(two_sided, options).volume);
  const alloc::AllocationProblem problem =
      alloc::allocation_problem(two_sided, Space::kWrench, {0});
  const std::unique_ptr<alloc::Allocator> pinv =
      alloc::with_stuck_on(alloc::make_allocator("pinv", problem), problem, {0});
  const Eigen::Vector3d centre = reach.vertices.rowwise().mean();
  for (int v = 0; v < reach.vertices.cols(); ++v) {
    Eigen::VectorXd demand = Eigen::VectorXd::Zero(6);
    demand.tail<3>() = centre + 0.999 * (reach.vertices.col(v) - centre);
    const alloc::Allocation a = pinv->allocate(demand);
    EXPECT_EQ(a.status, alloc::AllocationStatus::kExact) << v;
    EXPECT_EQ(a.thrust_N[0], 0.2);
    EXPECT_LT((a.achieved - demand).norm(), 1e-9);
    demand.tail<3>() = centre + 1.001 * (reach.vertices.col(v) - centre);
    EXPECT_NE(pinv->allocate(demand).status, alloc::AllocationStatus::kExact) << v;
  }
}

TEST(ComparePure, AllocatorsMeetPureDemandsWhereClaimed) {
  const Layout spheres = thrustspace::testing::LoadLayout("spheres.json");
  const alloc::PureComparison c = alloc::compare_pure(spheres, {PureKind::kTorque});
  const alloc::AllocationProblem problem = alloc::allocation_problem(spheres, Space::kWrench);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const alloc::PureComparisonRow& row : c.rows) {
    if (row.method != "exact (= pure set)") continue;
    SCOPED_TRACE(row.name);
    const std::unique_ptr<alloc::Allocator> allocator = alloc::make_allocator(row.name, problem);
    for (int k = 0; k < 50; ++k) {
      // A random point of the set: a convex combination of its vertices, pulled in slightly.
      Eigen::VectorXd w = Eigen::VectorXd::Zero(c.set.vertices.cols());
      for (int v = 0; v < w.size(); ++v) w[v] = unit(rng);
      const Eigen::Vector3d x = 0.999 * c.set.vertices * (w / w.sum());
      Eigen::VectorXd demand = Eigen::VectorXd::Zero(6);
      demand.tail<3>() = x;
      const alloc::Allocation a = allocator->allocate(demand);
      EXPECT_EQ(a.status, alloc::AllocationStatus::kExact) << x.transpose();
      EXPECT_LT(a.residual.head<3>().norm(), 1e-9);  // no parasitic force
    }
  }
  // pinv on two-sided jets (whose pseudo-inverse reach has an interior).
  Layout two_sided;
  two_sided.source = "two-sided";
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < 8; ++i) {
    Thruster t;
    t.id = std::to_string(i + 1);
    t.r_TB_B_m = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    t.u_T_B = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    t.max_thrust_N = 1.0;
    t.min_thrust_N = -0.5;
    two_sided.thrusters.push_back(t);
  }
  const PureSet reach = pinv_pure_set(two_sided, {PureKind::kTorque});
  ASSERT_EQ(reach.status, PureStatus::kFull);
  const PureSet whole = pure_set(two_sided, {PureKind::kTorque});
  EXPECT_LE(reach.volume, whole.volume);
  const std::unique_ptr<alloc::Allocator> pinv =
      alloc::make_allocator("pinv", alloc::allocation_problem(two_sided, Space::kWrench));
  for (int v = 0; v < reach.vertices.cols(); ++v) {
    Eigen::VectorXd demand = Eigen::VectorXd::Zero(6);
    demand.tail<3>() = 0.999 * reach.vertices.col(v);
    EXPECT_EQ(pinv->allocate(demand).status, alloc::AllocationStatus::kExact) << v;
    demand.tail<3>() = 1.001 * reach.vertices.col(v);
    EXPECT_NE(pinv->allocate(demand).status, alloc::AllocationStatus::kExact) << v;
  }
  // SPHERES' one-sided pairs: pinv's commands for any pure torque go negative; it has no interior.
  const PureSet flat = pinv_pure_set(spheres, {PureKind::kTorque});
  EXPECT_EQ(flat.status, PureStatus::kFlat);
  // The example bus's wrench matrix has rank 5: pinv's pure reach is refused, named.
  EXPECT_THROW(pinv_pure_set(thrustspace::testing::LoadLayout("example-bus-geometric.json"), {}),
               InputError);
}

// rpi's reach of pure demands: SPHERES' pure torques and forces are filled exactly by its
// patterns; on coupled layouts (two-sided and one-sided random jets) the share of 20,000
// demands uniform in the pure set that rpi meets lies in the proven bracket, every demand inside
// the proven ball is met with no parasitic force, and the pieces are those compare_pure reports.
TEST(ComparePure, RpiReachOfPureDemandsIsItsPatternsCutByTheSlice) {
  const Layout spheres = thrustspace::testing::LoadLayout("spheres.json");
  for (PureKind kind : {PureKind::kTorque, PureKind::kForce}) {
    const alloc::PureComparison c = alloc::compare_pure(spheres, {kind});
    for (const alloc::PureComparisonRow& row : c.rows) {
      if (row.name != "rpi") continue;
      ASSERT_TRUE(row.rpi);
      EXPECT_EQ(row.method, "exact");
      EXPECT_NEAR(row.rpi->volume, c.set.volume, 1e-9 * c.set.volume);
      EXPECT_EQ(row.rpi->inscribed_radius, c.set.inscribed_radius);
    }
  }
  std::mt19937 rng(18);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (double min_thrust : {-0.5, 0.0}) {
    SCOPED_TRACE(min_thrust);
    Layout layout;
    layout.source = "coupled";
    for (int i = 0; i < 12; ++i) {
      Thruster t;
      t.id = std::to_string(i + 1);
      t.r_TB_B_m = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      t.u_T_B = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      t.max_thrust_N = 1.0;
      t.min_thrust_N = min_thrust;
      layout.thrusters.push_back(t);
    }
    const alloc::PureComparison c = alloc::compare_pure(layout, {PureKind::kTorque});
    ASSERT_EQ(c.set.status, PureStatus::kFull);
    const alloc::AllocatorReach* rpi = nullptr;
    for (const alloc::PureComparisonRow& row : c.rows) {
      if (row.rpi) rpi = &*row.rpi;
    }
    ASSERT_NE(rpi, nullptr);
    std::printf(
        "coupled (min %g): pure torque volume %.6g, rpi %s [%.6g, %.6g], radius [%.6g, %.6g] "
        "of %.6g, %d patterns\n",
        min_thrust, c.set.volume, rpi->method.c_str(), rpi->volume, rpi->volume_upper,
        rpi->inscribed_radius, rpi->inscribed_radius_upper, c.set.inscribed_radius, rpi->pieces);
    EXPECT_GT(rpi->pieces, 1);
    EXPECT_LE(rpi->volume, rpi->volume_upper);
    EXPECT_LE(rpi->volume_upper, c.set.volume * (1 + 1e-12));
    EXPECT_LE(rpi->inscribed_radius, rpi->inscribed_radius_upper);
    const std::unique_ptr<alloc::Allocator> allocator =
        alloc::make_allocator("rpi", alloc::allocation_problem(layout, Space::kWrench));
    const Eigen::Vector3d low = c.set.vertices.rowwise().minCoeff(),
                          high = c.set.vertices.rowwise().maxCoeff();
    int inside = 0, met = 0;
    while (inside < 20000) {
      Eigen::Vector3d x;
      for (int r = 0; r < 3; ++r) x[r] = low[r] + (high[r] - low[r]) * unit(rng);
      if (((c.set.facet_normals.transpose() * x - c.set.facet_offsets).array() >= 0.0).any()) {
        continue;
      }
      ++inside;
      Eigen::VectorXd demand = Eigen::VectorXd::Zero(6);
      demand.tail<3>() = x;
      const alloc::Allocation a = allocator->allocate(demand);
      const bool exact = a.status == alloc::AllocationStatus::kExact;
      met += exact;
      if (exact) {
        EXPECT_LT(a.residual.head<3>().norm(), 1e-9);
      }
      if (x.norm() < rpi->inscribed_radius * (1 - 1e-9)) {
        EXPECT_TRUE(exact) << x.transpose();
      }
    }
    const double share = static_cast<double>(met) / inside;
    const double sigma = std::sqrt(std::max(share * (1 - share), 1.0 / inside) / inside);
    EXPECT_GE(share, rpi->volume_ratio - 4 * sigma);
    EXPECT_LE(share, rpi->volume_ratio_upper + 4 * sigma);
  }
}

// min max_k |(B_other u)_k| s.t. B_fixed u = x, u in its bounds (GLPK): the max-norm of the least
// parasitic part, which brackets the Euclidean one: v_inf <= v_2 <= sqrt(3) v_inf.
std::optional<double> LpParasiticMaxNorm(const Layout& layout, PureKind kind,
                                         const Eigen::Vector3d& x) {
  const Eigen::MatrixXd w = effectiveness_matrix(layout, Space::kWrench);
  const int fixed = kind == PureKind::kTorque ? 3 : 0, other = 3 - fixed;
  const int n = layout.size();
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MIN);
  glp_add_rows(lp, 9);
  glp_add_cols(lp, n + 1);  // u, then s
  for (int r = 0; r < 3; ++r) {
    glp_set_row_bnds(lp, r + 1, GLP_FX, x[r], x[r]);
    glp_set_row_bnds(lp, 4 + r, GLP_UP, 0.0, 0.0);  //  y_r - s <= 0
    glp_set_row_bnds(lp, 7 + r, GLP_LO, 0.0, 0.0);  //  y_r + s >= 0
  }
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0.0};
  const auto put = [&](int row, int col, double v) {
    ia.push_back(row);
    ja.push_back(col);
    ar.push_back(v);
  };
  for (int i = 0; i < n; ++i) {
    glp_set_col_bnds(lp, i + 1, GLP_DB, layout.thrusters[i].min_thrust_N,
                     layout.thrusters[i].max_thrust_N);
    for (int r = 0; r < 3; ++r) {
      put(r + 1, i + 1, w(fixed + r, i));
      put(4 + r, i + 1, w(other + r, i));
      put(7 + r, i + 1, w(other + r, i));
    }
  }
  glp_set_col_bnds(lp, n + 1, GLP_LO, 0.0, 0.0);
  glp_set_obj_coef(lp, n + 1, 1.0);
  for (int r = 0; r < 3; ++r) {
    put(4 + r, n + 1, -1.0);
    put(7 + r, n + 1, 1.0);
  }
  return Solve(lp, ia, ja, ar);
}

// The coupling (least parasitic force per torque direction) on the rank-5 bus (projection path)
// and on random two-sided jets (rank 6, W's facets), against the max-norm LP bracket; zero
// exactly where the pure set reaches the demand.
TEST(LeastParasitic, WithinTheMaxNormBracketOfAnLp) {
  std::mt19937 rng(9);
  std::normal_distribution<double> normal(0.0, 1.0);
  Layout jets;
  jets.source = "jets";
  for (int i = 0; i < 8; ++i) {
    Thruster t;
    t.id = std::to_string(i + 1);
    t.r_TB_B_m = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    t.u_T_B = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    t.max_thrust_N = 1.0;
    t.min_thrust_N = i % 2 == 0 ? -1.0 : 0.0;
    jets.thrusters.push_back(t);
  }
  const Layout bus = thrustspace::testing::LoadLayout("example-bus-geometric.json");
  for (const auto& [layout, magnitude] : {std::pair<const Layout*, double>{&bus, 0.2},
                                          std::pair<const Layout*, double>{&jets, 0.8}}) {
    SCOPED_TRACE(layout->source);
    std::vector<Eigen::Vector3d> directions;
#ifdef THRUSTSPACE_SANITIZED
    const int count = 8;  // each direction is a few dozen exact LPs
#else
    const int count = 40;
#endif
    for (int k = 0; k < count; ++k) {
      directions.push_back(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized());
    }
    directions.push_back(Eigen::Vector3d::UnitZ());
    const std::vector<double> v =
        least_parasitic(*layout, PureKind::kTorque, {}, magnitude, directions);
    ASSERT_EQ(v.size(), directions.size());
    int zeros = 0, positive = 0;
    for (std::size_t k = 0; k < directions.size(); ++k) {
      SCOPED_TRACE(directions[k].transpose());
      const std::optional<double> lp =
          LpParasiticMaxNorm(*layout, PureKind::kTorque, magnitude * directions[k]);
      if (!lp) {
        EXPECT_EQ(v[k], HUGE_VAL);
        continue;
      }
      ASSERT_TRUE(std::isfinite(v[k]));
      EXPECT_GE(v[k], *lp - 1e-9);
      EXPECT_LE(v[k], std::sqrt(3.0) * *lp + 1e-9);
      zeros += v[k] == 0.0;
      positive += v[k] > 0.0;
    }
    EXPECT_GT(positive, 0);
    if (layout == &bus) {
      EXPECT_NEAR(v.back(), 1.0 / 3.0, 1e-12);  // pure Mz of 0.2 N·m costs 1/3 N on the bus
    }
  }
  EXPECT_THROW(least_parasitic(bus, PureKind::kTorque, {}, 0.0, {Eigen::Vector3d::UnitX()}),
               InputError);
}

}  // namespace
}  // namespace thrustspace::geom
