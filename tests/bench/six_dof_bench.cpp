// Paper 2's controller: computing the dynamic-programming policies (700 x 700 states, 41 actions,
// 500 and 200 stages) and a 500 s 6-DOF run once they are cached.
//   build/tests/bench/six_dof_bench
// Figures and the machine are in BENCHMARKS.md.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "alloc/sim/six_dof.h"
#include "geom/layout_json.h"

namespace thrustspace::alloc::sim {
namespace {

geom::Layout Spheres() {
  return geom::load_layout(std::string(THRUSTSPACE_LAYOUTS_DIR) + "/spheres.json");
}

SixDofScenario FailureU10() {
  SixDofScenario s;
  s.failed_ids = {"9"};
  s.initial_position_m = Eigen::Vector3d(-10, -10, -10);
  s.initial_angles_deg.setZero();
  return s;
}

// The four policies of the issue: position and attitude, nominal and with u10 failed.
void BM_FourPolicies(benchmark::State& state) {
  const std::vector<DpProblem> problems = six_dof_policy_problems(Spheres(), FailureU10());
  std::vector<DpProblem> four;
  for (const DpProblem& p : problems) {
    if (p.name == "position" || p.name == "attitude-1" || p.name == "failed-position-y" ||
        p.name == "failed-attitude-3") {
      four.push_back(p);
    }
  }
  for (auto _ : state) {
    for (const DpProblem& p : four) benchmark::DoNotOptimize(dp_policy(p).table().data());
  }
  state.counters["policies"] = static_cast<double>(four.size());
}
BENCHMARK(BM_FourPolicies)->Unit(benchmark::kSecond)->Iterations(1);

void BM_Simulate500sCached(benchmark::State& state, bool failed) {
  const std::string cache =
      (std::filesystem::temp_directory_path() / ("thrustspace-bench-" + std::to_string(::getpid())))
          .string();
  SixDofOptions options;
  options.policy_cache_dir = cache;
  const geom::Layout layout = Spheres();
  const SixDofScenario scenario = failed ? FailureU10() : SixDofScenario{};
  simulate_six_dof(layout, scenario, options);  // computes and caches the policies
  for (auto _ : state) {
    const SixDofResult r = simulate_six_dof(layout, scenario, options);
    benchmark::DoNotOptimize(r.total_impulse_Ns);
  }
  std::filesystem::remove_all(cache);
}
BENCHMARK_CAPTURE(BM_Simulate500sCached, nominal, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate500sCached, failed_u10, true)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace thrustspace::alloc::sim

BENCHMARK_MAIN();
