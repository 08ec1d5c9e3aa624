#include "alloc/sim/simulation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "alloc/sim/attitude.h"
#include "geom/effectiveness.h"
#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "tests/test_support.h"

namespace thrustspace::alloc::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using thrustspace::testing::LayoutPath;

geom::Layout Config(int k) {
  return geom::load_layout(LayoutPath("ghobadi2020-config" + std::to_string(k) + ".json"));
}

SimulationResult Fly(int config, const std::vector<std::string>& failed = {}) {
  Scenario scenario;
  scenario.failed_ids = failed;
  return simulate(Config(config), scenario);
}

// Paper 1 Figs. 12-14 and 18-20: configurations 1 and 3 fly the manoeuvre nominally and with
// thrusters 1 and 8 failed; configuration 2 flies it nominally but not with {1, 8}.
TEST(Simulation, PaperVerdictsNominalAndWithFailures1And8) {
  for (int config : {1, 2, 3}) {
    SCOPED_TRACE(config);
    const SimulationResult nominal = Fly(config);
    EXPECT_TRUE(nominal.passed) << nominal.reason;
    EXPECT_LT(*nominal.settling_time_s, 60.0);
    EXPECT_LT(nominal.final_error_deg, nominal.band_deg);
    const SimulationResult failed = Fly(config, {"1", "8"});
    EXPECT_EQ(failed.failed_ids, (std::vector<std::string>{"1", "8"}));
    if (config == 2) {
      EXPECT_FALSE(failed.passed);
      EXPECT_THAT(failed.reason, HasSubstr("never settled"));
      EXPECT_THAT(failed.reason, HasSubstr("saturation"));
      EXPECT_FALSE(failed.settling_time_s.has_value());
    } else {
      EXPECT_TRUE(failed.passed) << failed.reason;
    }
  }
}

// Paper 1 Fig. 15: configuration 3 (2.8 N thrusters, each in several channels) uses the most
// propellant.
TEST(Simulation, Config3UsesMorePropellantThanConfigs1And2) {
  const double p1 = Fly(1).propellant_kg, p2 = Fly(2).propellant_kg, p3 = Fly(3).propellant_kg;
  EXPECT_GT(p3, p1);
  EXPECT_GT(p3, p2);
  EXPECT_GT(p1, 0.0);
}

// Issue 22 item 5: no manoeuvre beats the physical minimum. A rest-to-rest slew covering
// theta - band in time T passes |H| >= I_min (theta - band) / T and must give and take it back;
// a thrust of T_i N gives at most T_i max|b| N·m, so the impulse to settling is at least
// 2 |H| / max|b|. And the late window is the steady state: inside the band, mean <= max.
TEST(Simulation, ImpulseAboveThePhysicalMinimumAndTheLateWindowIsTheSteadyState) {
  for (int config : {1, 2, 3}) {
    SCOPED_TRACE(config);
    const geom::Layout layout = Config(config);
    const SimulationResult r = Fly(config);
    ASSERT_TRUE(r.passed) << r.reason;
    Scenario scenario;
    const Eigen::Matrix3d target =
        dcm_from_euler_321(scenario.target_euler_deg * 3.14159265358979323846 / 180.0);
    const double theta = std::acos(std::clamp((target.trace() - 1.0) / 2.0, -1.0, 1.0));
    const double i_min = layout.spacecraft.inertia_kgm2->diagonal().minCoeff();
    double arm = 0.0;
    for (const geom::Thruster& t : layout.thrusters) arm = std::max(arm, t.torque_arm_m->norm());
    const double covered = theta - r.band_deg * 3.14159265358979323846 / 180.0;
    const double minimum_Ns = 2.0 * i_min * covered / (*r.settling_time_s * arm);
    EXPECT_GT(r.total_impulse_Ns, minimum_Ns);
    EXPECT_DOUBLE_EQ(r.late_window_start_s, 0.75 * r.duration_s);
    EXPECT_LE(r.late_error_mean_deg, r.late_error_max_deg);
    EXPECT_LT(r.late_error_max_deg, r.band_deg);
    EXPECT_GT(r.late_error_mean_deg, 0.0);
  }
}

TEST(Simulation, PropellantImpulseAndPulsesAreConsistent) {
  const geom::Layout layout = Config(3);
  Scenario scenario;
  scenario.failed_ids = {"1", "8"};
  scenario.failure_time_s = 100.0;
  const SimulationResult r = simulate(layout, scenario);
  EXPECT_TRUE(r.passed) << r.reason;
  double propellant = 0.0, impulse = 0.0;
  for (int i = 0; i < layout.size(); ++i) {
    const ThrusterUse& use = r.thrusters[i];
    const geom::Thruster& t = layout.thrusters[i];
    EXPECT_NEAR(use.impulse_Ns, use.on_time_s * t.max_thrust_N, 1e-9);
    EXPECT_NEAR(use.propellant_kg, use.impulse_Ns / (*t.isp_s * kStandardGravity_mps2), 1e-12);
    EXPECT_EQ(use.pulses, static_cast<int>(use.firings.size()));
    double on = 0.0;
    for (const auto& [start, end] : use.firings) {
      on += end - start;
      if (use.id == "1" || use.id == "8") {
        EXPECT_LE(end, 100.0 + 1e-9);  // dead from 100 s
      }
    }
    EXPECT_NEAR(on, use.on_time_s, 1e-6);
    propellant += use.propellant_kg;
    impulse += use.impulse_Ns;
  }
  EXPECT_NEAR(r.propellant_kg, propellant, 1e-12);
  EXPECT_NEAR(r.total_impulse_Ns, impulse, 1e-9);
  EXPECT_NEAR(r.history.propellant_kg.back(), r.propellant_kg, 1e-12);
  EXPECT_EQ(r.history.time_s.size(), 4001u);  // every 0.1 s over 400 s, both ends
  EXPECT_EQ(r.allocations_exact + r.allocations_saturated + r.allocations_infeasible, 40000);
  EXPECT_NEAR(r.mass.total_kg,
              r.mass.thrusters_kg + r.mass.propellant_kg + r.mass.tank_kg + r.mass.other_kg, 1e-12);
}

// Configuration 3's thruster 3 sticks open at 50 s: it fires without a break to the end, the
// controller (told of it) cancels its torque with the others, and the manoeuvre still settles; the
// torque applied once settled averages out to ~0 although the stuck jet alone gives ~2.8 N x arm.
TEST(Simulation, StuckOnJetFiresToTheEndAndTheOthersCancelIt) {
  const geom::Layout layout = Config(3);
  Scenario scenario;
  scenario.stuck_on_ids = {"3"};
  scenario.failure_time_s = 50.0;
  const SimulationResult r = simulate(layout, scenario);
  EXPECT_TRUE(r.passed) << r.reason;
  EXPECT_EQ(r.stuck_on_ids, (std::vector<std::string>{"3"}));
  EXPECT_TRUE(r.failed_ids.empty());
  const ThrusterUse& stuck = r.thrusters[2];
  ASSERT_FALSE(stuck.firings.empty());
  EXPECT_NEAR(stuck.firings.back().first, 50.0, 1e-9);
  EXPECT_NEAR(stuck.firings.back().second, 400.0, 1e-9);
  EXPECT_NEAR(stuck.impulse_Ns, stuck.on_time_s * layout.thrusters[2].max_thrust_N, 1e-9);
  const Eigen::Vector3d stuck_torque =
      geom::effectiveness_matrix(layout, geom::Space::kTorque).col(2) *
      layout.thrusters[2].max_thrust_N;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int rows = 0;
  for (std::size_t k = 0; k < r.history.time_s.size(); ++k) {
    if (r.history.time_s[k] <= 300.0) continue;
    mean += r.history.torque_applied_Nm[k];
    ++rows;
  }
  mean /= rows;
  EXPECT_LT(mean.norm(), 0.01 * stuck_torque.norm()) << mean.transpose();
  // Without the compensation it could not settle: the same jet stuck with every other jet off
  // (no control) tumbles the vehicle.
  Scenario free = scenario;
  free.control = false;
  EXPECT_FALSE(simulate(layout, free).passed);
}

// A degraded jet fires at its fraction of max_thrust_N from the failure time, and uses propellant
// in proportion; the allocator knows the lower bound, so the manoeuvre still settles.
TEST(Simulation, DegradedJetFiresAtItsFraction) {
  geom::Layout layout = Config(1);
  layout.thrusters[0].degraded_fraction = 0.5;
  Scenario scenario;
  scenario.degraded_ids = {"1"};
  const SimulationResult r = simulate(layout, scenario);
  EXPECT_TRUE(r.passed) << r.reason;
  EXPECT_EQ(r.degraded_ids, (std::vector<std::string>{"1"}));
  const ThrusterUse& use = r.thrusters[0];
  const geom::Thruster& t = layout.thrusters[0];
  ASSERT_GT(use.on_time_s, 0.0);
  EXPECT_NEAR(use.impulse_Ns, use.on_time_s * 0.5 * t.max_thrust_N, 1e-9);
  EXPECT_NEAR(use.propellant_kg, use.impulse_Ns / (*t.isp_s * kStandardGravity_mps2), 1e-12);
  for (const Eigen::VectorXd& thrust : r.history.thrust_N) {
    EXPECT_LE(thrust[0], 0.5 * t.max_thrust_N + 1e-12);
  }
}

TEST(Simulation, FreeTumbleConservesInertialMomentum) {
  geom::Layout layout = Config(1);
  Eigen::Matrix3d inertia;
  inertia << 9.0, 0.3, -0.2, 0.3, 13.0, 0.1, -0.2, 0.1, 13.0;
  layout.spacecraft.inertia_kgm2 = inertia;
  Scenario scenario;
  scenario.control = false;
  scenario.initial_rate_radps = Eigen::Vector3d(0.04, -0.1, 0.07);
  scenario.verdict.max_rate_radps = 10.0;
  scenario.verdict.divergence_deg = 180.0;
  const SimulationResult r = simulate(layout, scenario);
  EXPECT_EQ(r.propellant_kg, 0.0);
  EXPECT_FALSE(r.passed);
  const auto momentum = [&](std::size_t s) {
    const Eigen::Vector4d& q = r.history.q_NB[s];
    AttitudeState state;
    state.q_NB = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    state.omega_BN_B_radps = r.history.omega_radps[s];
    return angular_momentum_N(state, inertia);
  };
  const Eigen::Vector3d h0 = momentum(0);
  double worst = 0.0;
  for (std::size_t s = 0; s < r.history.time_s.size(); ++s) {
    worst = std::max(worst, (momentum(s) - h0).norm() / h0.norm());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_DOUBLE_EQ(r.history.time_s.back(), 400.0);
}

TEST(Simulation, SameInputSameResult) {
  const SimulationResult a = Fly(3), b = Fly(3);
  ASSERT_EQ(a.history.time_s.size(), b.history.time_s.size());
  for (std::size_t s = 0; s < a.history.time_s.size(); ++s) {
    ASSERT_EQ(a.history.q_NB[s], b.history.q_NB[s]);
  }
  EXPECT_EQ(a.propellant_kg, b.propellant_kg);
}

TEST(Simulation, DivergenceStopsTheRun) {
  Scenario scenario;
  scenario.gains.kd = Eigen::Vector3d::Zero();  // no damping and a tiny divergence limit
  scenario.initial_rate_radps = Eigen::Vector3d(0.5, 0, 0);
  scenario.verdict.max_rate_radps = 0.2;
  const SimulationResult r = simulate(Config(1), scenario);
  EXPECT_FALSE(r.passed);
  EXPECT_THAT(r.reason, HasSubstr("divergence"));
  EXPECT_LT(r.duration_s, 1.0);
}

TEST(Simulation, MissingInputsAreNamed) {
  using E = geom::InputError;
  geom::Layout no_inertia = Config(1);
  no_inertia.spacecraft.inertia_kgm2.reset();
  EXPECT_THAT(
      [&] { simulate(no_inertia, Scenario{}); },
      ThrowsMessage<E>(HasSubstr("spacecraft.inertia_kgm2: expected the spacecraft's inertia")));
  geom::Layout no_isp = Config(1);
  no_isp.thrusters[4].isp_s.reset();
  EXPECT_THAT([&] { simulate(no_isp, Scenario{}); },
              ThrowsMessage<E>(HasSubstr("thrusters[4].isp_s: expected a specific impulse")));
  Scenario unknown;
  unknown.failed_ids = {"1", "99"};
  EXPECT_THAT([&] { simulate(Config(1), unknown); },
              ThrowsMessage<E>(HasSubstr("failures.ids[1]: expected a thruster id of the layout")));
  Scenario twice;
  twice.failed_ids = {"1"};
  twice.stuck_on_ids = {"2", "1"};
  EXPECT_THAT([&] { simulate(Config(1), twice); },
              ThrowsMessage<E>(HasSubstr("failures.stuck_on_ids[1]: expected a thruster not "
                                         "already in failures.ids")));
  Scenario no_fraction;
  no_fraction.degraded_ids = {"2"};
  EXPECT_THAT([&] { simulate(Config(1), no_fraction); },
              ThrowsMessage<E>(HasSubstr("thrusters[1].degraded_fraction: expected the degraded "
                                         "thrust fraction of thruster 2")));
  Scenario allocator;
  allocator.allocator = "magic";
  EXPECT_THAT([&] { simulate(Config(1), allocator); }, ThrowsMessage<E>(HasSubstr("magic")));
}

}  // namespace
}  // namespace thrustspace::alloc::sim
