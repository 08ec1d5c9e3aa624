// libFuzzer target: the JSON layout loader (and the exact geometry on what it accepts).
//   build-fuzz/tests/fuzz/layout_json_fuzzer -max_total_time=600 CORPUS_DIR layouts/
#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  thrustspace::fuzz::layout_json_input(data, size);
  return 0;
}
