// `thrustspace convert` end to end: other tools' files in and out, the read-back check, --json on a
// clean stdout, and bad input refused with exit 3 and nothing written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_run.h"
#include "tests/test_support.h"

namespace thrustspace::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

std::string HandWritten(const std::string& name) {
  return std::string(THRUSTSPACE_FORMATS_DIR) + "/" + name;
}

TEST(ConvertCommand, EveryExportReadsBackToTheSameMatrices) {
  const TempDir dir;
  for (const char* extension : {".sdf", ".urdf", ".params", ".lua", ".py", ".42", ".json"}) {
    SCOPED_TRACE(extension);
    const std::string out = dir.File(std::string("bus") + extension);
    const CliResult r = RunIn(
        dir, "convert '" + LayoutPath("example-bus-geometric.json") + "' '" + out + "' --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json summary = json::parse(r.out);
    EXPECT_EQ(summary["thrusters"], 8);
    EXPECT_LE(summary["read_back_max_difference"]["torque"].get<double>(), 1e-12);
    EXPECT_LE(summary["read_back_max_difference"]["force"].get<double>(), 1e-12);
    EXPECT_EQ(summary["read_back_max_difference"]["thrust_bounds"], 0.0);
    // The written file is a layout every command reads (by its extension).
    const CliResult info = RunIn(dir, "info '" + out + "' --json");
    ASSERT_EQ(info.exit_code, 0) << info.err;
    EXPECT_EQ(json::parse(info.out)["thrusters"], 8);
  }
}

// A scene is a layout source: its thrusters and their extras become a layout file that reads
// back to the same matrices (the example bus scene alone, its extras giving max_thrust_N).
TEST(ConvertCommand, ASceneConvertsToALayoutFile) {
  const TempDir dir;
  const std::string out = dir.File("bus.json");
  const CliResult r =
      RunIn(dir, "convert '" + LayoutPath("example-bus.gltf") + "' '" + out + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary["from"], "scene");
  EXPECT_EQ(summary["thrusters"], 8);
  EXPECT_EQ(summary["read_back_max_difference"]["torque"], 0.0);
  EXPECT_THAT(summary["not_carried"].dump(), HasSubstr("body mesh"));
  const CliResult scene = RunIn(dir, "info '" + LayoutPath("example-bus.gltf") + "' --json");
  const CliResult file = RunIn(dir, "info '" + out + "' --json");
  ASSERT_EQ(file.exit_code, 0) << file.err;
  EXPECT_EQ(json::parse(scene.out)["torque_matrix"], json::parse(file.out)["torque_matrix"]);
  // The scene flags apply: another thrust axis gives other matrices.
  const CliResult flipped = RunIn(dir, "convert '" + LayoutPath("example-bus.gltf") + "' '" +
                                           dir.File("flipped.json") + "' --thrust-axis -z");
  ASSERT_EQ(flipped.exit_code, 0) << flipped.err;
  const CliResult info = RunIn(dir, "info '" + dir.File("flipped.json") + "' --json");
  EXPECT_NE(json::parse(info.out)["torque_matrix"], json::parse(file.out)["torque_matrix"]);
}

TEST(ConvertCommand, AuditsARealPx4AirframeAndSaysWhatIsDefaulted) {
  const TempDir dir;
  const std::string out = dir.File("quad.json");
  const CliResult r =
      RunIn(dir, "convert '" + HandWritten("quad_x_airframe") + "' '" + out + "' --from px4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("note: PX4 defaults used for parameters the file does not set"));
  // A quadrotor cannot push down or sideways: its force set is flat, its torque set spans.
  const CliResult torque = RunIn(dir, "redundancy '" + out + "' --json");
  ASSERT_EQ(torque.exit_code, 0) << torque.err;
  EXPECT_EQ(json::parse(torque.out)["positively_spanning"], true);
  const CliResult wrench = RunIn(dir, "redundancy '" + out + "' --space wrench --json");
  ASSERT_EQ(wrench.exit_code, 0) << wrench.err;
  EXPECT_EQ(json::parse(wrench.out)["redundancy_level"], -1);
}

TEST(ConvertCommand, MatrixFormIntoAPoseFormatIsRefusedWithNothingWritten) {
  const TempDir dir;
  const std::string out = dir.File("c3.sdf");
  const CliResult r =
      RunIn(dir, "convert '" + LayoutPath("ghobadi2020-config3.json") + "' '" + out + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(
      r.err,
      HasSubstr(
          "export_layout(sdf): thrusters[0]: expected a thruster with position_m and direction"));
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(ConvertCommand, MalformedImportsExit3NamingFileAndElement) {
  const TempDir dir;
  const std::string sdf = dir.Write("bad.sdf",
                                    "<sdf version='1.9'>\n<model name='m'>\n<link name='t'/>\n"
                                    "<plugin name='gz::sim::systems::SpacecraftThrusterModel'>\n"
                                    "<linkName>t</linkName>\n</plugin>\n</model>\n</sdf>\n");
  CliResult r = RunIn(dir, "convert '" + sdf + "' '" + dir.File("x.json") + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(
      r.err,
      HasSubstr(sdf +
                ": line 4 <plugin name=\"gz::sim::systems::SpacecraftThrusterModel\">/maxThrust: "
                "expected an element <maxThrust>, found nothing"));
  const std::string params = dir.Write("bad.params", "1\t1\tCA_ROTOR_COUNT\t1.5\t6\n");
  r = RunIn(dir, "ams '" + params + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err,
              HasSubstr(params + ": line 1: CA_ROTOR_COUNT: expected an integer in [1, 10000]"));
  r = RunIn(dir, "convert '" + params + "' '" + dir.File("x.json") + "' --from gazebo");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("--from: expected one of thrustspace, sdf, urdf, px4"));
  EXPECT_FALSE(std::filesystem::exists(dir.File("x.json")));
}

}  // namespace
}  // namespace thrustspace::testing
