// Same input, same bytes: the per-subset audit file, a 3-D figure and the whole report, each
// produced twice by separate processes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/cli/cli_run.h"
#include "tests/test_support.h"

namespace thrustspace::testing {
namespace {

namespace fs = std::filesystem;

TEST(Determinism, AuditRenderAndReportTwiceGiveTheSameBytes) {
  const TempDir dir;
#ifdef THRUSTSPACE_SANITIZED
  // Under the sanitizers the 262,144-line audit of configuration 1 takes minutes: configuration 2.
  const std::string config1 = LayoutPath("ghobadi2020-config2.json");
  const std::size_t audit_lines = 256;
#else
  const std::string config1 = LayoutPath("ghobadi2020-config1.json");
  const std::size_t audit_lines = 262144;
#endif
  const std::string config3 = LayoutPath("ghobadi2020-config3.json");
  for (const char* run : {"a", "b"}) {
    const std::string d = dir.File(run);
    fs::create_directories(d);
    ASSERT_EQ(RunIn(dir, "audit '" + config1 + "' --jsonl '" + d + "/audit.jsonl'").exit_code, 0);
#ifdef THRUSTSPACE_HAS_OSMESA
    ASSERT_EQ(RunIn(dir, "render '" + config3 +
                             "' --fail 2,3 --allocator lp --size 400x400 --out '" + d + "/ams.png'")
                  .exit_code,
              0);
#endif
#ifdef THRUSTSPACE_SANITIZED
    // The report flies its manoeuvre once per failure subset (37 runs): 60 s each here.
    const std::string scenario =
        dir.Write("short.json", R"({"format": "thrustspace-scenario/1", "duration_s": 60})");
    const std::string short_run = " --scenario '" + scenario + "'";
#else
    const std::string short_run;
#endif
    ASSERT_EQ(
        RunIn(dir, "report '" + config3 + "'" + short_run + " --out '" + d + "/report'").exit_code,
        0);
  }
  const std::string audit = ReadBytes(dir.File("a/audit.jsonl"));
  EXPECT_EQ(static_cast<std::size_t>(std::count(audit.begin(), audit.end(), '\n')), audit_lines);
  int compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir.File("a"))) {
    if (!entry.is_regular_file()) continue;
    const fs::path relative = fs::relative(entry.path(), dir.File("a"));
    EXPECT_EQ(ReadBytes(entry.path()), ReadBytes(fs::path(dir.File("b")) / relative)) << relative;
    ++compared;
  }
  EXPECT_GE(compared, 10);
}

}  // namespace
}  // namespace thrustspace::testing
