// Replays every saved fuzz input (crashes found so far, tests/fuzz/regressions/) and the seed
// corpora through the fuzzed entry points, in the normal and the sanitizer test runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/fuzz/fuzz_targets.h"
#include "tests/test_support.h"

namespace thrustspace::fuzz {
namespace {

namespace fs = std::filesystem;
using thrustspace::testing::ReadBytes;

std::vector<fs::path> Files(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file()) out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(FuzzRegressions, SavedInputsAndSeedsPass) {
  const thrustspace::testing::TempDir scratch;
  int replayed = 0;
  for (const fs::path& file : Files(fs::path(THRUSTSPACE_FUZZ_DIR) / "regressions")) {
    SCOPED_TRACE(file.string());
    const std::string bytes = ReadBytes(file);
    const auto* data = reinterpret_cast<const uint8_t*>(bytes.data());
    const std::string name = file.filename().string();
    if (name.rfind("scene-", 0) == 0) {
      EXPECT_NO_THROW(scene_input(data, bytes.size(), scratch.path().string()));
    } else if (name.rfind("scenario-", 0) == 0) {
      EXPECT_NO_THROW(scenario_input(data, bytes.size()));
    } else if (name.rfind("formats-", 0) == 0) {
      EXPECT_NO_THROW(formats_input(data, bytes.size()));
    } else if (name.rfind("fail-", 0) == 0) {
      EXPECT_NO_THROW(fail_expression_input(data, bytes.size()));
    } else {
      EXPECT_NO_THROW(layout_json_input(data, bytes.size()));
    }
    ++replayed;
  }
  for (const fs::path& file : Files(fs::path(THRUSTSPACE_FUZZ_DIR) / "scene-seeds")) {
    SCOPED_TRACE(file.string());
    const std::string bytes = ReadBytes(file);
    EXPECT_NO_THROW(scene_input(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(),
                                scratch.path().string()));
    ++replayed;
  }
  for (const fs::path& file : Files(THRUSTSPACE_LAYOUTS_DIR)) {
    SCOPED_TRACE(file.string());
    const std::string bytes = ReadBytes(file);
    const auto* data = reinterpret_cast<const uint8_t*>(bytes.data());
    EXPECT_NO_THROW(layout_json_input(data, bytes.size()));
    EXPECT_NO_THROW(scene_input(data, bytes.size(), scratch.path().string()));
    ++replayed;
  }
  std::vector<fs::path> scenarios = Files(THRUSTSPACE_SCENARIOS_DIR);
  for (const fs::path& file : Files(fs::path(THRUSTSPACE_FUZZ_DIR) / "scenario-seeds"))
    scenarios.push_back(file);
  for (const fs::path& file : scenarios) {
    SCOPED_TRACE(file.string());
    const std::string bytes = ReadBytes(file);
    EXPECT_NO_THROW(scenario_input(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
    ++replayed;
  }
  for (const fs::path& file : Files(fs::path(THRUSTSPACE_FUZZ_DIR) / "fail-seeds")) {
    SCOPED_TRACE(file.string());
    const std::string bytes = ReadBytes(file);
    EXPECT_NO_THROW(
        fail_expression_input(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
    ++replayed;
  }
  for (const fs::path& file : Files(THRUSTSPACE_FORMAT_SEEDS_DIR)) {
    SCOPED_TRACE(file.string());
    const std::string bytes = ReadBytes(file);
    EXPECT_NO_THROW(formats_input(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
    ++replayed;
  }
  EXPECT_GT(replayed, 16);
}

}  // namespace
}  // namespace thrustspace::fuzz
