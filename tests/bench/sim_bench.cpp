// Closed-loop simulation throughput: paper 1's 400 s manoeuvre at 10 ms steps (40,000 control
// steps: PD law, allocation, PWPF, RK4), per allocator, on configuration 3.
//   build/tests/bench/sim_bench
// Figures and the machine are in BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include "alloc/sim/failure_sweep.h"
#include "alloc/sim/simulation.h"
#include "geom/layout_json.h"

namespace thrustspace::alloc::sim {
namespace {

void BM_Simulate400s(benchmark::State& state, const char* allocator, const char* config) {
  const geom::Layout layout =
      geom::load_layout(std::string(THRUSTSPACE_LAYOUTS_DIR) + "/" + config);
  Scenario scenario;
  scenario.allocator = allocator;
  for (auto _ : state) {
    const SimulationResult r = simulate(layout, scenario);
    benchmark::DoNotOptimize(r.propellant_kg);
  }
}
BENCHMARK_CAPTURE(BM_Simulate400s, lp_config3, "lp", "ghobadi2020-config3.json")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate400s, lp_config1, "lp", "ghobadi2020-config1.json")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate400s, pinv_config3, "pinv", "ghobadi2020-config3.json")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate400s, qp_config3, "qp", "ghobadi2020-config3.json")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate400s, direct_config3, "direct", "ghobadi2020-config3.json")
    ->Unit(benchmark::kMillisecond);

// Issue 22: every subset of at most two failures of configuration 3 (37 runs of 400 s), on every
// core; BM_Simulate400s/lp_config3 is the single run to compare it with (target <= 3 s wall).
void BM_FailAllConfig3(benchmark::State& state) {
  const geom::Layout layout =
      geom::load_layout(std::string(THRUSTSPACE_LAYOUTS_DIR) + "/ghobadi2020-config3.json");
  FailureSweepOptions options;
  options.max_failures = 2;
  options.sphere_radius = 0.1;
  for (auto _ : state) {
    const FailureSweep sweep = fly_every_failure(layout, Scenario{}, options);
    benchmark::DoNotOptimize(sweep.passed);
  }
}
BENCHMARK(BM_FailAllConfig3)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace thrustspace::alloc::sim

BENCHMARK_MAIN();
