// `thrustspace mission-size` and `thrustspace reliability` end to end.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_run.h"
#include "tests/test_support.h"

namespace thrustspace::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

TEST(MissionSizeCommand, Paper1Numbers) {
  const TempDir dir;
  const CliResult r = RunIn(
      dir, "mission-size --dimensions 3 --duration 400 --failure-rate 1e-4 --target 0.995 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = json::parse(r.out);
  EXPECT_NEAR(s["thruster_reliability"].get<double>(), 0.960789, 5e-7);
  EXPECT_NEAR(s["series_reliability"].get<double>(), 0.7866, 5e-5);
  EXPECT_NEAR(s["required_thruster_reliability"].get<double>(), 0.9991, 1e-4);
  EXPECT_EQ(s["thrusters_per_channel"], 3);
  EXPECT_EQ(s["redundancy_level"], 2);
  EXPECT_EQ(s["n_max"], 18);
  EXPECT_EQ(s["n_min"], 8);
}

TEST(MissionSizeCommand, BadValuesExit3AndMissingFlagsExit2) {
  const TempDir dir;
  const CliResult bad =
      RunIn(dir, "mission-size --dimensions 3 --duration 400 --failure-rate 1e-4 --target 1.5");
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_THAT(bad.err, HasSubstr("--target"));
  EXPECT_EQ(RunIn(dir, "mission-size --dimensions 3").exit_code, 2);
}

TEST(ReliabilityCommand, PaperConfigurationsAndKeys) {
  const TempDir dir;
  const std::pair<const char*, double> cases[] = {{"ghobadi2020-config1.json", 0.999638},
                                                  {"ghobadi2020-config2.json", 0.982976},
                                                  {"ghobadi2020-config3.json", 0.999105}};
  for (const auto& [file, expected] : cases) {
    SCOPED_TRACE(file);
    const CliResult r = RunIn(dir, "reliability '" + LayoutPath(file) + "' --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json s = json::parse(r.out);
    for (const char* key : {"thruster_reliability", "layout_reliability", "method"}) {
      EXPECT_TRUE(s.contains(key)) << key;
    }
    EXPECT_NEAR(s["layout_reliability"].get<double>(), expected, 5e-7);
  }
}

TEST(ReliabilityCommand, MethodsAgreeAndCurveFile) {
  const TempDir dir;
  const std::string layout = LayoutPath("ghobadi2020-config3.json");
  const json e =
      json::parse(RunIn(dir, "reliability '" + layout + "' --method enumeration --json").out);
  const json c =
      json::parse(RunIn(dir, "reliability '" + layout + "' --method cut-sets --json").out);
  EXPECT_EQ(e["method"], "enumeration");
  EXPECT_EQ(c["method"], "cut-sets");
  EXPECT_NEAR(e["layout_reliability"].get<double>(), c["layout_reliability"].get<double>(), 1e-12);
  const std::string curve = dir.File("r.csv");
  ASSERT_EQ(RunIn(dir, "reliability '" + layout + "' --curve '" + curve + "' --points 5").exit_code,
            0);
  std::ifstream file(curve);
  std::vector<std::string> lines;
  for (std::string line; std::getline(file, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[0], "t_s,reliability");
  EXPECT_EQ(lines[1], "0,1");
}

TEST(ReliabilityCommand, Eq20BesideTheExactResultForConfig1) {
  const TempDir dir;
  const CliResult r = RunIn(dir, "reliability '" + LayoutPath("ghobadi2020-config1.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("paper 1 Eq. 20, (1 - F^3)^6: 0.999638"));
  EXPECT_THAT(r.out, HasSubstr("layout reliability   0.999638"));
}

TEST(ReliabilityCommand, MissingFailureRateNamesTheField) {
  const TempDir dir;
  const CliResult r = RunIn(dir, "reliability '" + LayoutPath("spheres.json") + "' --duration 400");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("thrusters[0].failure_rate_per_s"));
}

}  // namespace
}  // namespace thrustspace::testing
