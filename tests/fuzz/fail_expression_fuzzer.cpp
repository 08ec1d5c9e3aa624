// libFuzzer target: `--fail` expressions ("1,8") as every command parses them.
//   build-asan/tests/fuzz/fail_expression_fuzzer -max_total_time=600 CORPUS_DIR
//   tests/fuzz/fail-seeds
#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  thrustspace::fuzz::fail_expression_input(data, size);
  return 0;
}
