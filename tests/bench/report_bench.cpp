// The main job end to end: `thrustspace report layouts/ghobadi2020-config3.json --out DIR` as a
// user runs it (process start, audit, reliability, allocators, simulation, every figure, files),
// and `thrustspace compare` on paper 1's configurations 3 and 1.
//   build/tests/bench/report_bench
// Figures and the machine are in BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

void BM_ReportConfig3(benchmark::State& state) {
  const std::string out =
      (std::filesystem::temp_directory_path() / "thrustspace_report_bench").string();
  const std::string command = std::string("'") + THRUSTSPACE_CLI + "' report '" +
                              THRUSTSPACE_LAYOUTS_DIR + "/ghobadi2020-config3.json' --out '" + out +
                              "' > /dev/null 2>&1";
  for (auto _ : state) {
    if (std::system(command.c_str()) != 0) {
      state.SkipWithError("thrustspace report failed");
      break;
    }
  }
  std::filesystem::remove_all(out);
}
BENCHMARK(BM_ReportConfig3)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

// `thrustspace compare LAYOUT` as a user runs it: every allocator's set, exact or bracketed, and
// the required thrust after any 2 failures (issue 18 item 6: config 3 <= 1 s, config 1 <= 2 s).
void BM_Compare(benchmark::State& state, const char* layout) {
  const std::string command = std::string("'") + THRUSTSPACE_CLI + "' compare '" +
                              THRUSTSPACE_LAYOUTS_DIR + "/" + layout + "' > /dev/null 2>&1";
  for (auto _ : state) {
    if (std::system(command.c_str()) != 0) {
      state.SkipWithError("thrustspace compare failed");
      break;
    }
  }
}
BENCHMARK_CAPTURE(BM_Compare, config3, "ghobadi2020-config3.json")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(7);
BENCHMARK_CAPTURE(BM_Compare, config1, "ghobadi2020-config1.json")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(7);

}  // namespace

BENCHMARK_MAIN();
