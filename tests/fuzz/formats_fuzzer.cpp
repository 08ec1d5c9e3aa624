// libFuzzer target: the other tools' formats (SDF, URDF, PX4, ArduPilot, Basilisk, 42): import,
// then export and re-import.
//   build-fuzz/tests/fuzz/formats_fuzzer -max_total_time=600 CORPUS_DIR tests/data/formats
#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  thrustspace::fuzz::formats_input(data, size);
  return 0;
}
