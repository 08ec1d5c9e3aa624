// Cut-set + BDD reliability of large layouts.
//   build/tests/bench/reliability_bench
// Figures and the machine are in BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include <random>

#include "reliability/layout_reliability.h"
#include "tests/bench/random_layout.h"

namespace thrustspace::reliability {
namespace {

using bench::RandomLayout;

void BM_CutSetReliability(benchmark::State& state) {
  const geom::Layout layout = RandomLayout(static_cast<int>(state.range(0)), 3);
  ReliabilityOptions options;
  options.method = Method::kCutSets;
  int nodes = 0;
  std::size_t cuts = 0;
  for (auto _ : state) {
    const LayoutReliability r = layout_reliability(layout, options);
    nodes = r.bdd_nodes;
    cuts = r.minimal_cut_sets.size();
    benchmark::DoNotOptimize(r.layout_unreliability);
  }
  state.counters["bdd_nodes"] = nodes;
  state.counters["cut_sets"] = static_cast<double>(cuts);
}
BENCHMARK(BM_CutSetReliability)->Arg(24)->Arg(40)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace thrustspace::reliability

BENCHMARK_MAIN();
