// libFuzzer target: the scenario file loaders of `simulate` and `simulate-6dof`.
//   build-asan/tests/fuzz/scenario_fuzzer -max_total_time=600 CORPUS_DIR alloc/sim/scenarios
#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  thrustspace::fuzz::scenario_input(data, size);
  return 0;
}
