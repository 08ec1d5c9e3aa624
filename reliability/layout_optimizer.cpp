#include "reliability/layout_optimizer.h"

#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/batch_evaluators/thread_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/utils/multi_objective.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <set>

#include "geom/audit.h"
#include "geom/input_error.h"

namespace thrustspace::reliability {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Evaluation {
  int redundancy_level = -1;
  uint64_t small_subsets = 0;           // failure subsets of at most K thrusters
  uint64_t small_subsets_defeated = 0;  // of those, the ones that leave the layout inactive
  std::vector<uint64_t> active;
  double reliability = 0.0;
  std::optional<double> required_thrust_N;
};

Evaluation Evaluate(const std::vector<double>& x, const OptimizerOptions& o) {
  const geom::Layout layout = layout_from_variables(x, o);
  geom::AuditOptions audit_options;
  audit_options.sphere_radius = o.sphere_radius_Nm;
  audit_options.tolerate = o.redundancy;
  audit_options.threads = 1;  // the batch evaluator parallelises across layouts
  const geom::AuditSummary s = geom::audit(layout, audit_options);
  Evaluation e;
  e.redundancy_level = s.redundancy_level;
  e.active = s.active_states_by_failures;
  e.reliability = reliability_from_active_states(
      e.active, o.thrusters, std::exp(-o.failure_rate_per_s * o.duration_s));
  e.required_thrust_N = s.required_thrust_N;
  for (int k = 0; k <= o.redundancy && k < static_cast<int>(e.active.size()); ++k) {
    e.small_subsets += s.subsets_by_failures[k];
    e.small_subsets_defeated += s.subsets_by_failures[k] - s.active_states_by_failures[k];
  }
  return e;
}

// The pagmo user-defined problem: continuous angles first, the z sides as integers last.
struct LayoutProblem {
  OptimizerOptions options;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    const Evaluation e = Evaluate(x, options);
    if (e.redundancy_level < options.redundancy || !e.required_thrust_N) {
      // Worse than every feasible layout, and graded by how many failure subsets of at most K
      // thrusters still defeat it, so that the search is led towards the feasible region.
      const double share = static_cast<double>(e.small_subsets_defeated) /
                           static_cast<double>(std::max<uint64_t>(e.small_subsets, 1));
      return {1.0 + share, 1e6 * (1.0 + share)};
    }
    return {1.0 - e.reliability, *e.required_thrust_N};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    const int n = options.thrusters;
    pagmo::vector_double lo, hi;
    for (int i = 0; i < n; ++i) {
      lo.insert(lo.end(), {-kPi, -kPi / 2, -kPi});
      hi.insert(hi.end(), {kPi, kPi / 2, kPi});
    }
    for (int i = 0; i < n; ++i) {
      lo.push_back(0.0);
      hi.push_back(1.0);
    }
    return {lo, hi};
  }
  pagmo::vector_double::size_type get_nobj() const { return 2; }
  pagmo::vector_double::size_type get_nix() const { return options.thrusters; }
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::constant; }
  std::string get_name() const { return "thrustspace layout (reliability, required thrust)"; }
};

void Check(bool ok, const std::string& flag, const std::string& expected, double found) {
  if (!ok) {
    char text[64];
    std::snprintf(text, sizeof text, "%.9g", found);
    throw geom::InputError(flag, "", expected, text);
  }
}

}  // namespace

double reliability_from_active_states(const std::vector<uint64_t>& active, int thrusters, double r) {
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
  Check(o.thrusters >= 4 && o.thrusters <= 16, "--thrusters", "4..16 thrusters (every failure subset is audited per layout)", o.thrusters);
  Check(o.redundancy >= 0 && o.redundancy < o.thrusters - 3, "--redundancy",
        "a level in [0, thrusters - 4]", o.redundancy);
  Check(o.sphere_radius_Nm > 0.0, "--sphere", "a radius > 0 [N·m]", o.sphere_radius_Nm);
  Check(o.radius_m > 0.0 && o.radius_m <= 1e3, "--radius", "a radius in (0, 1e3] [m]", o.radius_m);
  Check(o.z_arm_m >= 0.0 && o.z_arm_m <= 1e3, "--z-arm", "an arm in [0, 1e3] [m]", o.z_arm_m);
  Check(o.population >= 8 && o.population % 4 == 0 && o.population <= 100000, "--population",
        "a multiple of 4 in [8, 100000] (NSGA-II)", o.population);
  Check(o.generations >= 1 && o.generations <= 100000, "--generations", "1..100000", o.generations);
  // Each evaluation audits every failure subset of a layout (2^n of them): bound the whole run.
  const double evaluations = static_cast<double>(o.population) * (o.generations + 1.0);
  Check(evaluations <= kMaxOptimizerEvaluations, "--generations",
        "population x (generations + 1) <= 1e6 layout evaluations (each audits 2^n failure "
        "subsets; the paper's budget is 500 x 25); found " + std::to_string(o.population) + " x " +
            std::to_string(o.generations + 1) + " =",
        evaluations);
  Check(o.threads >= 0 && o.threads <= 1024, "--threads", "0 (all) .. 1024", o.threads);
  Check(o.polish_evaluations >= 0 && o.polish_evaluations <= 10000000, "--polish",
        "0..1e7 evaluations", o.polish_evaluations);
  Check(std::isfinite(o.failure_rate_per_s) && o.failure_rate_per_s >= 0.0 && o.failure_rate_per_s <= 1e3,
        "--failure-rate", "a rate in [0, 1e3] [1/s]", o.failure_rate_per_s);
  Check(std::isfinite(o.duration_s) && o.duration_s > 0.0 && o.duration_s <= 1e10, "--duration",
        "a duration in (0, 1e10] [s]", o.duration_s);
}

OptimizerResult optimize_layout(const OptimizerOptions& o) {
  check_optimizer_options(o);

  std::unique_ptr<tbb::global_control> threads;
  if (o.threads > 0) {
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                   static_cast<std::size_t>(o.threads));
  }
  LayoutProblem udp;
  udp.options = o;
  udp.options.on_generation = nullptr;
  const pagmo::problem problem{udp};
  const pagmo::bfe evaluator{pagmo::thread_bfe{}};
  // Paper 1 Table 3: crossover fraction 0.8; mutation one variable per individual on average.
  pagmo::nsga2 algorithm(1u, o.crossover, 10.0, 1.0 / (4.0 * o.thrusters), 20.0, o.seed);
  algorithm.set_bfe(evaluator);
  pagmo::population population(problem, evaluator, static_cast<pagmo::population::size_type>(o.population),
                               o.seed);
  for (int g = 0; g < o.generations; ++g) {
    population = algorithm.evolve(population);
    if (o.on_generation) {
      double best = 0.0;
      for (const auto& f : population.get_f()) {
        if (f[0] <= 1.0) best = std::max(best, 1.0 - f[0]);
      }
      o.on_generation(g + 1, o.generations, best);
    }
  }

  OptimizerResult result;
  result.evaluations = population.get_problem().get_fevals();
  std::vector<pagmo::vector_double> xs = population.get_x();
  std::vector<pagmo::vector_double> fs = population.get_f();

  // Polish: (1+1)-ES with the 1/5 success rule on the continuous variables of the most reliable
  // feasible member (ties: the lowest thrust), accepting only moves that keep its reliability.
  if (o.polish_evaluations > 0) {
    std::size_t best = fs.size();
    for (std::size_t k = 0; k < fs.size(); ++k) {
      if (fs[k][0] <= 1.0 && (best == fs.size() || fs[k] < fs[best])) best = k;
    }
    if (best < fs.size()) {
      std::mt19937_64 rng(o.seed * 0x9E3779B97F4A7C15ull + 7);
      std::normal_distribution<double> normal(0.0, 1.0);
      pagmo::vector_double x = xs[best], f = fs[best];
      double sigma = 0.05;
      int successes = 0;
      const auto [lo, hi] = udp.get_bounds();
      for (int k = 1; k <= o.polish_evaluations; ++k) {
        pagmo::vector_double y = x;
        for (int v = 0; v < 3 * o.thrusters; ++v) {
          y[v] = std::clamp(y[v] + sigma * normal(rng), lo[v], hi[v]);
        }
        const pagmo::vector_double g = udp.fitness(y);
        ++result.polish_evaluations;
        if (g[0] <= f[0] && g[1] < f[1]) {
          x = y, f = g;
          ++successes;
        }
        if (k % 20 == 0) {
          sigma *= successes > 4 ? 1.5 : 0.7;
          sigma = std::clamp(sigma, 1e-6, 0.5);
          successes = 0;
        }
      }
      xs.push_back(x);
      fs.push_back(f);
    }
  }

  std::vector<pagmo::vector_double> feasible_f;
  std::vector<std::size_t> feasible_index;
  for (std::size_t k = 0; k < fs.size(); ++k) {
    if (fs[k][0] <= 1.0) {
      feasible_f.push_back(fs[k]);
      feasible_index.push_back(k);
      result.feasible_points.emplace_back(1.0 - fs[k][0], fs[k][1]);
    }
  }
  result.feasible_in_final_population = static_cast<int>(feasible_f.size());
  if (feasible_f.empty()) return result;
  const auto front = pagmo::non_dominated_front_2d(feasible_f);
  std::vector<std::size_t> chosen;
  for (auto k : front) chosen.push_back(feasible_index[k]);
  std::sort(chosen.begin(), chosen.end(), [&](std::size_t a, std::size_t b) {
    return fs[a] != fs[b] ? fs[a] < fs[b] : xs[a] < xs[b];
  });
  std::set<pagmo::vector_double> seen;
  for (std::size_t k : chosen) {
    if (!seen.insert(fs[k]).second) continue;  // one layout per objective pair
    const Evaluation e = Evaluate(xs[k], o);
    OptimizedLayout out;
    out.variables = xs[k];
    out.layout = layout_from_variables(xs[k], o);
    out.redundancy_level = e.redundancy_level;
    out.active_states_by_failures = e.active;
    for (uint64_t a : e.active) out.active_states += a;
    out.reliability = e.reliability;
    out.required_thrust_N = *e.required_thrust_N;
    for (geom::Thruster& t : out.layout.thrusters) t.max_thrust_N = out.required_thrust_N;
    result.front.push_back(std::move(out));
  }
  return result;
}

}  // namespace thrustspace::reliability
