// Per-call latency of each allocator on paper 1's configuration 3 (8 thrusters).
//   build/tests/bench/alloc_bench
// Figures and the machine are in BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include <random>

#include "alloc/allocator.h"
#include "geom/layout_json.h"

namespace thrustspace::alloc {
namespace {

void BM_Allocate(benchmark::State& state, const char* name) {
  const geom::Layout layout =
      geom::load_layout(std::string(THRUSTSPACE_LAYOUTS_DIR) + "/ghobadi2020-config3.json");
  const AllocationProblem problem = allocation_problem(layout, geom::Space::kTorque);
  const std::unique_ptr<Allocator> allocator = make_allocator(name, problem);
  std::mt19937 rng(1);
  std::normal_distribution<double> normal(0.0, 0.3);
  std::vector<Eigen::Vector3d> torques(256);
  for (Eigen::Vector3d& m : torques) m = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(allocator->allocate(torques[k++ % torques.size()]).thrust_N.data());
  }
}
BENCHMARK_CAPTURE(BM_Allocate, pinv, "pinv")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Allocate, rpi, "rpi")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Allocate, direct, "direct")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Allocate, lp, "lp")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Allocate, qp, "qp")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace thrustspace::alloc

BENCHMARK_MAIN();
