#include "alloc/sim/six_dof.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "alloc/sim/failure_sweep.h"
#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "tests/test_support.h"

namespace thrustspace::alloc::sim {
namespace {

geom::Layout Spheres() { return geom::load_layout(testing::LayoutPath("spheres.json")); }

// Policies at the paper's resolution are shared by the tests through one cache folder in the
// build tree; the first test to need one computes it.
SixDofOptions Cached() {
  SixDofOptions o;
  o.policy_cache_dir = THRUSTSPACE_TEST_POLICY_CACHE;
  return o;
}

// A coarse, short run for properties that do not depend on the resolution (coarser still under
// the sanitizers, where every policy costs ten times as much).
SixDofScenario Coarse(double duration_s) {
  SixDofScenario s;
#ifdef THRUSTSPACE_SANITIZED
  s.grid_points = 60;
#else
  s.grid_points = 120;
#endif
  s.duration_s = duration_s;
  s.settling.hold_s = 0.0;
  return s;
}

TEST(SixDof, SpheresSplitsIntoThreeChannels) {
  const std::vector<SixDofChannel> c = six_dof_channels(Spheres());
  ASSERT_EQ(c.size(), 3u);
  // Paper 2 Eq. 9: force x with torque y, force y with torque z, force z with torque x.
  EXPECT_EQ(c[0].torque_axis, 1);
  EXPECT_EQ(c[1].torque_axis, 2);
  EXPECT_EQ(c[2].torque_axis, 0);
  EXPECT_EQ(c[0].thrusters, (std::vector<int>{0, 1, 6, 7}));
  EXPECT_EQ(c[1].thrusters, (std::vector<int>{2, 3, 8, 9}));
  EXPECT_EQ(c[2].thrusters, (std::vector<int>{4, 5, 10, 11}));
  for (const SixDofChannel& ch : c) EXPECT_NEAR(ch.lever_arm_m, 0.0965, 1e-12);
  // A coupled layout is refused with a message that says what is expected.
  EXPECT_THAT(
      [] { six_dof_channels(geom::load_layout(testing::LayoutPath("ghobadi2020-config3.json"))); },
      ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("SPHERES-type")));
}

TEST(SixDof, FailureBoundsFollowTheOperativeThrusters) {
  // u5 (id 4, +z force, +x torque) failed: the z channel can push +z and turn +x with one
  // thruster only, so those bounds halve (paper 2 section 3.3, step 1).
  SixDofScenario s;
  s.failed_ids = {"4"};
  const std::vector<DpProblem> problems = six_dof_policy_problems(Spheres(), s);
  const double u_max = 0.2 * 0.12, f = std::sqrt(3.0) * u_max, m = u_max * 0.0965;
  bool position = false, attitude = false;
  for (const DpProblem& p : problems) {
    if (p.name == "failed-position-z") {
      position = true;
      EXPECT_NEAR(p.action_min, -2 * f, 1e-15);
      EXPECT_NEAR(p.action_max, f, 1e-15);
    }
    if (p.name == "failed-attitude-1") {
      attitude = true;
      EXPECT_NEAR(p.action_min, -2 * m, 1e-15);
      EXPECT_NEAR(p.action_max, m, 1e-15);
      EXPECT_NEAR(p.gain, 1.0 / 0.023, 1e-12);
    }
    if (p.name == "position") {
      EXPECT_NEAR(p.action_max, 2 * f, 1e-15);  // Eq. 15
    }
  }
  EXPECT_TRUE(position);
  EXPECT_TRUE(attitude);
  EXPECT_EQ(problems.size(), 5u);  // position, attitude-2, attitude-3 and the two failed ones
}

TEST(SixDof, ShippedScenarioFilesReadAsDocumented) {
  const std::string dir = THRUSTSPACE_SCENARIOS_DIR;
  const SixDofScenario nominal = six_dof_scenario_from_json_file(dir + "/taheri2020-nominal.json");
  EXPECT_EQ(nominal.initial_position_m, SixDofScenario{}.initial_position_m);
  EXPECT_TRUE(nominal.failed_ids.empty());
  const SixDofScenario u10 = six_dof_scenario_from_json_file(dir + "/taheri2020-failure-u10.json");
  EXPECT_EQ(u10.failed_ids, (std::vector<std::string>{"9"}));
  EXPECT_EQ(u10.w_mf_failure, 0.93);
  EXPECT_EQ(u10.duration_s, 1000.0);
  const SixDofScenario u5 = six_dof_scenario_from_json_file(dir + "/taheri2020-failure-u5.json");
  EXPECT_EQ(u5.failed_ids, (std::vector<std::string>{"4"}));
  EXPECT_EQ(u5.w_mf_failure, 0.8);
  EXPECT_EQ(u5.initial_position_m, Eigen::Vector3d(-10, -10, -10));
  // Errors name the file and the field.
  EXPECT_THAT(
      [] {
        six_dof_scenario_from_json_text(
            R"({"format": "thrustspace-scenario-6dof/1", "attitude_error": "cos"})", "s.json");
      },
      ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("s.json: attitude_error")));
  EXPECT_THAT(
      [] { six_dof_scenario_from_json_text(R"({"format": "thrustspace-scenario/1"})", "s.json"); },
      ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("format")));
  EXPECT_THAT(
      [] {
        six_dof_scenario_from_json_text(
            R"({"format": "thrustspace-scenario-6dof/1", "failures": {"ids": [9]}})", "s.json");
      },
      ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("failures.ids[0]")));
}

TEST(SixDof, FreeMotionConservesAngularMomentum) {
  // No thrust: Euler's equation keeps the inertial angular momentum; the translation follows
  // the linearised relative motion alone.
  SixDofScenario s = Coarse(500.0);
  s.control = false;
  s.initial_rate_radps = Eigen::Vector3d(0.3, -0.2, 0.5);
  const SixDofResult r = simulate_six_dof(Spheres(), s);
  ASSERT_GT(r.history.time_s.size(), 10u);
  EXPECT_EQ(r.total_impulse_Ns, 0.0);
  EXPECT_TRUE(r.policies.empty());
  // The history holds q_RB and the rate relative to RSW; rebuild q_NB and omega_BN from them.
  const OrbitalElements o;
  const Eigen::Matrix3d inertia = *Spheres().spacecraft.inertia_kgm2;
  auto momentum = [&](std::size_t k) {
    const TargetState t = target_state(o, r.history.time_s[k]);
    const Eigen::Vector4d& q = r.history.q_RB[k];
    const Eigen::Matrix3d dcm_IB =
        dcm_RI(t).transpose() * Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    const Eigen::Vector3d omega = r.history.rate_radps[k] + dcm_IB.transpose() * omega_RI_I(t);
    return Eigen::Vector3d(dcm_IB * inertia * omega);
  };
  const Eigen::Vector3d h0 = momentum(0), h1 = momentum(r.history.time_s.size() - 1);
  EXPECT_LT((h1 - h0).norm(), 1e-9 * h0.norm());
}

TEST(SixDof, PairsNeverFireTogetherAndFailedThrustersStayOff) {
  SixDofScenario s = Coarse(60.0);
  s.failed_ids = {"9"};
  s.initial_position_m = Eigen::Vector3d(-10, -10, -10);
  s.initial_angles_deg.setZero();
  const SixDofResult r = simulate_six_dof(Spheres(), s, Cached());
  EXPECT_TRUE(r.thrusters[9].firings.empty());
  EXPECT_GT(r.total_impulse_Ns, 0.0);
  const int pairs[6][2] = {{0, 6}, {1, 7}, {2, 8}, {3, 9}, {4, 10}, {5, 11}};
  for (const auto& p : pairs) {
    for (const auto& a : r.thrusters[p[0]].firings) {
      for (const auto& b : r.thrusters[p[1]].firings) {
        EXPECT_TRUE(a.second <= b.first || b.second <= a.first) << p[0] << " and " << p[1];
      }
    }
  }
  // Firings sit in the first 200 ms of each 1 s period and last whole 10 ms steps.
  for (const SixDofThrusterUse& t : r.thrusters) {
    for (const auto& [start, end] : t.firings) {
      EXPECT_LT(std::fmod(start + 1e-9, 1.0), 0.2);
      EXPECT_LE(end - start, 0.2 + 1e-9);
      EXPECT_NEAR(std::round((end - start) / 0.01), (end - start) / 0.01, 1e-6);
    }
  }
}

// A stuck-on jet fires through every step of the run; a degraded one at its fraction. Paper 2's
// firing window leaves the others at most 0.2 u_on each on the period's mean, so no pair can
// cancel a stuck jet's full u_on: the run diverges (alloc/sim/README.md), where closing the valve
// (the jet off) flies.
TEST(SixDof, StuckOnJetFiresEveryStepAndDegradedAtItsFraction) {
  SixDofScenario s = Coarse(20.0);
  s.stuck_on_ids = {"0"};
  const SixDofResult stuck = simulate_six_dof(Spheres(), s, Cached());
  EXPECT_EQ(stuck.stuck_on_ids, (std::vector<std::string>{"0"}));
  ASSERT_EQ(stuck.thrusters[0].firings.size(), 1u);
  EXPECT_EQ(stuck.thrusters[0].firings[0].first, 0.0);
  EXPECT_NEAR(stuck.thrusters[0].on_time_s, stuck.duration_s, 1e-9);
  EXPECT_NEAR(stuck.thrusters[0].impulse_Ns, stuck.duration_s * Spheres().thrusters[0].max_thrust_N,
              1e-9);

  geom::Layout layout = Spheres();
  layout.thrusters[4].degraded_fraction = 0.5;
  s.stuck_on_ids.clear();
  s.degraded_ids = {"4"};
  const SixDofResult degraded = simulate_six_dof(layout, s, Cached());
  EXPECT_EQ(degraded.degraded_ids, (std::vector<std::string>{"4"}));
  const SixDofThrusterUse& use = degraded.thrusters[4];
  EXPECT_NEAR(use.impulse_Ns, use.on_time_s * 0.5 * layout.thrusters[4].max_thrust_N, 1e-9);
}

// simulate-6dof --fail-all: every single failure of SPHERES flown beside the static verdict of
// its exact wrench set (no single failure keeps every wrench direction: static fails for each),
// each run the single run of that failure.
TEST(SixDof, FailureSweepFliesEverySingleFailureBesideTheWrenchSet) {
  const SixDofScenario s = Coarse(30.0);
  FailureSweepOptions options;
  options.max_failures = 1;
  const FailureSweep sweep = fly_every_failure(Spheres(), s, options, Cached());
  ASSERT_EQ(sweep.runs.size(), 13u);
  EXPECT_EQ(sweep.space, "wrench");
  EXPECT_TRUE(sweep.runs[0].static_pass());
  for (std::size_t k = 1; k < sweep.runs.size(); ++k) {
    EXPECT_FALSE(sweep.runs[k].static_pass()) << k;
    EXPECT_EQ(sweep.runs[k].static_radius_Nm, 0.0);
  }
  for (std::size_t k : {std::size_t{0}, std::size_t{5}, std::size_t{10}}) {
    SixDofScenario alone = s;
    for (int i : sweep.runs[k].failed) alone.failed_ids.push_back(Spheres().thrusters[i].id);
    const SixDofResult r = simulate_six_dof(Spheres(), alone, Cached());
    EXPECT_EQ(sweep.runs[k].passed, r.passed);
    EXPECT_EQ(sweep.runs[k].impulse_Ns, r.total_impulse_Ns);
    EXPECT_EQ(*sweep.runs[k].final_position_error_m, r.final_position_error_m);
  }
}

TEST(SixDof, ApproachSideDecidesTheAllocatorWeight) {
  // Paper 2 section 3.3: with u5 (+z) failed and the target ahead along +z, braking uses the two
  // -z thrusters: W_mf stays 0.93 throughout. With u10 (-y) failed and the target ahead along +y,
  // braking would need the lone -y thruster: W_mf starts high (position control suspended).
  SixDofScenario s = Coarse(30.0);
  s.initial_position_m = Eigen::Vector3d(-10, -10, -10);
  s.initial_angles_deg.setZero();
  s.failed_ids = {"4"};
  const SixDofResult good = simulate_six_dof(Spheres(), s, Cached());
  for (double w : good.history.w_mf) EXPECT_EQ(w, 0.93);
  EXPECT_EQ(good.w_mf_switches, 0);
  s.failed_ids = {"9"};
  const SixDofResult bad = simulate_six_dof(Spheres(), s, Cached());
  EXPECT_EQ(bad.history.w_mf.back(), s.w_mf_suspend);
  // All operative: W_mf = 1 (section 4.1).
  s.failed_ids.clear();
  for (double w : simulate_six_dof(Spheres(), s, Cached()).history.w_mf) EXPECT_EQ(w, 1.0);
}

TEST(SixDof, SameInputSameResult) {
  // The second run computes its policies afresh (no cache): same bytes as the first, cached.
  const SixDofScenario s = Coarse(40.0);
  const SixDofResult a = simulate_six_dof(Spheres(), s, Cached()),
                     b = simulate_six_dof(Spheres(), s);
  ASSERT_EQ(a.history.position_m.size(), b.history.position_m.size());
  EXPECT_EQ(a.history.position_m.back(), b.history.position_m.back());
  EXPECT_EQ(a.total_impulse_Ns, b.total_impulse_Ns);
}

#ifndef THRUSTSPACE_SANITIZED
TEST(SixDof, NominalManoeuvreSettlesNearPaperTable4) {
  // Paper 2 section 4.1: rho0 = (-10, 10, 10) m, theta0 = (30, 30, -30) deg, 700-point policies.
  // Table 4: settling 238.5 s, total impulse 2.03 N s (to 10 s after settling), steady-state
  // errors 14.01 cm and 0.52 deg.
  const SixDofResult r = simulate_six_dof(Spheres(), SixDofScenario{}, Cached());
  std::printf(
      "nominal: %s; settling %.1f s, impulse %.3f N s to settling + 10 s (%.3f N s in "
      "500 s), steady-state %.1f cm / %.2f deg\n",
      r.reason.c_str(), r.settling_time_s.value_or(-1), r.impulse_to_settling_Ns,
      r.total_impulse_Ns, 100 * r.max_position_error_after_settling_m,
      r.max_attitude_error_after_settling_deg);
  EXPECT_TRUE(r.passed) << r.reason;
  ASSERT_TRUE(r.settling_time_s);
  EXPECT_GT(*r.settling_time_s, 100.0);
  EXPECT_LT(*r.settling_time_s, 300.0);
  EXPECT_NEAR(r.impulse_to_settling_Ns, 2.03, 0.25 * 2.03);
  EXPECT_LT(r.max_position_error_after_settling_m, 0.2);
  EXPECT_LT(r.max_attitude_error_after_settling_deg, 1.0);
  for (const ChannelSettling& c : r.channels) EXPECT_TRUE(c.settling_time_s) << c.name;
  EXPECT_EQ(r.w_mf_switches, 0);
  // The steady state over the last quarter (issue 22 item 5), against Table 4's 14.01 cm and
  // 0.52 deg: inside the band's edge values, and of the paper's order.
  EXPECT_DOUBLE_EQ(r.late_window_start_s, 375.0);
  EXPECT_LE(r.late_position_error_mean_m, r.late_position_error_max_m);
  EXPECT_LE(r.late_position_error_max_m, r.max_position_error_after_settling_m);
  EXPECT_LE(r.late_attitude_error_max_deg, r.max_attitude_error_after_settling_deg);
  EXPECT_NEAR(r.late_position_error_mean_m, 0.1401, 0.5 * 0.1401);
  EXPECT_NEAR(r.late_attitude_error_mean_deg, 0.52, 0.7 * 0.52);
}

TEST(SixDof, LyapunovBaselineFollowsTable4AndUsesMoreThanTwiceTheImpulse) {
  // Paper 2 Table 4's second column: settling 243.7 s, 4.62 N s, 16.67 cm, 1.06 deg; and the
  // claim that DP is at least twice as fuel-efficient on the same manoeuvre (alloc/sim/README.md).
  SixDofScenario s;
  s.controller = SixDofController::kLyapunov;
  const SixDofResult lyapunov = simulate_six_dof(Spheres(), s, Cached());
  const SixDofResult dp = simulate_six_dof(Spheres(), SixDofScenario{}, Cached());
  std::printf("lyapunov: %s; settling %.1f s, impulse %.3f N s (DP %.3f N s), %.2f deg\n",
              lyapunov.reason.c_str(), lyapunov.settling_time_s.value_or(-1),
              lyapunov.impulse_to_settling_Ns, dp.impulse_to_settling_Ns,
              lyapunov.max_attitude_error_after_settling_deg);
  EXPECT_EQ(lyapunov.controller, "lyapunov");
  EXPECT_TRUE(lyapunov.passed) << lyapunov.reason;
  ASSERT_TRUE(lyapunov.settling_time_s);
  EXPECT_NEAR(*lyapunov.settling_time_s, 243.7, 0.25 * 243.7);
  EXPECT_LT(lyapunov.max_position_error_after_settling_m, 0.2);
  EXPECT_LT(lyapunov.max_attitude_error_after_settling_deg, 1.06);
  EXPECT_TRUE(lyapunov.policies.empty());  // no DP policy
  EXPECT_EQ(lyapunov.w_mf_switches, 0);
  ASSERT_TRUE(dp.passed);
  EXPECT_GT(lyapunov.impulse_to_settling_Ns, 2.0 * dp.impulse_to_settling_Ns);
  // Table 3's models stay inside the thrusters at r = 10 (Eq. 29): an admissible set at most
  // steps.
  EXPECT_LT(lyapunov.lyapunov_inadmissible_share, 0.05);
  // It flies no failed thruster.
  s.failed_ids = {"4"};
  EXPECT_THAT([&] { simulate_six_dof(Spheres(), s, Cached()); },
              ::testing::ThrowsMessage<geom::InputError>(
                  ::testing::HasSubstr("controller: expected \"dp\" when")));
}

TEST(SixDof, LostMinusYThrusterApproachesFromTheGoodSide) {
  // Paper 2 section 4.2, case 2: u10 (id 9) failed, rho0 = (-10, -10, -10) m. Position control
  // is suspended on the approach (W_mf high), the spacecraft drifts past the target, W_mf switches
  // to 0.93, and it comes back with its two +y thrusters (Figs. 17-21).
  SixDofScenario s;
  s.name = "taheri2020-failure-u10";
  s.failed_ids = {"9"};
  s.initial_position_m = Eigen::Vector3d(-10, -10, -10);
  s.initial_angles_deg.setZero();
  s.duration_s = 1000.0;
  const SixDofResult r = simulate_six_dof(Spheres(), s, Cached());
  std::printf("failure u10: %s; settling %.1f s, impulse %.3f N s, W_mf switches %d\n",
              r.reason.c_str(), r.settling_time_s.value_or(-1), r.total_impulse_Ns,
              r.w_mf_switches);
  EXPECT_TRUE(r.passed) << r.reason;
  EXPECT_GE(r.w_mf_switches, 1);
  EXPECT_EQ(r.history.w_mf.front(), s.w_mf_failure);  // at rest: nothing to brake yet
  // Suspended, then 0.93 on the way back, then the hold weight at the target.
  bool suspended = false, returned = false;
  double furthest_y = -1e9;
  for (std::size_t k = 0; k < r.history.w_mf.size(); ++k) {
    suspended = suspended || r.history.w_mf[k] == s.w_mf_suspend;
    returned = returned || (suspended && r.history.w_mf[k] == s.w_mf_failure);
    furthest_y = std::max(furthest_y, r.history.position_m[k].y());
  }
  EXPECT_TRUE(suspended);
  EXPECT_TRUE(returned);
  EXPECT_EQ(r.history.w_mf.back(), s.w_mf_hold);
  EXPECT_GT(furthest_y, s.switch_margin_m);  // it went past the target
  EXPECT_LT(r.final_position_error_m, 0.35);
  EXPECT_LT(r.final_attitude_error_deg, 2.0);
}

TEST(SixDof, LostPlusZThrusterStillConverges) {
  // Paper 2 section 4.2, case 1: u5 (id 4) failed, rho0 = (-10, -10, -10) m. The approach is from
  // the good side throughout (W_mf never suspends position control); accelerating with the lone
  // +z thruster turns the body, which the faulty channel's attitude policy takes back. With our
  // reconstruction the approach needs W_mf = 0.8 (alloc/sim/scenarios/taheri2020-failure-u5.json).
  SixDofScenario s;
  s.failed_ids = {"4"};
  s.initial_position_m = Eigen::Vector3d(-10, -10, -10);
  s.initial_angles_deg.setZero();
  s.duration_s = 1000.0;
  s.w_mf_failure = 0.8;
  const SixDofResult r = simulate_six_dof(Spheres(), s, Cached());
  std::printf("failure u5: %s; settling %.1f s, impulse %.3f N s\n", r.reason.c_str(),
              r.settling_time_s.value_or(-1), r.total_impulse_Ns);
  EXPECT_TRUE(r.passed) << r.reason;
  double largest_tilt = 0.0;
  for (std::size_t k = 0; k < r.history.w_mf.size(); ++k) {
    EXPECT_NE(r.history.w_mf[k], s.w_mf_suspend);
    largest_tilt = std::max(largest_tilt, std::abs(r.history.angles_deg[k].x()));
  }
  EXPECT_GT(largest_tilt, 5.0);  // the lone +z thruster does turn the body about x
  EXPECT_LT(r.final_position_error_m, 0.35);
  EXPECT_LT(r.final_attitude_error_deg, 2.0);
}
#endif

}  // namespace
}  // namespace thrustspace::alloc::sim
