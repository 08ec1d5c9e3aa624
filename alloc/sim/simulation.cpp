#include "alloc/sim/simulation.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>

#include "alloc/allocator.h"
#include "alloc/sim/attitude.h"
#include "alloc/sim/internal/failed_thrusters.h"
#include "alloc/sim/modulator.h"
#include "alloc/sim/pd_control.h"
#include "geom/effectiveness.h"
#include "geom/failure_events.h"
#include "geom/input_error.h"

namespace thrustspace::alloc::sim {
namespace {

constexpr double kDegree = M_PI / 180.0;

struct Loop {
  Eigen::MatrixXd columns;  // 3 x n torque columns
  Eigen::VectorXd max_thrust_N;
  Eigen::VectorXd mass_flow_kgps;  // when on at max_thrust_N
  std::unique_ptr<Allocator> nominal;
  // After the failure time (null without failures): the allocator on the thrusters still
  // commanded, with degraded bounds, given the command minus the stuck-on thrusters' torque.
  std::unique_ptr<Allocator> after_failure;
  Eigen::VectorXd after_thrust_N;  // [N] per thruster when on after the failure time (0 if off)
  std::vector<bool> stuck_on;
  Eigen::Vector3d stuck_torque_Nm = Eigen::Vector3d::Zero();
};

Loop MakeLoop(const geom::Layout& layout, const Scenario& scenario,
              const internal::ScenarioFailures& failures) {
  Loop loop;
  const int n = layout.size();
  loop.max_thrust_N.resize(n);
  loop.mass_flow_kgps.resize(n);
  for (int i = 0; i < n; ++i) {
    const geom::Thruster& t = layout.thrusters[i];
    if (!t.isp_s) {
      throw geom::InputError(layout.source, "thrusters[" + std::to_string(i) + "].isp_s",
                             "a specific impulse (or defaults.isp_s) for the propellant use",
                             "nothing");
    }
    if (t.is_two_sided()) {
      throw geom::InputError(layout.source, "thrusters[" + std::to_string(i) + "].min_thrust_N",
                             "one-sided on/off thrusters (min_thrust_N 0) for the simulation",
                             std::to_string(t.min_thrust_N));
    }
    loop.max_thrust_N[i] = t.max_thrust_N;
    loop.mass_flow_kgps[i] = t.max_thrust_N / (*t.isp_s * kStandardGravity_mps2);
  }
  const AllocationProblem nominal = allocation_problem(layout, geom::Space::kTorque);
  loop.columns = nominal.columns;
  loop.nominal = make_allocator(scenario.allocator, nominal);
  loop.after_thrust_N = loop.max_thrust_N;
  loop.stuck_on.assign(n, false);
  if (!failures.empty()) {
    const geom::Layout degraded = geom::degraded_layout(layout, failures.degraded);
    loop.after_failure =
        make_allocator(scenario.allocator,
                       allocation_problem(degraded, geom::Space::kTorque, failures.uncommanded()));
    for (int i : failures.degraded) loop.after_thrust_N[i] = degraded.thrusters[i].max_thrust_N;
    for (int i : failures.off) loop.after_thrust_N[i] = 0.0;
    for (int i : failures.stuck_on) {
      loop.stuck_on[i] = true;
      loop.stuck_torque_Nm += loop.columns.col(i) * loop.max_thrust_N[i];
    }
  }
  return loop;
}

void Sample(TimeHistory& h, double t, const AttitudeState& s, const Eigen::Matrix3d& dcm_BN,
            double error_deg, const Eigen::Vector3d& command, const Eigen::Vector3d& applied,
            const Eigen::VectorXd& thrust, double propellant) {
  h.time_s.push_back(t);
  h.q_NB.emplace_back(s.q_NB.w(), s.q_NB.x(), s.q_NB.y(), s.q_NB.z());
  h.euler_deg.push_back(euler_321_from_dcm(dcm_BN) / kDegree);
  h.omega_radps.push_back(s.omega_BN_B_radps);
  h.error_deg.push_back(error_deg);
  h.torque_command_Nm.push_back(command);
  h.torque_applied_Nm.push_back(applied);
  h.thrust_N.push_back(thrust);
  h.propellant_kg.push_back(propellant);
}

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, format, a, b, c);
  return buffer;
}

// The layout has what a closed-loop run needs: an inertia, and few enough thrusters.
void CheckSimulable(const geom::Layout& layout) {
  if (!layout.spacecraft.inertia_kgm2) {
    throw geom::InputError(layout.source, "spacecraft.inertia_kgm2",
                           "the spacecraft's inertia matrix [kg·m²] for the simulation", "nothing");
  }
  if (layout.size() > kMaxSimulationThrusters) {
    throw geom::InputError(
        layout.source, "thrusters",
        "at most " + std::to_string(kMaxSimulationThrusters) +
            " thrusters for the closed-loop simulation (one allocation per step)",
        std::to_string(layout.size()) + " thrusters");
  }
}

// A result naming what is simulated, before any step: layout, scenario, allocator, modulator,
// failures, and one (empty) use record per thruster.
SimulationResult ResultHeader(const geom::Layout& layout, const Scenario& scenario,
                              const std::string& allocator,
                              const internal::ScenarioFailures& failures, double h) {
  SimulationResult r;
  r.layout = layout.name;
  r.scenario = scenario.name;
  r.allocator = allocator;
  r.modulator = modulator_name(scenario.modulator.kind);
  r.step_s = h;
  r.failure_time_s = scenario.failure_time_s;
  for (int i : failures.off) r.failed_ids.push_back(layout.thrusters[i].id);
  for (int i : failures.stuck_on) r.stuck_on_ids.push_back(layout.thrusters[i].id);
  for (int i : failures.degraded) r.degraded_ids.push_back(layout.thrusters[i].id);
  r.band_deg = scenario.verdict.band_deg;
  r.thrusters.resize(layout.size());
  for (int i = 0; i < layout.size(); ++i) r.thrusters[i].id = layout.thrusters[i].id;
  return r;
}

}  // namespace

SimulationResult simulate(const geom::Layout& layout, const Scenario& scenario,
                          const std::function<void(double)>& progress) {
  check_scenario(scenario, "scenario");
  CheckSimulable(layout);
  const Eigen::Matrix3d inertia = *layout.spacecraft.inertia_kgm2;
  const Eigen::Matrix3d inverse_inertia = inertia.inverse();
  const internal::ScenarioFailures failures = internal::scenario_failures(
      layout, scenario.failed_ids, scenario.stuck_on_ids, scenario.degraded_ids);
  const Loop loop = MakeLoop(layout, scenario, failures);
  const int n = layout.size();

  const double duration = scenario.duration_s.value_or(layout.mission.duration_s.value_or(400.0));
  const double h = scenario.step_s;
  const long long steps = std::max<long long>(1, std::llround(duration / h));
  if (steps > kMaxSimulationSteps) {
    throw geom::InputError("scenario", "duration_s / step_s",
                           "at most 1e7 steps (lengthen step_s or shorten duration_s)",
                           std::to_string(steps) + " steps");
  }
  const long long output_every =
      std::max<long long>(1, std::llround(scenario.output_interval_s / h));
  const long long failure_step = std::llround(scenario.failure_time_s / h);

  SimulationResult r = ResultHeader(layout, scenario, loop.nominal->name(), failures, h);

  AttitudeState state;
  state.q_NB =
      Eigen::Quaterniond(dcm_from_euler_321(scenario.initial_euler_deg * kDegree).transpose());
  state.omega_BN_B_radps = scenario.initial_rate_radps;
  const Eigen::Matrix3d dcm_TN = dcm_from_euler_321(scenario.target_euler_deg * kDegree);

  std::vector<std::optional<double>> own_min_on;
  for (const geom::Thruster& t : layout.thrusters) own_min_on.push_back(t.min_on_time_s);
  Modulator modulator(scenario.modulator, n, h, min_on_times_s(scenario.modulator, own_min_on));
  std::vector<double> fraction(n, 0.0);
  std::vector<double> on_since(n, -1.0);
  Eigen::VectorXd thrust = Eigen::VectorXd::Zero(n);
  double propellant = 0.0;
  Eigen::VectorXd thrust_sum = Eigen::VectorXd::Zero(n);
  Eigen::Vector3d applied_sum = Eigen::Vector3d::Zero();
  int interval_steps = 0;
  double last_outside_s = 0.0;  // end of the last step whose error was outside the band
  bool ever_outside = false;
  bool diverged = false;
  std::string divergence;
  int next_progress = 1;

  long long k = 0;
  for (; k <= steps; ++k) {
    const double t = k * h;
    const Eigen::Matrix3d dcm_BN = state.q_NB.toRotationMatrix().transpose();
    const double error_deg = rotation_angle_rad(dcm_BN * dcm_TN.transpose()) / kDegree;
    const double rate = state.omega_BN_B_radps.norm();
    r.max_error_deg = std::max(r.max_error_deg, error_deg);
    r.max_rate_radps = std::max(r.max_rate_radps, rate);
    if (error_deg > scenario.verdict.band_deg) {
      last_outside_s = t;
      ever_outside = true;
    }
    if (error_deg > scenario.verdict.divergence_deg || rate > scenario.verdict.max_rate_radps ||
        !std::isfinite(error_deg)) {
      diverged = true;
      divergence =
          error_deg > scenario.verdict.divergence_deg
              ? Format("divergence: the attitude error reached %.1f deg at t = %.2f s", error_deg,
                       t)
              : Format("divergence: the body rate reached %.3g rad/s at t = %.2f s", rate, t);
    }

    Eigen::Vector3d command = Eigen::Vector3d::Zero();
    const double propellant_before = propellant;
    if (k < steps && !diverged) {
      const bool failures_active = loop.after_failure && k >= failure_step;
      const Eigen::VectorXd& level = failures_active ? loop.after_thrust_N : loop.max_thrust_N;
      if (scenario.control) {
        command = pd_torque_Nm(dcm_BN, dcm_TN, state.omega_BN_B_radps, scenario.gains);
        const Allocation a = failures_active
                                 ? loop.after_failure->allocate(command - loop.stuck_torque_Nm)
                                 : loop.nominal->allocate(command);
        switch (a.status) {
          case AllocationStatus::kExact:
            ++r.allocations_exact;
            break;
          case AllocationStatus::kSaturated:
            ++r.allocations_saturated;
            break;
          case AllocationStatus::kInfeasible:
            ++r.allocations_infeasible;
            break;
        }
        for (int i = 0; i < n; ++i) fraction[i] = level[i] > 0.0 ? a.thrust_N[i] / level[i] : 0.0;
      }
      const std::vector<bool>& on = modulator.Step(fraction);
      for (int i = 0; i < n; ++i) {
        const bool fires = (failures_active && loop.stuck_on[i]) || (on[i] && level[i] > 0.0);
        thrust[i] = fires ? level[i] : 0.0;
        const double flow = loop.mass_flow_kgps[i] * thrust[i] / loop.max_thrust_N[i];
        ThrusterUse& use = r.thrusters[i];
        if (fires) {
          if (on_since[i] < 0.0) {
            on_since[i] = t;
            ++use.pulses;
          }
          use.on_time_s += h;
          use.impulse_Ns += thrust[i] * h;
          use.propellant_kg += flow * h;
          propellant += flow * h;
        } else if (on_since[i] >= 0.0) {
          use.firings.emplace_back(on_since[i], t);
          on_since[i] = -1.0;
        }
      }
    } else {
      thrust.setZero();
    }
    const Eigen::Vector3d applied = loop.columns * thrust;
    if (k % output_every == 0 || k == steps || diverged) {
      // Thrust and torque as means over the interval that ends here (pulses are shorter than it).
      const double count = std::max(1, interval_steps);
      Sample(r.history, t, state, dcm_BN, error_deg, command, applied_sum / count,
             thrust_sum / count, propellant_before);
      thrust_sum.setZero();
      applied_sum.setZero();
      interval_steps = 0;
    }
    if (k == steps || diverged) break;
    thrust_sum += thrust;
    applied_sum += applied;
    ++interval_steps;
    state = attitude_step(state, inertia, inverse_inertia, applied, h);
    if (progress && k * 100 >= next_progress * steps) {
      progress(static_cast<double>(k) / steps);
      ++next_progress;
    }
  }
  const double end_time = std::min<long long>(k, steps) * h;
  for (int i = 0; i < n; ++i) {
    if (on_since[i] >= 0.0) r.thrusters[i].firings.emplace_back(on_since[i], end_time);
    r.total_impulse_Ns += r.thrusters[i].impulse_Ns;
  }
  r.duration_s = end_time;
  r.steps = static_cast<int>(std::min<long long>(k, steps));
  r.propellant_kg = propellant;
  r.final_error_deg = r.history.error_deg.back();

  const int allocations = r.allocations_exact + r.allocations_saturated + r.allocations_infeasible;
  const double short_share =
      allocations ? double(r.allocations_saturated + r.allocations_infeasible) / allocations : 0.0;
  const std::string saturation =
      short_share >= 0.01
          ? Format(
                "; the allocator could not give the commanded torque in %.0f %% of the steps "
                "(saturation)",
                100.0 * short_share)
          : "";
  {
    r.late_window_start_s = 0.75 * end_time;
    double sum = 0.0;
    int count = 0;
    for (std::size_t s = 0; s < r.history.time_s.size(); ++s) {
      if (r.history.time_s[s] < r.late_window_start_s) continue;
      sum += r.history.error_deg[s];
      r.late_error_max_deg = std::max(r.late_error_max_deg, r.history.error_deg[s]);
      ++count;
    }
    r.late_error_mean_deg = count > 0 ? sum / count : r.final_error_deg;
  }
  if (diverged) {
    r.passed = false;
    r.reason = divergence + saturation;
  } else if (r.final_error_deg > scenario.verdict.band_deg) {
    r.passed = false;
    r.reason = Format("never settled: the error is %.3g deg at the end, outside the %.3g deg band",
                      r.final_error_deg, scenario.verdict.band_deg) +
               saturation;
  } else {
    r.settling_time_s = ever_outside ? last_outside_s + h : 0.0;
    for (std::size_t s = 0; s < r.history.time_s.size(); ++s) {
      if (r.history.time_s[s] >= *r.settling_time_s) {
        r.max_error_after_settling_deg =
            std::max(r.max_error_after_settling_deg, r.history.error_deg[s]);
      }
    }
    const double held = end_time - *r.settling_time_s;
    if (held < scenario.verdict.hold_s) {
      r.passed = false;
      r.reason = Format(
          "settled too late: inside the %.3g deg band only for the last %.3g s "
          "(needs %.3g s)",
          scenario.verdict.band_deg, held, scenario.verdict.hold_s);
    } else {
      r.passed = true;
      r.reason =
          Format("settled inside the %.3g deg band at t = %.2f s and stayed there for %.1f s",
                 scenario.verdict.band_deg, *r.settling_time_s, held);
    }
  }
  r.mass = propulsion_mass(n, loop.max_thrust_N.maxCoeff(), propellant, scenario.mass);
  if (progress) progress(1.0);
  return r;
}

}  // namespace thrustspace::alloc::sim
