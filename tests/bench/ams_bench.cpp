// Exact attainable sets against the hull of all 2^n corner images, in one run.
//   build/tests/bench/ams_bench --benchmark_min_time=0.5
// Figures and the machine are in BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include <nlohmann/json.hpp>
#include <random>

#include "geom/attainable_set.h"
#include "geom/json_reader.h"
#include "geom/polytope_check.h"
#include "geom/redundancy.h"
#include "tests/bench/random_layout.h"

namespace thrustspace::geom {
namespace {

using bench::RandomLayout;

// What attainable_set does: the fixed-width fast path for these generic layouts ("limbs": 10 P + G
// of the instantiation, 0 if the GMP engine answered), bit for bit the GMP engine's result.
void BM_ExactAttainableSet(benchmark::State& state) {
  const Layout layout = RandomLayout(static_cast<int>(state.range(0)), 42);
  int facets = 0;
  for (auto _ : state) {
    const AttainableSet set = attainable_set(layout);
    facets = static_cast<int>(set.facets.size());
    benchmark::DoNotOptimize(set.volume);
  }
  state.counters["facets"] = facets;
  state.counters["limbs"] = check_fast_attainable_set(layout, {}).limbs;
}
BENCHMARK(BM_ExactAttainableSet)->Arg(8)->Arg(18)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

// The same set by the GMP engine alone (the path degenerate layouts take).
void BM_GmpAttainableSet(benchmark::State& state) {
  const Layout layout = RandomLayout(static_cast<int>(state.range(0)), 42);
  for (auto _ : state) benchmark::DoNotOptimize(gmp_attainable_set(layout, {}).volume);
}
BENCHMARK(BM_GmpAttainableSet)->Arg(18)->Arg(64)->Unit(benchmark::kMillisecond);

void BM_ExactAttainableSetNoVertices(benchmark::State& state) {
  const Layout layout = RandomLayout(static_cast<int>(state.range(0)), 42);
  AttainableSetOptions options;
  options.vertices = false;
  for (auto _ : state) benchmark::DoNotOptimize(attainable_set(layout, options).volume);
}
BENCHMARK(BM_ExactAttainableSetNoVertices)->Arg(18)->Arg(64)->Unit(benchmark::kMillisecond);

void BM_Redundancy(benchmark::State& state) {
  const Layout layout = RandomLayout(static_cast<int>(state.range(0)), 42);
  for (auto _ : state) benchmark::DoNotOptimize(redundancy(layout, Space::kTorque).level);
}
BENCHMARK(BM_Redundancy)->Arg(8)->Arg(18)->Arg(64)->Unit(benchmark::kMillisecond);

// The exact baseline: exact corner images, CGAL's exact kernel (the same exact polytope).
void BM_CornerHullExact(benchmark::State& state) {
  const Layout layout = RandomLayout(static_cast<int>(state.range(0)), 42);
  int vertices = 0;
  for (auto _ : state) vertices = corner_hull_vertex_count(layout, {}, true);
  state.counters["vertices"] = vertices;
}
BENCHMARK(BM_CornerHullExact)->DenseRange(8, 20, 2)->Unit(benchmark::kMillisecond);

// The fast inexact baseline: double corner images, exact predicates.
void BM_CornerHullDouble(benchmark::State& state) {
  const Layout layout = RandomLayout(static_cast<int>(state.range(0)), 42);
  int vertices = 0;
  for (auto _ : state) vertices = corner_hull_vertex_count(layout, {}, false);
  state.counters["vertices"] = vertices;
}
BENCHMARK(BM_CornerHullDouble)->DenseRange(8, 20, 2)->Unit(benchmark::kMillisecond);

// JSON input (issue 25): an array of N small objects, the shape of a glTF's nodes. Baseline:
// nlohmann's callback parser (what every loader used before), which rescans the enclosing array
// at each object's end; ours: parse_json_limited, one SAX pass.
std::string NodeArray(int n) {
  nlohmann::json nodes = nlohmann::json::array();
  for (int k = 0; k < n; ++k) nodes.push_back({{"name", "n" + std::to_string(k)}});
  return nlohmann::json{{"nodes", nodes}}.dump();
}

void BM_JsonCallbackParser(benchmark::State& state) {
  const std::string text = NodeArray(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto keep = [](int, nlohmann::json::parse_event_t, nlohmann::json&) { return true; };
    benchmark::DoNotOptimize(nlohmann::json::parse(text, keep));
  }
}
BENCHMARK(BM_JsonCallbackParser)->Arg(20000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_JsonLimitedParser(benchmark::State& state) {
  const std::string text = NodeArray(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        parse_json_limited(text.data(), text.data() + text.size(), "bench", JsonParseLimits{}));
  }
}
BENCHMARK(BM_JsonLimitedParser)->Arg(20000)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace thrustspace::geom

BENCHMARK_MAIN();
