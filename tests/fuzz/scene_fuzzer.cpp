// libFuzzer target: the glTF scene loader through assimp (text and binary).
//   build-fuzz/tests/fuzz/scene_fuzzer -max_total_time=600 CORPUS_DIR tests/fuzz/scene-seeds/
#include <cstdlib>
#include <string>

#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const std::string scratch = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir ? dir : "/tmp");
  }();
  thrustspace::fuzz::scene_input(data, size, scratch);
  return 0;
}
