#include "alloc/sim/six_dof.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>

#include "alloc/allocator.h"
#include "alloc/sim/internal/failed_thrusters.h"
#include "geom/effectiveness.h"
#include "geom/failure_events.h"
#include "geom/input_error.h"

namespace thrustspace::alloc::sim {
namespace {

constexpr double kDegree = M_PI / 180.0;
const char* const kAxis[3] = {"x", "y", "z"};

// The coupled state: rho, rho_dot in RSW; q_NB (body to inertial) and the body rate in B.
struct State {
  Eigen::Vector3d rho = Eigen::Vector3d::Zero();
  Eigen::Vector3d rho_dot = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_NB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();
};

struct Derivative {
  Eigen::Vector3d rho_dot, rho_ddot;
  Eigen::Vector4d q_dot;  // (w, x, y, z)
  Eigen::Vector3d omega_dot;
};

struct Plant {
  OrbitalElements orbit;
  double mass_kg = 0.0;
  Eigen::Matrix3d inertia, inverse_inertia;
};

Derivative Evaluate(const Plant& p, double t, const State& s, const Eigen::Vector3d& force_B,
                    const Eigen::Vector3d& torque_B) {
  const TargetState target = target_state(p.orbit, t);
  Derivative d;
  d.rho_dot = s.rho_dot;
  d.rho_ddot = relative_acceleration_R(p.orbit, target, s.rho, s.rho_dot) +
               dcm_RI(target) * (s.q_NB * force_B) / p.mass_kg;
  const Eigen::Quaterniond w(0.0, s.omega_B.x(), s.omega_B.y(), s.omega_B.z());
  const Eigen::Quaterniond q_dot = s.q_NB * w;
  d.q_dot = 0.5 * Eigen::Vector4d(q_dot.w(), q_dot.x(), q_dot.y(), q_dot.z());
  d.omega_dot = p.inverse_inertia * (torque_B - s.omega_B.cross(p.inertia * s.omega_B));
  return d;
}

State Advance(const State& s, const Derivative& d, double h) {
  State n;
  n.rho = s.rho + h * d.rho_dot;
  n.rho_dot = s.rho_dot + h * d.rho_ddot;
  n.q_NB = Eigen::Quaterniond(s.q_NB.w() + h * d.q_dot[0], s.q_NB.x() + h * d.q_dot[1],
                              s.q_NB.y() + h * d.q_dot[2], s.q_NB.z() + h * d.q_dot[3]);
  n.omega_B = s.omega_B + h * d.omega_dot;
  return n;
}

// One RK4 step with the thruster force and torque held over it.
State Step(const Plant& p, double t, const State& s, const Eigen::Vector3d& force_B,
           const Eigen::Vector3d& torque_B, double h) {
  const Derivative k1 = Evaluate(p, t, s, force_B, torque_B);
  const Derivative k2 = Evaluate(p, t + h / 2, Advance(s, k1, h / 2), force_B, torque_B);
  const Derivative k3 = Evaluate(p, t + h / 2, Advance(s, k2, h / 2), force_B, torque_B);
  const Derivative k4 = Evaluate(p, t + h, Advance(s, k3, h), force_B, torque_B);
  Derivative sum;
  sum.rho_dot = (k1.rho_dot + 2 * k2.rho_dot + 2 * k3.rho_dot + k4.rho_dot) / 6;
  sum.rho_ddot = (k1.rho_ddot + 2 * k2.rho_ddot + 2 * k3.rho_ddot + k4.rho_ddot) / 6;
  sum.q_dot = (k1.q_dot + 2 * k2.q_dot + 2 * k3.q_dot + k4.q_dot) / 6;
  sum.omega_dot = (k1.omega_dot + 2 * k2.omega_dot + 2 * k3.omega_dot + k4.omega_dot) / 6;
  State n = Advance(s, sum, h);
  n.q_NB.normalize();
  return n;
}

// Body relative to RSW (the target at the state's time), w >= 0.
Eigen::Quaterniond AttitudeRelativeToRsw(const TargetState& target, const State& s) {
  const Eigen::Matrix3d dcm_RB = dcm_RI(target) * s.q_NB.toRotationMatrix();
  Eigen::Quaterniond q(dcm_RB);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

Eigen::Vector3d RateRelativeToRsw(const TargetState& target, const State& s) {
  return s.omega_B - s.q_NB.conjugate() * omega_RI_I(target);
}

double ChannelThrust(const geom::Layout& layout, const SixDofChannel& c) {
  double u_on = HUGE_VAL;
  for (int i : c.thrusters) u_on = std::min(u_on, layout.thrusters[i].max_thrust_N);
  return u_on;
}

DpProblem Problem(const std::string& name, const SixDofScenario& s, const DpChannelSettings& c,
                  bool angle, double gain, double lo, double hi) {
  DpProblem p;
  p.name = name;
  p.state1_max = angle ? c.state1_max * kDegree : c.state1_max;
  p.state2_max = c.state2_max;
  p.points = s.grid_points;
  p.smallest_fraction = s.smallest_fraction;
  p.actions = s.actions;
  p.action_min = lo;
  p.action_max = hi;
  p.gain = gain;
  p.q1 = c.q1;
  p.q2 = c.q2;
  p.r = c.r;
  p.angle = angle;
  p.angle_error = s.attitude_error;
  p.horizon_s = c.horizon_s;
  p.step_s = s.control_period_s;
  return p;
}

// Which policy each RSW position axis and each body attitude axis uses.
struct PolicyPlan {
  std::vector<DpProblem> problems;  // distinct
  int position[3] = {0, 0, 0};      // index into problems
  int attitude[3] = {0, 0, 0};
};

PolicyPlan Plan(const geom::Layout& layout, const SixDofScenario& s,
                const std::vector<SixDofChannel>& channels, const std::vector<int>& failed) {
  if (!layout.spacecraft.mass_kg || !layout.spacecraft.inertia_kgm2) {
    throw geom::InputError(layout.source, "spacecraft",
                           "mass_kg and inertia_kgm2 for the 6-DOF simulation", "none");
  }
  const double mass = *layout.spacecraft.mass_kg;
  const Eigen::Matrix3d& inertia = *layout.spacecraft.inertia_kgm2;
  const double duty = s.firing_window_s / s.control_period_s;
  const Eigen::MatrixXd wrench = effectiveness_matrix(layout, geom::Space::kWrench);
  PolicyPlan plan;
  auto add = [&](const DpProblem& p) {
    check_dp_problem(p);
    for (std::size_t k = 0; k < plan.problems.size(); ++k) {
      if (plan.problems[k].key() == p.key()) return static_cast<int>(k);
    }
    plan.problems.push_back(p);
    return static_cast<int>(plan.problems.size()) - 1;
  };
  for (const SixDofChannel& c : channels) {
    const double u_max = duty * ChannelThrust(layout, c);  // Eq. 15's u_max = 0.2 u_on
    // Operative thrusters pushing each way along the force axis and turning each way about the
    // torque axis (2 each when all work): Eq. 15's bounds scale with them.
    // Operative thrusters pushing each way along the force axis and turning each way about the
    // torque axis (2 each when all work): Eq. 15's bounds scale with them (section 3.3, step 1).
    int force_plus = 0, force_minus = 0, torque_plus = 0, torque_minus = 0;
    for (int i : c.thrusters) {
      if (std::find(failed.begin(), failed.end(), i) != failed.end()) continue;
      (wrench(c.force_axis, i) > 0 ? force_plus : force_minus) += 1;
      (wrench(3 + c.torque_axis, i) > 0 ? torque_plus : torque_minus) += 1;
    }
    const bool faulty = force_plus + force_minus < static_cast<int>(c.thrusters.size());
    const double f = std::sqrt(3.0) * u_max, m = u_max * c.lever_arm_m;
    const std::string axis = kAxis[c.force_axis];
    plan.position[c.force_axis] =
        faulty ? add(Problem("failed-position-" + axis, s, s.failed_position, false, 1.0 / mass,
                             -f * force_minus, f * force_plus))
               : add(Problem("position", s, s.position, false, 1.0 / mass, -2 * f, 2 * f));
    const double j = inertia(c.torque_axis, c.torque_axis);
    const std::string turn = std::to_string(c.torque_axis + 1);
    plan.attitude[c.torque_axis] =
        faulty ? add(Problem("failed-attitude-" + turn, s, s.failed_attitude, true, 1.0 / j,
                             -m * torque_minus, m * torque_plus))
               : add(Problem("attitude-" + turn, s, s.attitude, true, 1.0 / j, -2 * m, 2 * m));
  }
  return plan;
}

// Settling bookkeeping of one channel, updated every step.
struct Tracker {
  double band = 0.0;
  double entered_s = 0.0;  // last time the error came (back) inside the band
  bool inside = false;
};

}  // namespace

Eigen::Vector3d eq16_angles_rad(const Eigen::Vector4d& q) {
  const double sign = q[0] < 0.0 ? -1.0 : 1.0;
  Eigen::Vector3d theta;
  for (int i = 0; i < 3; ++i) theta[i] = 2.0 * std::asin(std::clamp(sign * q[1 + i], -1.0, 1.0));
  return theta;
}

std::vector<SixDofChannel> six_dof_channels(const geom::Layout& layout) {
  const auto refuse = [&](const std::string& found) {
    throw geom::InputError(layout.source, "thrusters",
                           "a SPHERES-type layout: wrench columns that split into three channels, "
                           "each thruster pushing along one body axis and turning about another "
                           "with one lever arm per channel",
                           found);
  };
  if (!geom::has_space(layout, geom::Space::kWrench)) refuse("no force directions");
  const Eigen::MatrixXd w = geom::effectiveness_matrix(layout, geom::Space::kWrench);
  std::map<std::pair<int, int>, SixDofChannel> by_axes;
  for (int i = 0; i < layout.size(); ++i) {
    int force = -1, torque = -1;
    for (int r = 0; r < 3; ++r) {
      if (w(r, i) == 0.0) continue;
      if (force >= 0) refuse("thruster " + layout.thrusters[i].id + " pushes along two axes");
      force = r;
    }
    for (int r = 0; r < 3; ++r) {
      if (w(3 + r, i) == 0.0) continue;
      if (torque >= 0) refuse("thruster " + layout.thrusters[i].id + " turns about two axes");
      torque = r;
    }
    if (force < 0 || torque < 0) {
      refuse("thruster " + layout.thrusters[i].id + " without both a force and a torque");
    }
    SixDofChannel& c = by_axes[{force, torque}];
    c.force_axis = force;
    c.torque_axis = torque;
    const double arm = std::abs(w(3 + torque, i) / w(force, i));
    if (c.thrusters.empty()) c.lever_arm_m = arm;
    if (std::abs(arm - c.lever_arm_m) > 1e-9 * c.lever_arm_m) {
      refuse("thruster " + layout.thrusters[i].id + " with a different lever arm in its channel");
    }
    c.thrusters.push_back(i);
  }
  std::vector<SixDofChannel> channels;
  bool force_used[3] = {false, false, false}, torque_used[3] = {false, false, false};
  for (auto& [axes, c] : by_axes) {
    if (force_used[c.force_axis] || torque_used[c.torque_axis]) {
      refuse("two channels on body axis " + std::string(kAxis[c.force_axis]));
    }
    force_used[c.force_axis] = torque_used[c.torque_axis] = true;
    channels.push_back(c);
  }
  if (channels.size() != 3) refuse(std::to_string(channels.size()) + " channels");
  std::sort(channels.begin(), channels.end(), [](const SixDofChannel& a, const SixDofChannel& b) {
    return a.force_axis < b.force_axis;
  });
  return channels;
}

std::vector<DpProblem> six_dof_policy_problems(const geom::Layout& layout,
                                               const SixDofScenario& scenario) {
  check_six_dof_scenario(scenario, "scenario");
  const internal::ScenarioFailures failures = internal::scenario_failures(
      layout, scenario.failed_ids, scenario.stuck_on_ids, scenario.degraded_ids);
  const geom::Layout flown = geom::degraded_layout(layout, failures.degraded);
  return Plan(flown, scenario, six_dof_channels(flown), failures.uncommanded()).problems;
}

namespace {

// The scenario's DP policies, from the cache or computed; their load times go into `result`.
std::vector<DpPolicy> LoadPolicies(const PolicyPlan& plan, const SixDofScenario& s,
                                   const SixDofOptions& options, SixDofResult& result) {
  std::vector<DpPolicy> policies;
  for (std::size_t k = 0; s.control && k < plan.problems.size(); ++k) {
    const auto start = std::chrono::steady_clock::now();
    bool loaded = false;
    auto progress = [&](double f) {
      if (options.progress) options.progress("policies", (k + f) / plan.problems.size());
    };
    policies.push_back(cached_dp_policy(plan.problems[k], options.policy_cache_dir, options.threads,
                                        progress, &loaded));
    result.policies.push_back(
        {plan.problems[k].name, loaded,
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  }
  return policies;
}

// The initial state: rho, rho_dot in RSW, the attitude from the Eq. 16 angles relative to RSW
// (`q_RB` receives that relative attitude). Throws InputError for angles Eq. 16 cannot take.
State InitialState(const SixDofScenario& s, Eigen::Quaterniond& q_RB) {
  State x;
  x.rho = s.initial_position_m;
  x.rho_dot = s.initial_velocity_mps;
  Eigen::Vector3d qv;
  for (int i = 0; i < 3; ++i) qv[i] = std::sin(s.initial_angles_deg[i] * kDegree / 2.0);
  if (qv.squaredNorm() > 1.0) {
    throw geom::InputError("scenario", "initial_angles_deg",
                           "Eq. 16 angles with sum sin^2(theta_i / 2) <= 1", "more");
  }
  q_RB = Eigen::Quaterniond(std::sqrt(1.0 - qv.squaredNorm()), qv.x(), qv.y(), qv.z());
  const Eigen::Matrix3d dcm_IR = dcm_RI(target_state(s.orbit, 0.0)).transpose();
  x.q_NB = Eigen::Quaterniond(dcm_IR * q_RB.toRotationMatrix());
  x.q_NB.normalize();
  const Eigen::Vector3d omega_RI = omega_RI_I(target_state(s.orbit, 0.0));
  x.omega_B = s.initial_rate_radps + x.q_NB.conjugate() * omega_RI;
  return x;
}

Eigen::Matrix3d Cross(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Modified Rodrigues parameters of a rotation (w >= 0: |sigma| <= 1).
Eigen::Vector3d Mrp(const Eigen::Quaterniond& q) { return q.vec() / (1.0 + q.w()); }

// Set in LyapunovStep's result when no on-off set was admissible (above any thruster's bit).
constexpr std::uint32_t kInadmissible = 1u << 31;

// One step of the Lyapunov baseline at time t: the ideal wrench that makes the tracking error of
// the reference models decay like them, the switching vector, and the selection (bit i: thruster
// i on; kInadmissible when no set kept every component of the Lyapunov rate non-positive). The
// ideal force and torque (body frame) go to `force` and `torque` for the history.
//   position, RSW: e = rho - rho_m, w_R = m (rho_m'' - K1 e' - K2 e - f(rho, rho')), and
//   s_F = 2 C_BR (p12 e + p22 e') / m per axis (lyapunov_switching_weights with Q_1L);
//   attitude, MRPs sigma of body relative to RSW (sigma' = B(sigma) w_rel / 4):
//   sigma_des'' = sigma_m'' - K3 e' - K4 e, M = J w_B,des' + w_B x J w_B with
//   w_rel,des' = B^-1 (4 sigma_des'' - B' w_rel), w_B,des' = w_rel,des' - w_rel x w_RSW,B, and
//   s_M = J^-1 B^T (p12 e + p22 e') / 2 (Q_2L). The Lyapunov function, the sum of the axes'
//   quadratic forms, then has V' = -(Q terms) + s^T (w - w_ideal).
std::uint32_t LyapunovStep(const Plant& p, double t, const State& x, const LyapunovGains& k,
                           const ReferenceAxis (&position_model)[3],
                           const ReferenceAxis (&attitude_model)[3],
                           const LyapunovSelection& selection, Eigen::Vector3d& force,
                           Eigen::Vector3d& torque) {
  const TargetState target = target_state(p.orbit, t);
  const Eigen::Quaterniond q = AttitudeRelativeToRsw(target, x);
  const Eigen::Matrix3d dcm_BR = q.toRotationMatrix().transpose();
  // Position.
  const Eigen::Vector3d f = relative_acceleration_R(p.orbit, target, x.rho, x.rho_dot);
  Eigen::Vector3d ideal_R, switching_R;
  LyapunovDemand d;
  d.weight_force = k.position_weight;
  d.weight_torque = k.attitude_weight;
  for (int a = 0; a < 3; ++a) {
    const ReferenceAxis& m = position_model[a];
    const double e = x.rho[a] - m.x, e_dot = x.rho_dot[a] - m.v;
    const auto [p12, p22] = lyapunov_switching_weights(k.k1[a], k.k2[a], k.position_weight);
    switching_R[a] = p12 * e + p22 * e_dot;
    ideal_R[a] =
        p.mass_kg * (m.Acceleration(k.k1[a], k.k2[a]) - k.k1[a] * e_dot - k.k2[a] * e - f[a]);
  }
  force = dcm_BR * ideal_R;
  // Attitude.
  const Eigen::Vector3d w_rel = RateRelativeToRsw(target, x);
  const Eigen::Vector3d w_frame = x.q_NB.conjugate() * omega_RI_I(target);
  const Eigen::Vector3d sigma = Mrp(q);
  const Eigen::Matrix3d b = mrp_kinematics(sigma);
  const Eigen::Vector3d sigma_dot = 0.25 * b * w_rel;
  const Eigen::Matrix3d b_dot =
      -2.0 * sigma.dot(sigma_dot) * Eigen::Matrix3d::Identity() + 2.0 * Cross(sigma_dot) +
      2.0 * (sigma_dot * sigma.transpose() + sigma * sigma_dot.transpose());
  Eigen::Vector3d sigma_ddot_des, switching_sigma;
  for (int a = 0; a < 3; ++a) {
    const ReferenceAxis& m = attitude_model[a];
    const double e = sigma[a] - m.x, e_dot = sigma_dot[a] - m.v;
    const auto [p12, p22] = lyapunov_switching_weights(k.k3[a], k.k4[a], k.attitude_weight);
    switching_sigma[a] = p12 * e + p22 * e_dot;
    sigma_ddot_des[a] = m.Acceleration(k.k3[a], k.k4[a]) - k.k3[a] * e_dot - k.k4[a] * e;
  }
  const Eigen::Vector3d w_rel_dot = b.inverse() * (4.0 * sigma_ddot_des - b_dot * w_rel);
  const Eigen::Vector3d w_body_dot = w_rel_dot - w_rel.cross(w_frame);
  torque = p.inertia * w_body_dot + x.omega_B.cross(p.inertia * x.omega_B);
  // Switching vector and selection.
  d.s << 2.0 * (dcm_BR * switching_R) / p.mass_kg,
      0.5 * p.inverse_inertia * b.transpose() * switching_sigma;
  d.ideal << force, torque;
  const std::uint32_t mask = selection.select(d);
  return selection.admissible(mask, d) ? mask : mask | kInadmissible;
}

// Settling bands of x, y, z [m] then theta1..3 [deg]: the scenario's fraction of the initial
// error, at least its floors.
std::vector<Tracker> SettlingTrackers(const SixDofScenario& s, const Eigen::Vector3d& theta0) {
  std::vector<Tracker> trackers(6);
  for (int c = 0; c < 6; ++c) {
    const double initial =
        c < 3 ? std::abs(s.initial_position_m[c]) : std::abs(theta0[c - 3]) / kDegree;
    const double floor = c < 3 ? s.settling.position_floor_m : s.settling.attitude_floor_deg;
    trackers[c].band = std::max(s.settling.fraction * initial, floor);
  }
  return trackers;
}

}  // namespace

namespace {

// One flight of the scenario; `policies` are loaded into when empty (the DP controller), else
// used as they are.
SixDofResult FlyOnce(const geom::Layout& drawn, const SixDofScenario& s,
                     const SixDofOptions& options, std::vector<DpPolicy>& policies) {
  const internal::ScenarioFailures failures =
      internal::scenario_failures(drawn, s.failed_ids, s.stuck_on_ids, s.degraded_ids);
  // The layout as flown: degraded thrusters at their fraction for the whole run.
  const geom::Layout layout = geom::degraded_layout(drawn, failures.degraded);
  const std::vector<SixDofChannel> channels = six_dof_channels(layout);
  // Off and stuck-on thrusters are not commanded; only the off ones steer the side logic below.
  const std::vector<int> failed = failures.uncommanded();
  const PolicyPlan plan = Plan(layout, s, channels, failed);
  const int n = layout.size();

  const bool lyapunov = s.controller == SixDofController::kLyapunov;
  if (lyapunov && (!failures.off.empty() || !failures.stuck_on.empty())) {
    throw geom::InputError(
        "scenario", "controller",
        "\"dp\" when thrusters are failed or stuck on (the Lyapunov selection needs "
        "translation-only and rotation-only wrenches from every thruster: paper 2 section 3.4)",
        "\"lyapunov\" with " + std::to_string(failures.off.size() + failures.stuck_on.size()) +
            " failed or stuck-on thruster(s)");
  }
  if (lyapunov && n > 16) {
    throw geom::InputError(layout.source, "thrusters",
                           "at most 16 thrusters for the Lyapunov selection (it weighs every "
                           "on-off set)",
                           std::to_string(n));
  }

  SixDofResult result;
  result.layout = layout.name;
  result.scenario = s.name;
  result.controller = lyapunov ? "lyapunov" : "dp";
  for (int i : failures.off) result.failed_ids.push_back(layout.thrusters[i].id);
  for (int i : failures.stuck_on) result.stuck_on_ids.push_back(layout.thrusters[i].id);
  for (int i : failures.degraded) result.degraded_ids.push_back(layout.thrusters[i].id);

  const int levels = static_cast<int>(std::llround(s.firing_window_s / s.step_s));
  // A valve's minimum on-time (layout min_on_time_s): a shorter pulse is lengthened to it, as
  // Basilisk's thruster model does; it must fit in the firing window.
  const auto Number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return std::string(text);
  };
  std::vector<int> min_on_steps(n, 0);
  for (int i = 0; i < n; ++i) {
    if (!layout.thrusters[i].min_on_time_s) continue;
    min_on_steps[i] =
        static_cast<int>(std::ceil(*layout.thrusters[i].min_on_time_s / s.step_s - 1e-9));
    if (min_on_steps[i] > levels) {
      throw geom::InputError(layout.source, "thrusters[" + std::to_string(i) + "].min_on_time_s",
                             "a minimum on-time within the scenario's firing window (" +
                                 Number(s.firing_window_s) + " s)",
                             Number(*layout.thrusters[i].min_on_time_s) + " s");
    }
  }

  // Policies (cached on disk by their parameters).
  if (!lyapunov && policies.empty()) policies = LoadPolicies(plan, s, options, result);
  result.w_mf_failure = s.w_mf_failure;

  // Allocation: enum over the wrench columns of the operative thrusters, one block per channel,
  // thrust scaled to the period's mean (u_max = duty x u_on), levels of one step each.
  const double duty = s.firing_window_s / s.control_period_s;
  AllocationProblem problem = allocation_problem(layout, geom::Space::kWrench, failed);
  problem.max_thrust_N *= duty;
  std::map<double, std::unique_ptr<Allocator>> allocators;
  auto allocator_for = [&](double w_mf) -> const Allocator& {
    auto it = allocators.find(w_mf);
    if (it != allocators.end()) return *it->second;
    AllocatorOptions o;
    o.enum_levels = levels;
    o.enum_axis_weights = Eigen::VectorXd::Ones(6);
    for (const SixDofChannel& c : channels) {
      o.enum_axis_weights[3 + c.torque_axis] = w_mf / (c.lever_arm_m * c.lever_arm_m);
    }
    return *(allocators[w_mf] = make_allocator("enum", problem, o));
  };

  Plant plant;
  plant.orbit = s.orbit;
  plant.mass_kg = *layout.spacecraft.mass_kg;
  plant.inertia = *layout.spacecraft.inertia_kgm2;
  plant.inverse_inertia = plant.inertia.inverse();
  const Eigen::MatrixXd wrench = effectiveness_matrix(layout, geom::Space::kWrench);
  Eigen::VectorXd u_on(n);
  for (int i = 0; i < n; ++i) u_on[i] = layout.thrusters[i].max_thrust_N;
  // Stuck-on thrusters fire through every step: their wrench, a period's mean, is taken off the
  // policies' demand before allocation (the others' means are duty x u_on at most).
  std::vector<bool> stuck(n, false);
  Eigen::VectorXd stuck_wrench = Eigen::VectorXd::Zero(6);
  for (int i : failures.stuck_on) {
    stuck[i] = true;
    stuck_wrench += u_on[i] * wrench.col(i);
  }

  // Initial state: rho, rho_dot in RSW; the attitude from the Eq. 16 angles relative to RSW.
  Eigen::Quaterniond q_RB;
  State x = InitialState(s, q_RB);

  // Failure-side logic (section 3.3): per failed thruster, its body force axis and sign.
  struct FailedPush {
    int axis;
    double sign;
  };
  std::vector<FailedPush> pushes;
  for (int i : failures.off) {
    for (int r = 0; r < 3; ++r) {
      if (wrench(r, i) != 0.0) pushes.push_back({r, wrench(r, i) > 0 ? 1.0 : -1.0});
    }
  }
  bool good_side_reached = false;

  // The Lyapunov baseline (section 3.4, alloc/sim/README.md): reference models from the initial
  // state (zero initial tracking error) and the selection over the thrusters' full-thrust wrenches.
  std::optional<LyapunovSelection> selection;
  ReferenceAxis position_model[3], attitude_model[3];
  std::vector<int> held_steps(n, 0);  // steps a started pulse still has to run (min_on_time_s)
  long long lyapunov_steps = 0, inadmissible_steps = 0;
  if (lyapunov) {
    Eigen::MatrixXd columns(6, n);
    for (int i = 0; i < n; ++i) columns.col(i) = u_on[i] * wrench.col(i);
    selection.emplace(columns, std::vector<bool>(n, true));
    const Eigen::Vector3d sigma0 = Mrp(q_RB);
    const Eigen::Vector3d sigma0_dot = 0.25 * mrp_kinematics(sigma0) * s.initial_rate_radps;
    for (int a = 0; a < 3; ++a) {
      position_model[a] = {s.initial_position_m[a], s.initial_velocity_mps[a]};
      attitude_model[a] = {sigma0[a], sigma0_dot[a]};
    }
  }

  // Settling trackers: x, y, z [m] then theta1..3 [deg].
  std::vector<Tracker> trackers =
      SettlingTrackers(s, eq16_angles_rad(Eigen::Vector4d(q_RB.w(), q_RB.x(), q_RB.y(), q_RB.z())));

  const long long steps = std::llround(s.duration_s / s.step_s);
  const long long per_period = std::llround(s.control_period_s / s.step_s);
  const long long per_row = std::max(1LL, std::llround(s.output_interval_s / s.step_s));
  result.thrusters.resize(n);
  for (int i = 0; i < n; ++i) result.thrusters[i].id = layout.thrusters[i].id;
  std::vector<int> on_steps(n, 0);  // this period's on-time in steps
  std::vector<double> on_since(n, -1.0);
  Eigen::Vector3d force_command = Eigen::Vector3d::Zero(), torque_command = Eigen::Vector3d::Zero();
  double w_mf = failed.empty() ? s.w_mf : s.w_mf_failure;
  double previous_w_mf = w_mf;
  Eigen::Vector3d force_sum = Eigen::Vector3d::Zero(), torque_sum = Eigen::Vector3d::Zero();
  int sum_count = 0;
  double impulse = 0.0;
  std::vector<std::pair<double, double>> impulse_at;  // (t, impulse so far) per period
  // Error history per step for the after-settling maxima (6 channels, sampled per row).
  std::vector<std::array<double, 6>> errors;
  std::vector<double> error_times;

  // One history row at time t; target and q are the target's state and AttitudeRelativeToRsw then.
  auto record = [&](double t, const State& state, const TargetState& target,
                    const Eigen::Quaterniond& q) {
    SixDofHistory& h = result.history;
    const Eigen::Vector4d qw(q.w(), q.x(), q.y(), q.z());
    h.time_s.push_back(t);
    h.position_m.push_back(state.rho);
    h.velocity_mps.push_back(state.rho_dot);
    h.q_RB.push_back(qw);
    h.angles_deg.push_back(eq16_angles_rad(qw) / kDegree);
    h.rate_radps.push_back(RateRelativeToRsw(target, state));
    h.force_command_N.push_back(force_command);
    h.torque_command_Nm.push_back(torque_command);
    h.force_B_N.push_back(sum_count ? Eigen::Vector3d(force_sum / sum_count)
                                    : Eigen::Vector3d::Zero());
    h.torque_B_Nm.push_back(sum_count ? Eigen::Vector3d(torque_sum / sum_count)
                                      : Eigen::Vector3d::Zero());
    h.w_mf.push_back(w_mf);
    h.impulse_Ns.push_back(impulse);
    force_sum.setZero();
    torque_sum.setZero();
    sum_count = 0;
  };
  {
    const TargetState target0 = target_state(plant.orbit, 0.0);
    record(0.0, x, target0, AttitudeRelativeToRsw(target0, x));
  }

  std::string stop_reason;
  long long step = 0;
  for (; step < steps; ++step) {
    const double t = step * s.step_s;
    if (!lyapunov && s.control && step % per_period == 0) {
      // Control: policies on the RSW position channels and the Eq. 16 attitude channels.
      const TargetState target = target_state(plant.orbit, t);
      const Eigen::Quaterniond q = AttitudeRelativeToRsw(target, x);
      const Eigen::Vector3d theta = eq16_angles_rad(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()));
      const Eigen::Vector3d rate = RateRelativeToRsw(target, x);
      Eigen::Vector3d force_R;
      for (int a = 0; a < 3; ++a) {
        force_R[a] = policies[plan.position[a]].action(x.rho[a], x.rho_dot[a]);
        torque_command[a] = policies[plan.attitude[a]].action(theta[a], rate[a]);
      }
      const Eigen::Matrix3d dcm_BR = q.toRotationMatrix().transpose();
      force_command = dcm_BR * force_R;
      if (!pushes.empty()) {
        const Eigen::Vector3d rho_B = dcm_BR * x.rho;
        bool bad_side = false;
        for (const FailedPush& p : pushes) {
          if (p.sign * rho_B[p.axis] < -s.switch_margin_m) good_side_reached = true;
          if (p.sign * rho_B[p.axis] > 0.0) bad_side = true;
        }
        w_mf = good_side_reached || !bad_side ? s.w_mf_failure : s.w_mf_suspend;
        // Holding at the target: attitude first (the faulty channel cannot nudge the position in
        // its weak direction without a torque that only a force the other way undoes).
        if (x.rho.norm() < s.hold_distance_m) w_mf = s.w_mf_hold;
        if (w_mf != previous_w_mf) ++result.w_mf_switches;
        previous_w_mf = w_mf;
      }
      Eigen::VectorXd desired(6);
      desired << force_command, torque_command;
      const Allocation a = allocator_for(w_mf).allocate(desired - stuck_wrench);
      for (int i = 0; i < n; ++i) {
        on_steps[i] =
            problem.max_thrust_N[i] > 0.0
                ? static_cast<int>(std::lround(a.thrust_N[i] / problem.max_thrust_N[i] * levels))
                : 0;
        if (on_steps[i] > 0) on_steps[i] = std::max(on_steps[i], min_on_steps[i]);
      }
    }
    // Pulse modulation: thruster i is on for the first on_steps[i] steps of the period.
    const long long in_period = step % per_period;
    std::uint32_t chosen = 0;  // the Lyapunov selection of this step
    if (lyapunov && s.control && in_period < levels) {
      chosen = LyapunovStep(plant, t, x, s.lyapunov, position_model, attitude_model, *selection,
                            force_command, torque_command);
      ++lyapunov_steps;
      if (chosen & kInadmissible) ++inadmissible_steps;
      chosen &= ~kInadmissible;
      // A started pulse runs for the valve's minimum on-time; one that would not fit in the
      // window is not started.
      for (int i = 0; i < n; ++i) {
        const bool picked = chosen >> i & 1u;
        if (held_steps[i] > 0) {
          chosen |= 1u << i;
        } else if (picked && in_period + min_on_steps[i] > levels) {
          chosen &= ~(1u << i);
        } else if (picked) {
          held_steps[i] = min_on_steps[i];
        }
        if (held_steps[i] > 0) --held_steps[i];
      }
    }
    Eigen::Vector3d force_B = Eigen::Vector3d::Zero(), torque_B = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      const bool on = stuck[i] || (lyapunov ? (chosen >> i & 1u) != 0 : in_period < on_steps[i]);
      SixDofThrusterUse& use = result.thrusters[i];
      if (on) {
        force_B += u_on[i] * wrench.col(i).head<3>();
        torque_B += u_on[i] * wrench.col(i).tail<3>();
        use.on_time_s += s.step_s;
        use.impulse_Ns += u_on[i] * s.step_s;
        impulse += u_on[i] * s.step_s;
        if (on_since[i] < 0.0) {
          on_since[i] = t;
          ++use.pulses;
        }
      } else if (on_since[i] >= 0.0) {
        use.firings.emplace_back(on_since[i], t);
        on_since[i] = -1.0;
      }
    }
    force_sum += force_B;
    torque_sum += torque_B;
    ++sum_count;
    x = Step(plant, t, x, force_B, torque_B, s.step_s);
    if (lyapunov) {
      for (int a = 0; a < 3; ++a) {
        position_model[a].Advance(s.lyapunov.k1[a], s.lyapunov.k2[a], s.step_s);
        attitude_model[a].Advance(s.lyapunov.k3[a], s.lyapunov.k4[a], s.step_s);
      }
    }
    const double t_next = (step + 1) * s.step_s;
    if (step % per_period == per_period - 1) impulse_at.emplace_back(t_next, impulse);

    // Settling and divergence.
    const TargetState target_next = target_state(plant.orbit, t_next);
    const Eigen::Quaterniond q = AttitudeRelativeToRsw(target_next, x);
    const Eigen::Vector3d theta =
        eq16_angles_rad(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z())) / kDegree;
    std::array<double, 6> e{};
    for (int c = 0; c < 6; ++c) {
      e[c] = c < 3 ? std::abs(x.rho[c]) : std::abs(theta[c - 3]);
      const bool inside = e[c] <= trackers[c].band;
      if (inside && !trackers[c].inside) trackers[c].entered_s = t_next;
      trackers[c].inside = inside;
    }
    if ((step + 1) % per_row == 0 || step + 1 == steps) {
      errors.push_back(e);
      error_times.push_back(t_next);
    }
    if (!std::isfinite(x.rho.norm()) || x.rho.norm() > s.settling.divergence_distance_m) {
      stop_reason = "diverged: the distance to the target passed " +
                    std::to_string(static_cast<int>(s.settling.divergence_distance_m)) + " m";
    } else if (!std::isfinite(x.omega_B.norm()) ||
               x.omega_B.norm() > s.settling.divergence_rate_radps) {
      stop_reason = "diverged: the body rate passed the divergence limit";
    }
    if ((step + 1) % per_row == 0 || step + 1 == steps || !stop_reason.empty()) {
      record(t_next, x, target_next, q);
    }
    if (options.progress && (step + 1) % (std::max(1LL, steps / 100)) == 0) {
      options.progress("simulation", static_cast<double>(step + 1) / steps);
    }
    if (!stop_reason.empty()) {
      ++step;
      break;
    }
  }
  const double end = std::min(steps, step) * s.step_s;
  for (int i = 0; i < n; ++i) {
    if (on_since[i] >= 0.0) result.thrusters[i].firings.emplace_back(on_since[i], end);
  }
  result.duration_s = end;
  result.total_impulse_Ns = impulse;
  if (lyapunov_steps > 0) {
    result.lyapunov_inadmissible_share = static_cast<double>(inadmissible_steps) / lyapunov_steps;
  }

  // Verdict.
  static const char* const kNames[6] = {"x", "y", "z", "theta1", "theta2", "theta3"};
  bool all = stop_reason.empty();
  double settle = 0.0;
  std::string unsettled;
  for (int c = 0; c < 6; ++c) {
    ChannelSettling ch;
    ch.name = kNames[c];
    ch.band = trackers[c].band;
    ch.final_error = errors.empty() ? 0.0 : errors.back()[c];
    if (trackers[c].inside && end - trackers[c].entered_s >= s.settling.hold_s) {
      ch.settling_time_s = trackers[c].entered_s;
      settle = std::max(settle, trackers[c].entered_s);
      for (std::size_t k = 0; k < errors.size(); ++k) {
        if (error_times[k] >= trackers[c].entered_s) {
          ch.max_error_after_settling = std::max(ch.max_error_after_settling, errors[k][c]);
        }
      }
    } else {
      all = false;
      unsettled += (unsettled.empty() ? "" : ", ") + ch.name;
    }
    result.channels.push_back(ch);
  }
  result.impulse_to_settling_Ns = impulse;
  if (all) {
    result.settling_time_s = settle;
    for (const auto& [t, j] : impulse_at) {
      if (t <= settle + 10.0) result.impulse_to_settling_Ns = j;
    }
    for (std::size_t k = 0; k < errors.size(); ++k) {
      if (error_times[k] < settle) continue;
      for (int c = 0; c < 3; ++c) {
        result.max_position_error_after_settling_m =
            std::max(result.max_position_error_after_settling_m, errors[k][c]);
        result.max_attitude_error_after_settling_deg =
            std::max(result.max_attitude_error_after_settling_deg, errors[k][3 + c]);
      }
    }
  }
  {
    result.late_window_start_s = 0.75 * end;
    double position = 0.0, attitude = 0.0;
    int count = 0;
    for (std::size_t k = 0; k < errors.size(); ++k) {
      if (error_times[k] < result.late_window_start_s) continue;
      const double rho = std::sqrt(errors[k][0] * errors[k][0] + errors[k][1] * errors[k][1] +
                                   errors[k][2] * errors[k][2]);
      const double theta = std::max({errors[k][3], errors[k][4], errors[k][5]});
      position += rho;
      attitude += theta;
      result.late_position_error_max_m = std::max(result.late_position_error_max_m, rho);
      result.late_attitude_error_max_deg = std::max(result.late_attitude_error_max_deg, theta);
      ++count;
    }
    if (count > 0) {
      result.late_position_error_mean_m = position / count;
      result.late_attitude_error_mean_deg = attitude / count;
    }
  }
  result.final_position_error_m = x.rho.norm();
  {
    const Eigen::Quaterniond q = AttitudeRelativeToRsw(target_state(plant.orbit, end), x);
    result.final_attitude_error_deg = 2.0 * std::atan2(q.vec().norm(), std::abs(q.w())) / kDegree;
  }
  result.passed = all;
  char buffer[200];
  if (!stop_reason.empty()) {
    result.reason = stop_reason;
  } else if (all) {
    std::snprintf(buffer, sizeof buffer,
                  "every position and attitude channel settled inside its band by %.1f s and "
                  "stayed there to the end (%.0f s)",
                  settle, end);
    result.reason = buffer;
  } else {
    result.reason = "never settled: channel(s) " + unsettled +
                    " not inside their band for the last " +
                    std::to_string(static_cast<int>(s.settling.hold_s)) + " s";
  }
  return result;
}

}  // namespace

SixDofResult simulate_six_dof(const geom::Layout& drawn, const SixDofScenario& s,
                              const SixDofOptions& options) {
  check_six_dof_scenario(s, "scenario");
  std::vector<DpPolicy> policies;
  if (s.w_mf_failure_tries.empty() || s.failed_ids.empty() ||
      s.controller == SixDofController::kLyapunov) {
    return FlyOnce(drawn, s, options, policies);
  }
  // Paper 2 tunes W_mf per failure case: each value in turn until a run passes (the policies
  // once: they do not depend on W_mf).
  SixDofScenario flown = s;
  flown.w_mf_failure_tries.clear();
  SixDofResult result;
  std::vector<PolicyUse> loads;
  for (std::size_t k = 0; k < s.w_mf_failure_tries.size(); ++k) {
    flown.w_mf_failure = s.w_mf_failure_tries[k];
    result = FlyOnce(drawn, flown, options, policies);
    if (k == 0) loads = result.policies;
    result.policies = loads;
    result.w_mf_tries = static_cast<int>(k) + 1;
    if (result.passed) break;
  }
  return result;
}

}  // namespace thrustspace::alloc::sim
