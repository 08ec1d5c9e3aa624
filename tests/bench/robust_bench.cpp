// Issue 21's performance targets: the certified bracket to 1 % for paper 1's configuration 3 and
// configuration 1 (<= 0.5 s each), 10,000 Monte Carlo realisations of a 16-thruster layout
// (<= 2 s on 2 cores), the margins for k <= 2 on configuration 3 (<= 10 s). The baseline in the
// same run: one exact attainable set of each layout (the unit the Monte Carlo repeats).
#include <benchmark/benchmark.h>

#include "geom/attainable_set.h"
#include "geom/robust.h"
#include "tests/bench/random_layout.h"
#include "tests/layout_support.h"

namespace {

using namespace thrustspace;

// The layout with a 1 deg cone and a +-3 % thrust error on every thruster.
geom::Layout Uncertain(geom::Layout layout) {
  for (geom::Thruster& t : layout.thrusters) t.errors = {1.0, 0.03, 0.0};
  return layout;
}

void BM_ExactSetBaseline(benchmark::State& state, const char* name) {
  const geom::Layout layout = thrustspace::testing::LoadLayout(name);
  geom::AttainableSetOptions o;
  o.vertices = false;
  for (auto _ : state) benchmark::DoNotOptimize(geom::attainable_set(layout, o).inscribed_radius);
}
BENCHMARK_CAPTURE(BM_ExactSetBaseline, config3, "ghobadi2020-config3.json")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ExactSetBaseline, config1, "ghobadi2020-config1.json")
    ->Unit(benchmark::kMillisecond);

void BM_CertifiedBracket(benchmark::State& state, const char* name) {
  const geom::Layout layout = Uncertain(thrustspace::testing::LoadLayout(name));
  geom::RobustBracket b;
  for (auto _ : state) b = geom::certified_radius(layout, {});
  state.counters["gap_percent"] = 100.0 * b.relative_gap;
  state.counters["cells"] = static_cast<double>(b.cells);
}
BENCHMARK_CAPTURE(BM_CertifiedBracket, config3, "ghobadi2020-config3.json")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CertifiedBracket, config1, "ghobadi2020-config1.json")
    ->Unit(benchmark::kMillisecond);

void BM_MonteCarlo16(benchmark::State& state) {
  const geom::Layout layout = Uncertain(bench::RandomLayout(16, 3));
  geom::MonteCarloOptions o;
  o.samples = 10000;
  o.threads = 2;
  for (auto _ : state) benchmark::DoNotOptimize(geom::monte_carlo(layout, o).covered);
}
BENCHMARK(BM_MonteCarlo16)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

void BM_MarginsConfig3(benchmark::State& state) {
  const geom::Layout layout = thrustspace::testing::LoadLayout("ghobadi2020-config3.json");
  geom::MarginOptions o;
  o.sphere_radius = 0.1;
  o.max_failures = 2;
  o.threads = 2;
  for (auto _ : state) benchmark::DoNotOptimize(geom::tolerance_margins(layout, o).size());
}
BENCHMARK(BM_MarginsConfig3)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
