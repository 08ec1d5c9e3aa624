// The main job end to end: `thrustspace report layouts/ghobadi2020-config3.json --out DIR` as a
// user runs it (process start, audit, reliability, allocators, simulation, every figure, files).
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

}  // namespace

BENCHMARK_MAIN();
