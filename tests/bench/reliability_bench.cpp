// Cut-set + BDD reliability of large layouts.
//   build/tests/bench/reliability_bench
// Figures and the machine are in BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include <random>

#include "reliability/layout_reliability.h"

namespace thrustspace::reliability {
namespace {

// n generic thrusters (random torque columns), 1e-4 /s each, 400 s mission.
geom::Layout RandomLayout(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> arm(0.1, 0.5);
  geom::Layout layout;
  layout.name = "random";
  layout.source = "random";
  layout.mission.duration_s = 400;
  for (int i = 0; i < n; ++i) {
    geom::Thruster t;
    t.id = std::to_string(i + 1);
    t.torque_arm_m = arm(rng) * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    t.max_thrust_N = 1.0;
    t.failure_rate_per_s = 1e-4;
    layout.thrusters.push_back(t);
  }
  return layout;
}

// Everything `thrustspace reliability` computes: minimal cut sets, the BDD, R, MTTF, Birnbaum
// importance of every thruster and the 101-point R(t) curve.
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
