// The NSGA-II layout search of optimize_layout (reliability/layout_optimizer.h), built as the
// plugin libthrustspace_nsga2.so so that pagmo2, Boost and TBB are loaded only when it runs.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/batch_evaluators/thread_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/utils/multi_objective.hpp>
#include <random>
#include <set>

#include "geom/audit.h"
#include "reliability/internal/nsga2_plugin.h"
#include "reliability/layout_optimizer.h"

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
  e.reliability = reliability_from_active_states(e.active, o.thrusters,
                                                 std::exp(-o.failure_rate_per_s * o.duration_s));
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

// pagmo's user-defined batch evaluator over OptimizerOptions::batch_evaluator: the population's
// decision vectors (flattened by pagmo) in, their fitnesses (flattened) out; each fitness from the
// problem's own UDP, so that pagmo's evaluation counter moves once per vector (in pagmo's bfe).
struct HookBfe {
  OptimizerOptions::BatchEvaluator hook;

  pagmo::vector_double operator()(const pagmo::problem& p, const pagmo::vector_double& dvs) const {
    const std::size_t dim = p.get_nx();
    const std::size_t count = dim ? dvs.size() / dim : 0;
    std::vector<std::vector<double>> xs(count);
    for (std::size_t k = 0; k < count; ++k) {
      xs[k].assign(dvs.begin() + static_cast<std::ptrdiff_t>(k * dim),
                   dvs.begin() + static_cast<std::ptrdiff_t>((k + 1) * dim));
    }
    const LayoutProblem* udp = p.extract<LayoutProblem>();
    const std::vector<std::vector<double>> fs =
        hook(xs, [udp](const std::vector<double>& x) { return udp->fitness(x); });
    pagmo::vector_double out;
    for (const std::vector<double>& f : fs) out.insert(out.end(), f.begin(), f.end());
    return out;
  }
  std::string get_name() const { return "thrustspace batch evaluator (OptimizerOptions)"; }
};

}  // namespace
OptimizerResult Nsga2(const OptimizerOptions& o) {
  std::unique_ptr<tbb::global_control> threads;
  if (o.threads > 0) {
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    static_cast<std::size_t>(o.threads));
  }
  LayoutProblem udp;
  udp.options = o;
  udp.options.on_generation = nullptr;
  udp.options.batch_evaluator = nullptr;
  const pagmo::problem problem{udp};
  const pagmo::bfe evaluator =
      o.batch_evaluator ? pagmo::bfe{HookBfe{o.batch_evaluator}} : pagmo::bfe{pagmo::thread_bfe{}};
  // Paper 1 Table 3: crossover fraction 0.8; mutation one variable per individual on average.
  pagmo::nsga2 algorithm(1u, o.crossover, 10.0, 1.0 / (4.0 * o.thrusters), 20.0, o.seed);
  algorithm.set_bfe(evaluator);
  pagmo::population population(problem, evaluator,
                               static_cast<pagmo::population::size_type>(o.population), o.seed);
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

  // Polish: (1+1)-ES with the 1/5 success rule on the continuous variables, accepting only moves
  // that keep the reliability and lower the thrust. One start lands in whichever basin NSGA-II
  // left it (seeds 2 and 3 ended at 8.7 N and 4.8 N where seed 1 found 2.67 N), so it runs from
  // up to kStarts starts at once: the most reliable feasible members of the lowest thrusts
  // (distinct), each for a share of the budget; the better half goes on with a fresh step, and so
  // on until one remains, which takes what is left. Each start has its own seeded stream, so the
  // result does not depend on the thread count.
  if (o.polish_evaluations > 0) {
    std::vector<std::size_t> candidates;
    double most_reliable = 2.0;
    for (const auto& f : fs) {
      if (f[0] <= 1.0) most_reliable = std::min(most_reliable, f[0]);
    }
    for (std::size_t k = 0; k < fs.size(); ++k) {
      if (fs[k][0] == most_reliable) candidates.push_back(k);
    }
    std::sort(candidates.begin(), candidates.end(), [&](std::size_t a, std::size_t b) {
      return fs[a] != fs[b] ? fs[a] < fs[b] : xs[a] < xs[b];
    });
    std::vector<std::size_t> starts;
    for (std::size_t k : candidates) {
      if (!starts.empty() && fs[starts.back()] == fs[k] && xs[starts.back()] == xs[k]) continue;
      starts.push_back(k);
      if (starts.size() == 8) break;
    }
    if (!starts.empty()) {
      // Not a structured binding: clang 14 cannot capture one in the lambdas below.
      const auto bounds = udp.get_bounds();
      const pagmo::vector_double& lo = bounds.first;
      const pagmo::vector_double& hi = bounds.second;
      struct Run {
        pagmo::vector_double x, f;
        double sigma = 0.05;
        std::mt19937_64 rng;
      };
      std::vector<Run> runs;
      for (std::size_t s = 0; s < starts.size(); ++s) {
        runs.push_back({xs[starts[s]], fs[starts[s]], 0.05,
                        std::mt19937_64(o.seed * 0x9E3779B97F4A7C15ull + 7 + 1000003ull * s)});
      }
      const auto polish = [&](Run& run, int evaluations) {
        std::normal_distribution<double> normal(0.0, 1.0);
        int successes = 0;
        for (int k = 1; k <= evaluations; ++k) {
          pagmo::vector_double y = run.x;
          for (int v = 0; v < 3 * o.thrusters; ++v) {
            y[v] = std::clamp(y[v] + run.sigma * normal(run.rng), lo[v], hi[v]);
          }
          const pagmo::vector_double g = udp.fitness(y);
          if (g[0] <= run.f[0] && g[1] < run.f[1]) {
            run.x = y, run.f = g;
            ++successes;
          }
          if (k % 20 == 0) {
            run.sigma = std::clamp(run.sigma * (successes > 4 ? 1.5 : 0.7), 1e-6, 0.5);
            successes = 0;
          }
        }
      };
      int budget = o.polish_evaluations;
      while (true) {
        const int rounds_left = runs.size() > 1 ? 2 : 1;
        const int share = runs.size() > 1
                              ? std::max(20, budget / (rounds_left * static_cast<int>(runs.size())))
                              : budget;
        tbb::parallel_for(std::size_t{0}, runs.size(),
                          [&](std::size_t r) { polish(runs[r], share); });
        budget -= share * static_cast<int>(runs.size());
        result.polish_evaluations += static_cast<unsigned long long>(share) * runs.size();
        std::stable_sort(runs.begin(), runs.end(),
                         [](const Run& a, const Run& b) { return a.f < b.f; });
        if (runs.size() == 1 || budget <= 0) break;
        runs.resize((runs.size() + 1) / 2);
        for (Run& run : runs) run.sigma = 0.05;  // a fresh step for the survivors
      }
      // The discrete structure the continuous polish never changes: which face (z side) each
      // jet sits on. From the best run, every single jet moved to the other side is polished for
      // an eighth of the budget (each with its own seeded stream); the best of them replaces the
      // run when it keeps the reliability and lowers the thrust; up to kFlipRounds rounds, until
      // none does (reliability/README.md: what it gains).
      constexpr int kFlipRounds = 8;
      const int flip_share = std::max(20, o.polish_evaluations / 8);
      for (int round = 0; round < kFlipRounds; ++round) {
        std::vector<Run> flips;
        for (int i = 0; i < o.thrusters; ++i) {
          Run flip = runs.front();
          double& side = flip.x[3 * o.thrusters + i];
          side = side >= 0.5 ? 0.0 : 1.0;
          flip.f = udp.fitness(flip.x);
          flip.sigma = 0.05;
          flip.rng.seed(o.seed * 0x9E3779B97F4A7C15ull + 11 + 7919ull * (round * 64 + i));
          flips.push_back(std::move(flip));
        }
        tbb::parallel_for(std::size_t{0}, flips.size(),
                          [&](std::size_t r) { polish(flips[r], flip_share); });
        result.polish_evaluations += static_cast<unsigned long long>(flip_share + 1) * flips.size();
        const Run* best = &runs.front();
        for (const Run& flip : flips) {
          if (flip.f[0] <= best->f[0] && flip.f[1] < best->f[1]) best = &flip;
        }
        if (best == &runs.front()) break;
        runs.front() = *best;
      }
      for (const Run& run : runs) {
        xs.push_back(run.x);
        fs.push_back(run.f);
      }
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

extern "C" void thrustspace_nsga2_optimize(
    const thrustspace::reliability::OptimizerOptions& options,
    thrustspace::reliability::OptimizerResult& result, std::exception_ptr& failure) {
  try {
    result = thrustspace::reliability::Nsga2(options);
  } catch (...) {
    failure = std::current_exception();
  }
}
