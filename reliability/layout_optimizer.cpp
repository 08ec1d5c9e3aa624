#include "reliability/layout_optimizer.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "geom/input_error.h"
#include "geom/plugin.h"
#include "reliability/internal/nsga2_plugin.h"

namespace thrustspace::reliability {
namespace {

void Check(bool ok, const std::string& flag, const std::string& expected, double found) {
  if (!ok) {
    char text[64];
    std::snprintf(text, sizeof text, "%.9g", found);
    throw geom::InputError(flag, "", expected, text);
  }
}

}  // namespace

double reliability_from_active_states(const std::vector<uint64_t>& active, int thrusters,
                                      double r) {
  double total = 0.0;
  for (std::size_t k = 0; k < active.size(); ++k) {
    total += static_cast<double>(active[k]) * std::pow(r, thrusters - static_cast<int>(k)) *
             std::pow(1.0 - r, static_cast<double>(k));
  }
  return total;
}

geom::Layout layout_from_variables(const std::vector<double>& x, const OptimizerOptions& o) {
  const int n = o.thrusters;
  geom::Layout layout;
  layout.name = "optimized";
  layout.source = "optimizer";
  layout.mission.duration_s = o.duration_s;
  layout.mission.required_torque_Nm = o.sphere_radius_Nm;
  layout.mission.redundancy_level = o.redundancy;
  for (int i = 0; i < n; ++i) {
    const double theta = x[3 * i], alpha = x[3 * i + 1], beta = x[3 * i + 2];
    const double z = x[3 * n + i] >= 0.5 ? o.z_arm_m : -o.z_arm_m;
    geom::Thruster t;
    t.id = std::to_string(i + 1);
    t.r_TB_B_m = Eigen::Vector3d(o.radius_m * std::cos(theta), o.radius_m * std::sin(theta), z);
    t.u_T_B = Eigen::Vector3d(std::cos(alpha) * std::cos(beta), std::cos(alpha) * std::sin(beta),
                              std::sin(alpha));
    t.max_thrust_N = 1.0;
    t.min_thrust_N = 0.0;
    t.failure_rate_per_s = o.failure_rate_per_s;
    layout.thrusters.push_back(t);
  }
  return layout;
}

void check_optimizer_options(const OptimizerOptions& o) {
  Check(o.thrusters >= 4 && o.thrusters <= 16, "OptimizerOptions::thrusters",
        "4..16 thrusters (every failure subset is audited per layout)", o.thrusters);
  Check(o.redundancy >= 0 && o.redundancy < o.thrusters - 3, "OptimizerOptions::redundancy",
        "a level in [0, thrusters - 4]", o.redundancy);
  Check(o.sphere_radius_Nm > 0.0, "OptimizerOptions::sphere_radius_Nm", "a radius > 0 [N·m]",
        o.sphere_radius_Nm);
  Check(o.radius_m > 0.0 && o.radius_m <= 1e3, "OptimizerOptions::radius_m",
        "a radius in (0, 1e3] [m]", o.radius_m);
  Check(o.z_arm_m >= 0.0 && o.z_arm_m <= 1e3, "OptimizerOptions::z_arm_m", "an arm in [0, 1e3] [m]",
        o.z_arm_m);
  Check(o.population >= 8 && o.population % 4 == 0 && o.population <= 100000,
        "OptimizerOptions::population", "a multiple of 4 in [8, 100000] (NSGA-II)", o.population);
  Check(o.generations >= 1 && o.generations <= 100000, "OptimizerOptions::generations", "1..100000",
        o.generations);
  // Each evaluation audits every failure subset of a layout (2^n of them): bound the whole run.
  const double evaluations = static_cast<double>(o.population) * (o.generations + 1.0);
  Check(evaluations <= kMaxOptimizerEvaluations, "OptimizerOptions::generations",
        "population x (generations + 1) <= 1e6 layout evaluations (each audits 2^n failure "
        "subsets; the paper's budget is 500 x 25); found " +
            std::to_string(o.population) + " x " + std::to_string(o.generations + 1) + " =",
        evaluations);
  Check(o.threads >= 0 && o.threads <= 1024, "OptimizerOptions::threads", "0 (all) .. 1024",
        o.threads);
  Check(o.polish_evaluations >= 0 && o.polish_evaluations <= 10000000,
        "OptimizerOptions::polish_evaluations", "0..1e7 evaluations", o.polish_evaluations);
  Check(std::isfinite(o.failure_rate_per_s) && o.failure_rate_per_s >= 0.0 &&
            o.failure_rate_per_s <= 1e3,
        "OptimizerOptions::failure_rate_per_s", "a rate in [0, 1e3] [1/s]", o.failure_rate_per_s);
  Check(std::isfinite(o.duration_s) && o.duration_s > 0.0 && o.duration_s <= 1e10,
        "OptimizerOptions::duration_s", "a duration in (0, 1e10] [s]", o.duration_s);
}

OptimizerResult optimize_layout(const OptimizerOptions& o) {
  check_optimizer_options(o);
  // NSGA-II lives in a plugin (pagmo2, Boost and TBB are loaded only here:
  // internal/nsga2_plugin.h).
  static const auto run = [] {
    std::string error;
    void* entry =
        geom::plugin_entry(internal::kNsga2PluginFile, internal::kNsga2PluginEntry,
                           reinterpret_cast<const void*>(&check_optimizer_options), error);
    return std::make_pair(reinterpret_cast<internal::Nsga2Entry>(entry), error);
  }();
  if (run.first == nullptr) throw std::runtime_error("optimize_layout: " + run.second);
  OptimizerResult result;
  std::exception_ptr failure;
  run.first(o, result, failure);
  if (failure) std::rethrow_exception(failure);
  return result;
}

}  // namespace thrustspace::reliability
