// The failure audit's fast path against the exact per-subset path, in one run.
//   build/tests/bench/audit_bench
// Figures and the machine are in BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "geom/audit.h"
#include "geom/event_audit.h"
#include "geom/layout_json.h"
#include "tests/bench/random_layout.h"

namespace thrustspace::geom {
namespace {

Layout Config1() {
  return load_layout(std::string(THRUSTSPACE_LAYOUTS_DIR) + "/ghobadi2020-config1.json");
}

using bench::RandomLayout;

// The audit itself: every subset's activity, level, volume, radius and coverage, folded into
// the summary (counts, worst radius and smallest volume per number of failures).
void BM_AuditFullConfig1(benchmark::State& state) {
  const Layout layout = Config1();
  AuditOptions options;
  options.sphere_radius = 0.1;
  uint64_t subsets = 0;
  double volume = 0.0;
  for (auto _ : state) {
    const AuditSummary summary = audit(layout, options);
    subsets = summary.subsets_checked;
    volume = summary.smallest_volume_by_failures[2];
  }
  benchmark::DoNotOptimize(volume);
  state.counters["subsets"] = static_cast<double>(subsets);
}
BENCHMARK(BM_AuditFullConfig1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same with every record delivered to a callback (what --jsonl consumes).
void BM_AuditFullConfig1Records(benchmark::State& state) {
  const Layout layout = Config1();
  AuditOptions options;
  options.sphere_radius = 0.1;
  double checksum = 0.0;  // every record's volume and radius, so none is skipped
  options.on_records = [&](const std::vector<SubsetRecord>& records) {
    for (const SubsetRecord& r : records) checksum += r.ams_volume + r.inscribed_radius;
  };
  uint64_t subsets = 0;
  for (auto _ : state) subsets = audit(layout, options).subsets_checked;
  benchmark::DoNotOptimize(checksum);
  state.counters["subsets"] = static_cast<double>(subsets);
}
BENCHMARK(BM_AuditFullConfig1Records)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ExactPerSubsetConfig1(benchmark::State& state) {
  const Layout layout = Config1();
  AuditOptions options;
  options.sphere_radius = 0.1;
  std::mt19937_64 rng(5);
  std::vector<uint64_t> sample(64);
  for (uint64_t& mask : sample) mask = rng() & ((uint64_t{1} << 18) - 1);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(exact_subset_record(layout, options, sample[k++ % sample.size()]));
  }
}
BENCHMARK(BM_ExactPerSubsetConfig1)->Unit(benchmark::kMillisecond);

void BM_AuditFullRandom24(benchmark::State& state) {
  const Layout layout = RandomLayout(24, 3);
  AuditOptions options;
  options.sphere_radius = 0.1;
  uint64_t subsets = 0;
  for (auto _ : state) subsets = audit(layout, options).subsets_checked;
  state.counters["subsets"] = static_cast<double>(subsets);
}
BENCHMARK(BM_AuditFullRandom24)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// Issue 20's scale targets: every combination of at most three failure events of the 44-jet
// Shuttle-like layout (jets off and stuck on, manifolds, pods; <= 5 s), and of a generic
// 128-thruster layout with thrusters off (<= 30 s).
void BM_EventAuditShuttleK3(benchmark::State& state) {
  const Layout layout =
      load_layout(std::string(THRUSTSPACE_LAYOUTS_DIR) + "/shuttle-rcs-like.json");
  EventAuditOptions options;
  options.max_events = 3;
  options.sphere_radius = layout.mission.required_torque_Nm;
  uint64_t combinations = 0;
  for (auto _ : state) combinations = event_audit(layout, options).combinations_checked;
  state.counters["combinations"] = static_cast<double>(combinations);
}
BENCHMARK(BM_EventAuditShuttleK3)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void BM_EventAuditRandom128K3(benchmark::State& state) {
  const Layout layout = RandomLayout(128, 3);
  EventAuditOptions options;
  options.max_events = 3;
  options.sphere_radius = 0.1;
  uint64_t combinations = 0;
  for (auto _ : state) combinations = event_audit(layout, options).combinations_checked;
  state.counters["combinations"] = static_cast<double>(combinations);
}
BENCHMARK(BM_EventAuditRandom128K3)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace thrustspace::geom

BENCHMARK_MAIN();
