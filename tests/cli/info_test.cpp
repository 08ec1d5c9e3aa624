// `thrustspace info` end to end: the Done-when checks of the foundation issue, exit codes and a
// clean stdout for --json.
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

json InfoJson(const TempDir& dir, const std::string& layout) {
  const CliResult result = RunIn(dir, "info '" + LayoutPath(layout) + "' --json");
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return json::parse(result.out);  // the whole of stdout is one JSON object
}

TEST(InfoCommand, PaperConfigurationsHaveRank3AndAnAllEqualPositiveNullVector) {
  const TempDir dir;
  for (const auto& [file, n] :
       {std::pair{"ghobadi2020-config1.json", 18}, std::pair{"ghobadi2020-config2.json", 8},
        std::pair{"ghobadi2020-config3.json", 8}}) {
    SCOPED_TRACE(file);
    const json info = InfoJson(dir, file);
    EXPECT_EQ(info["thrusters"], n);
    EXPECT_EQ(info["ids"].size(), static_cast<std::size_t>(n));
    EXPECT_EQ(info["rank"], 3);
    ASSERT_EQ(info["torque_matrix"].size(), 3u);
    EXPECT_EQ(info["torque_matrix"][0].size(), static_cast<std::size_t>(n));
    ASSERT_TRUE(info["positive_null_vector"].is_array());
    EXPECT_EQ(info["positive_null_vector"], json(std::vector<double>(n, 1.0)));
    EXPECT_EQ(info["positively_spanning"], true);
    EXPECT_TRUE(info["spaces"]["force"].is_null());
  }
}

TEST(InfoCommand, SpheresHasRank3TorqueAndRank6Wrench) {
  const TempDir dir;
  const json info = InfoJson(dir, "spheres.json");
  EXPECT_EQ(info["thrusters"], 12);
  EXPECT_EQ(info["ids"][0], "0");
  EXPECT_EQ(info["ids"][11], "11");
  EXPECT_EQ(info["rank"], 3);
  EXPECT_EQ(info["spaces"]["wrench"]["rank"], 6);
  EXPECT_EQ(info["spaces"]["wrench"]["matrix"].size(), 6u);
  EXPECT_EQ(info["spaces"]["force"]["rank"], 3);
  EXPECT_EQ(info["form"], "geometric");
}

TEST(InfoCommand, HumanReadableSummaryNamesTheTest) {
  const TempDir dir;
  const CliResult result = RunIn(dir, "info '" + LayoutPath("ghobadi2020-config3.json") + "'");
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_THAT(result.out, HasSubstr("8 thrusters, matrix form"));
  EXPECT_THAT(result.out, HasSubstr("rank 3 of 3 (full)"));
  EXPECT_THAT(result.out, HasSubstr("positive null vector: [1 1 1 1 1 1 1 1]"));
  EXPECT_TRUE(result.err.empty()) << result.err;
}

// The text names each thruster's specific impulse and minimum on-time when the layout gives
// them: one value when all share it, id:value otherwise ("-" where one is missing).
TEST(InfoCommand, TextShowsSpecificImpulseAndMinimumOnTime) {
  const TempDir dir;
  std::ifstream in(LayoutPath("spheres.json"));
  json layout = json::parse(in);
  for (json& t : layout["thrusters"]) t["isp_s"] = 65.0;
  layout["thrusters"][0]["min_on_time_s"] = 0.02;
  layout["thrusters"][1]["min_on_time_s"] = 0.05;
  const std::string path = dir.Write("timed.json", layout.dump());
  const CliResult result = RunIn(dir, "info '" + path + "'");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("specific impulse [s]: 65 (every thruster)"));
  EXPECT_THAT(result.out, HasSubstr("minimum on-time [s]: 0:0.02 1:0.05 2:- "));
  const CliResult plain = RunIn(dir, "info '" + LayoutPath("ghobadi2020-config3.json") + "'");
  EXPECT_THAT(plain.out, ::testing::Not(HasSubstr("minimum on-time")));
}

TEST(InfoCommand, InvalidInputExits3WithFileAndFieldOnStderr) {
  const TempDir dir;
  const std::string bad = dir.Write("bad.json", R"({"format": "thrustspace-layout/1",
                      "thrusters": [{"torque_arm_m": [1, 0, 0], "max_thrust_N": 1},
                                    {"torque_arm_m": [0, 1, 0], "max_thrust_N": "x"},
                                    {"torque_arm_m": [0, 0, 1], "max_thrust_N": 1},
                                    {"torque_arm_m": [1, 1, 1], "max_thrust_N": -1}]})");
  const CliResult result = RunIn(dir, "info '" + bad + "' --json");
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_TRUE(result.out.empty()) << result.out;
  EXPECT_THAT(result.err, HasSubstr("bad.json: thrusters[1].max_thrust_N: expected a number"));
}

TEST(InfoCommand, MissingFileExits3) {
  const TempDir dir;
  const CliResult result = RunIn(dir, "info /nonexistent/layout.json");
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_THAT(result.err, HasSubstr("/nonexistent/layout.json"));
}

TEST(InfoCommand, CorruptSceneExits3) {
  const TempDir dir;
  const std::string bad = dir.Write("bus.glb", "glTF but not really");
  const CliResult result = RunIn(dir, "info '" + bad + "'");
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_THAT(result.err, HasSubstr("bus.glb"));
}

TEST(InfoCommand, UsageErrorsExit2AndHelpExits0) {
  const TempDir dir;
  EXPECT_EQ(RunIn(dir, "").exit_code, 2);
  EXPECT_EQ(RunIn(dir, "info").exit_code, 2);
  EXPECT_EQ(RunIn(dir, "frobnicate x").exit_code, 2);
  EXPECT_EQ(RunIn(dir, "info x.json --thrust-axis z").exit_code, 2);
  const CliResult help = RunIn(dir, "--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, HasSubstr("info"));
  const CliResult info_help = RunIn(dir, "info --help");
  EXPECT_EQ(info_help.exit_code, 0);
  EXPECT_THAT(info_help.out, HasSubstr("--snap-grid"));
}

TEST(InfoCommand, SceneWarningsGoToStderrAndKeepJsonClean) {
  const TempDir dir;
  const std::string scene = dir.Write("w.gltf", R"({"asset": {"version": "2.0"}, "scene": 0,
      "scenes": [{"nodes": [0]}],
      "nodes": [{"name": "thruster_1", "translation": [0.1234564, 0, 0.05],
                 "extras": {"max_thrust_N": 1}}]})");
  const CliResult result = RunIn(dir, "info '" + scene + "' --json");
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.err, HasSubstr("warning:"));
  EXPECT_THAT(result.err, HasSubstr("snapped to 0.123456"));
  EXPECT_NO_THROW(json::parse(result.out));
  EXPECT_EQ(json::parse(result.out)["warnings"].size(), 1u);
}

TEST(InfoCommand, SceneFlagsReachTheLoader) {
  const TempDir dir;
  const std::string scene = dir.Write("f.gltf", R"({"asset": {"version": "2.0"}, "scene": 0,
      "scenes": [{"nodes": [0]}],
      "nodes": [{"name": "jet7", "translation": [300, 0, 0], "extras": {"max_thrust_N": 1}}]})");
  const CliResult result = RunIn(dir, "info '" + scene +
                                          "' --json --thruster-prefix jet --thrust-axis -y "
                                          "--mesh-scale 0.001");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const json info = json::parse(result.out);
  EXPECT_EQ(info["ids"][0], "7");
  // (0.3, 0, 0) x (0, -1, 0) = (0, 0, -0.3)
  EXPECT_EQ(info["torque_matrix"][2][0], -0.3);
}

}  // namespace
}  // namespace thrustspace::testing
