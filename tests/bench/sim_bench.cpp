// Closed-loop simulation throughput: paper 1's 400 s manoeuvre at 10 ms steps (40,000 control
// steps: PD law, allocation, PWPF, RK4), per allocator, on configuration 3.
//   build/tests/bench/sim_bench
// Figures and the machine are in BENCHMARKS.md.
#include <benchmark/benchmark.h>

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

}  // namespace
}  // namespace thrustspace::alloc::sim

BENCHMARK_MAIN();
