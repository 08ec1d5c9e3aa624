#include "alloc/sim/baseline_sweep.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <random>
#include <stdexcept>

#include "geom/input_error.h"
#include "geom/parallel.h"

namespace thrustspace::alloc::sim {
namespace {

BaselineRun Summary(const SixDofResult& r) {
  BaselineRun run;
  run.passed = r.passed;
  run.reason = r.reason;
  run.settling_time_s = r.settling_time_s;
  run.impulse_to_settling_Ns = r.impulse_to_settling_Ns;
  run.total_impulse_Ns = r.total_impulse_Ns;
  run.max_position_error_after_settling_m = r.max_position_error_after_settling_m;
  run.max_attitude_error_after_settling_deg = r.max_attitude_error_after_settling_deg;
  run.lyapunov_inadmissible_share = r.lyapunov_inadmissible_share;
  return run;
}

// A folder for the policies of one sweep, removed with it.
class TemporaryFolder {
 public:
  TemporaryFolder() {
    std::random_device random;
    path_ = (std::filesystem::temp_directory_path() /
             ("thrustspace-policies-" + std::to_string(random()) + std::to_string(random())))
                .string();
    std::filesystem::create_directories(path_);
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

LyapunovGains fit_lyapunov_gains(const SixDofResult& dp, const LyapunovGains& start, double step_s,
                                 std::vector<double>* rms) {
  const SixDofHistory& h = dp.history;
  if (h.time_s.size() < 2) throw std::invalid_argument("fit_lyapunov_gains: a run's history");
  LyapunovGains fitted = start;
  if (rms) rms->clear();
  const std::size_t rows = h.time_s.size();
  const std::vector<double>& times = h.time_s;
  // The MRPs' initial rate sigma' = B(sigma) omega / 4 from the first row's relative body rate.
  const Eigen::Vector4d& q0 = h.q_RB[0];
  const Eigen::Vector3d sigma0 = q0.tail<3>() / (1.0 + q0[0]);
  const Eigen::Vector3d sigma0_dot = 0.25 * mrp_kinematics(sigma0) * h.rate_radps[0];
  for (int part = 0; part < 2; ++part) {
    for (int a = 0; a < 3; ++a) {
      std::vector<double> x(rows);
      for (std::size_t i = 0; i < x.size(); ++i) {
        const Eigen::Vector4d& q = h.q_RB[i];
        x[i] = part == 0 ? h.position_m[i][a] : q[1 + a] / (1.0 + q[0]);  // MRPs, w >= 0
      }
      double& k_damp = part == 0 ? fitted.k1[a] : fitted.k3[a];
      double& k_stiff = part == 0 ? fitted.k2[a] : fitted.k4[a];
      const ReferenceFit fit = fit_reference_axis(
          times, x, part == 0 ? h.velocity_mps[0][a] : sigma0_dot[a], k_damp, k_stiff, step_s);
      k_damp = fit.k1;
      k_stiff = fit.k2;
      if (rms) rms->push_back(fit.rms);
    }
  }
  return fitted;
}

std::vector<BaselinePoint> sweep_initial_distance(
    const geom::Layout& layout, const SixDofScenario& scenario,
    const std::vector<double>& distances, const SixDofOptions& six_dof,
    const std::function<void(std::size_t, std::size_t)>& progress) {
  check_six_dof_scenario(scenario, "scenario");
  if (distances.empty()) {
    throw geom::InputError("sweep_initial_distance", "distances", "at least one distance", "none");
  }
  for (double r : distances) {
    geom::require(r > 0.0 && r <= 1e4, "sweep_initial_distance", "distances",
                  "distances in (0, 1e4] [m]", r);
  }
  if (!scenario.failed_ids.empty() || !scenario.stuck_on_ids.empty()) {
    throw geom::InputError("scenario", "failures",
                           "no failed or stuck-on thrusters (the Lyapunov baseline flies a fully "
                           "actuated spacecraft only: paper 2 section 3.4)",
                           "some");
  }
  const Eigen::Vector3d direction = scenario.initial_position_m;
  const double scale = direction.cwiseAbs().maxCoeff();
  if (scale == 0.0) {
    throw geom::InputError("scenario", "initial_position_m",
                           "a start away from the target (the sweep scales its direction)",
                           "(0, 0, 0)");
  }
  six_dof_policy_problems(layout, scenario);  // not SPHERES-type, no mass: before any run

  std::optional<TemporaryFolder> temporary;
  SixDofOptions quiet = six_dof;
  quiet.progress = nullptr;
  if (quiet.policy_cache_dir.empty()) {
    temporary.emplace();
    quiet.policy_cache_dir = temporary->path();
  }
  std::vector<BaselinePoint> points(distances.size());
  const std::size_t runs = 2 * distances.size();
  std::size_t done = 0;
  std::mutex progress_mutex;
  const auto fly = [&](std::size_t k) {
    BaselinePoint& point = points[k / 2];
    point.distance_m = distances[k / 2];
    point.initial_position_m = distances[k / 2] / scale * direction;
    SixDofScenario flown = scenario;
    flown.initial_position_m = point.initial_position_m;
    const bool dp = k % 2 == 0;
    flown.controller = dp ? SixDofController::kDynamicProgramming : SixDofController::kLyapunov;
    (dp ? point.dp : point.lyapunov) = Summary(simulate_six_dof(layout, flown, quiet));
    const std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    if (progress) progress(done, runs);
  };
  fly(0);  // the policies into the cache, once
  geom::parallel_for(runs - 1, six_dof.threads, [&](std::size_t k) { fly(k + 1); });
  for (BaselinePoint& p : points) {
    if (p.dp.settling_time_s && p.lyapunov.settling_time_s && p.dp.impulse_to_settling_Ns > 0.0) {
      p.impulse_ratio = p.lyapunov.impulse_to_settling_Ns / p.dp.impulse_to_settling_Ns;
    }
  }
  return points;
}

}  // namespace thrustspace::alloc::sim
