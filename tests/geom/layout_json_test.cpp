#include "geom/layout_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "geom/input_error.h"
#include "tests/test_support.h"

namespace thrustspace::geom {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr const char* kSource = "bad.json";

Layout ParseLayout(const std::string& text, const std::string& base_dir = "") {
  return layout_from_json_text(text, kSource, base_dir);
}

// A valid layout with two thrusters; the bad-input cases below each break one thing.
std::string Valid(const std::string& thrusters = R"([
    {"id": "a", "position_m": [0.3, 0, 0.3], "direction": [0, 1, 0]},
    {"id": "b", "torque_arm_m": [-0.7, 0, 0.7], "max_thrust_N": 0.5}])",
                  const std::string& extra = "") {
  return R"({"format": "thrustspace-layout/1", "name": "t",
             "defaults": {"max_thrust_N": 1.0, "isp_s": 72, "failure_rate_per_s": 1e-4},)" +
         extra + R"( "thrusters": )" + thrusters + "}";
}

TEST(LayoutJson, ReadsBothFormsWithDefaults) {
  const Layout layout = ParseLayout(Valid());
  ASSERT_EQ(layout.size(), 2);
  EXPECT_EQ(layout.name, "t");
  const Thruster& a = layout.thrusters[0];
  EXPECT_TRUE(a.is_geometric());
  EXPECT_EQ(*a.r_TB_B_m, Eigen::Vector3d(0.3, 0, 0.3));
  EXPECT_EQ(*a.u_T_B, Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(a.max_thrust_N, 1.0);
  EXPECT_EQ(a.min_thrust_N, 0.0);
  EXPECT_EQ(*a.isp_s, 72.0);
  EXPECT_EQ(*a.failure_rate_per_s, 1e-4);
  const Thruster& b = layout.thrusters[1];
  EXPECT_FALSE(b.is_geometric());
  EXPECT_FALSE(b.has_force_direction());
  EXPECT_EQ(*b.torque_arm_m, Eigen::Vector3d(-0.7, 0, 0.7));
  EXPECT_EQ(b.max_thrust_N, 0.5);
  EXPECT_FALSE(layout.has_force_directions());
}

TEST(LayoutJson, DefaultIdsFollowFileOrder) {
  const Layout layout =
      ParseLayout(Valid(R"([{"torque_arm_m": [1, 0, 0]}, {"torque_arm_m": [-1, 0, 0]},
                                        {"torque_arm_m": [0, 1, 0]}])"));
  EXPECT_EQ(layout.ids(), (std::vector<std::string>{"1", "2", "3"}));
}

TEST(LayoutJson, NormalisesDirectionsExactlyForAxesAndTinyOrHugeVectors) {
  const Layout layout = ParseLayout(Valid(R"([
      {"position_m": [0, 0, 1], "direction": [0, 0, 7]},
      {"position_m": [0, 0, 1], "direction": [3e-308, 0, 0]},
      {"position_m": [0, 0, 1], "direction": [1e308, -1e308, 0]}])"));
  EXPECT_EQ(*layout.thrusters[0].u_T_B, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(*layout.thrusters[1].u_T_B, Eigen::Vector3d(1, 0, 0));
  const Eigen::Vector3d diagonal = *layout.thrusters[2].u_T_B;
  EXPECT_DOUBLE_EQ(diagonal.norm(), 1.0);
  EXPECT_EQ(diagonal[0], -diagonal[1]);
  // Below the smallest normal double a direction is noise, not a choice: refused (issue 11).
  EXPECT_THAT(
      [] { ParseLayout(Valid(R"([{"position_m": [0, 0, 1], "direction": [5e-324, 0, 0]}])")); },
      ::testing::ThrowsMessage<InputError>(::testing::HasSubstr(
          "thrusters[0].direction: expected a direction with a component of normal size")));
}

TEST(LayoutJson, TwoSidedActuatorAndOwnValuesOverrideDefaults) {
  const Layout layout = ParseLayout(Valid(
      R"([{"torque_arm_m": [1, 0, 0], "min_thrust_N": -2, "max_thrust_N": 2, "isp_s": 200}])"));
  const Thruster& t = layout.thrusters[0];
  EXPECT_TRUE(t.is_two_sided());
  EXPECT_EQ(t.min_thrust_N, -2.0);
  EXPECT_EQ(t.max_thrust_N, 2.0);
  EXPECT_EQ(*t.isp_s, 200.0);
}

TEST(LayoutJson, MatrixFormWithForceDirectionHasForceSpace) {
  const Layout layout =
      ParseLayout(Valid(R"([{"torque_arm_m": [0, 0, 0.3], "force_direction": [0, 2, 0]}])"));
  EXPECT_TRUE(layout.has_force_directions());
  EXPECT_EQ(*layout.thrusters[0].u_T_B, Eigen::Vector3d(0, 1, 0));
}

TEST(LayoutJson, MissionSpacecraftAndCentreOfMass) {
  const Layout layout = ParseLayout(Valid(R"([{"torque_arm_m": [1, 0, 0]}])",
                                          R"("center_of_mass_m": [0.01, 0, -0.02],
         "mission": {"duration_s": 400, "required_torque_Nm": 0.1, "required_force_N": 0.5,
                     "target_reliability": 0.995,
                     "redundancy_level": 2},
         "spacecraft": {"mass_kg": 150, "inertia_kgm2": [[9, 0.1, 0], [0.1, 13, 0], [0, 0, 13]]},)"));
  EXPECT_EQ(layout.center_of_mass_m, Eigen::Vector3d(0.01, 0, -0.02));
  EXPECT_EQ(*layout.mission.duration_s, 400.0);
  EXPECT_EQ(*layout.mission.required_torque_Nm, 0.1);
  EXPECT_EQ(*layout.mission.required_force_N, 0.5);
  EXPECT_EQ(*layout.mission.target_reliability, 0.995);
  EXPECT_EQ(*layout.mission.redundancy_level, 2);
  EXPECT_EQ(*layout.spacecraft.mass_kg, 150.0);
  EXPECT_EQ((*layout.spacecraft.inertia_kgm2)(0, 1), 0.1);
}

TEST(LayoutJson, NameDefaultsToFileStemAndMessagesNameTheFile) {
  const Layout layout = layout_from_json_text(
      R"({"format": "thrustspace-layout/1", "thrusters": [{"torque_arm_m": [1,0,0],
          "max_thrust_N": 1}]})",
      "dir/my-layout.json", "");
  EXPECT_EQ(layout.name, "my-layout");
  EXPECT_THAT([] { layout_from_json_file("/nonexistent/x.json"); },
              ::testing::ThrowsMessage<InputError>(
                  AllOf(HasSubstr("/nonexistent/x.json"), HasSubstr("no such file"))));
}

TEST(LayoutJson, SpacecraftMeshIsLoadedRelativeToTheLayout) {
  const thrustspace::testing::TempDir dir;
  dir.Write("box.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
  const std::string path = dir.Write(
      "l.json", Valid(R"([{"torque_arm_m": [1, 0, 0]}])", R"("spacecraft": {"mesh": "box.obj"},)"));
  const Layout layout = layout_from_json_file(path);
  EXPECT_EQ(layout.body.triangles.rows(), 4);
  EXPECT_EQ(layout.body.vertices_m.rows(), 12);  // the OBJ reader splits vertices per face
}

// --- the bad-input catalogue: each case names the field path and what was expected ------------

struct BadCase {
  const char* name;
  std::string text;
  std::string field;     // the JSON path the message must name
  std::string expected;  // a piece of the "expected ..." part
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class LayoutJsonBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(LayoutJsonBadInput, NamesFileFieldAndExpectation) {
  const BadCase& c = GetParam();
  try {
    ParseLayout(c.text);
    FAIL() << "no error for " << c.name;
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_THAT(message, HasSubstr(std::string(kSource) + ": ")) << message;
    EXPECT_THAT(message, HasSubstr(c.field)) << message;
    EXPECT_THAT(message, HasSubstr(c.expected)) << message;
    EXPECT_THAT(message, HasSubstr("found")) << message;
  }
}

const std::string kArm = R"("torque_arm_m": [1, 0, 0])";
std::string One(const std::string& body) { return Valid("[{" + body + "}]"); }

INSTANTIATE_TEST_SUITE_P(
    Catalogue, LayoutJsonBadInput,
    ::testing::Values(
        BadCase{"truncated", Valid().substr(0, 80), "well-formed JSON", "parse error"},
        BadCase{"nan_literal", One(R"("torque_arm_m": [NaN, 0, 0])"), "well-formed JSON", "line"},
        BadCase{"infinity_overflow", One(R"("torque_arm_m": [1e400, 0, 0])"), "well-formed JSON",
                "overflow"},
        BadCase{"root_not_object", "[1, 2]", "expected an object", "array"},
        BadCase{"format_missing", R"({"thrusters": []})", "format", "thrustspace-layout/1"},
        BadCase{"format_wrong", R"({"format": "thrustspace-layout/2", "thrusters": []})", "format",
                "thrustspace-layout/1"},
        BadCase{"unknown_top_key", Valid("[{" + kArm + "}]", R"("mision": {},)"), "mision",
                "one of the keys"},
        BadCase{"duplicate_top_key", Valid("[{" + kArm + "}]", R"("name": "again",)"), "name",
                "each key once"},
        BadCase{"description_not_string", Valid("[{" + kArm + "}]", R"("description": 5,)"),
                "description", "a string"},
        BadCase{"thrusters_missing",
                R"({"format": "thrustspace-layout/1", "defaults": {"max_thrust_N": 1}})",
                "thrusters", "a list of thrusters"},
        BadCase{"thrusters_not_array", Valid(R"({"id": "1"})"), "thrusters", "an array"},
        BadCase{"thrusters_empty", Valid("[]"), "thrusters", "at least one thruster"},
        BadCase{"thruster_not_object", Valid("[3]"), "thrusters[0]", "an object"},
        BadCase{"unknown_thruster_key", One(kArm + R"(, "max_thrust": 2)"),
                "thrusters[0].max_thrust", "one of the keys"},
        BadCase{"duplicate_thruster_key",
                Valid("[{" + kArm + "}, {" + kArm + R"(, "isp_s": 1, "isp_s": 2}])"),
                "thrusters[1].isp_s", "each key once"},
        BadCase{"max_thrust_string", One(kArm + R"(, "max_thrust_N": "0.5")"),
                "thrusters[0].max_thrust_N", "a number"},
        BadCase{"max_thrust_missing",
                R"({"format": "thrustspace-layout/1", "thrusters": [{)" + kArm + "}]}",
                "thrusters[0].max_thrust_N", "defaults.max_thrust_N"},
        BadCase{"max_thrust_negative", One(kArm + R"(, "max_thrust_N": -1)"),
                "thrusters[0].max_thrust_N", "a thrust in (0, 1e6]"},
        BadCase{"min_not_below_max", One(kArm + R"(, "min_thrust_N": 1, "max_thrust_N": 1)"),
                "thrusters[0].min_thrust_N", "min_thrust_N < max_thrust_N"},
        BadCase{"defaults_min_above_max",
                R"({"format": "thrustspace-layout/1",
                    "defaults": {"max_thrust_N": 1, "min_thrust_N": 2}, "thrusters": [{)" +
                    kArm + "}]}",
                "defaults.min_thrust_N", "min_thrust_N < max_thrust_N"},
        BadCase{"isp_zero", One(kArm + R"(, "isp_s": 0)"), "thrusters[0].isp_s",
                "specific impulse in (0, 1e7]"},
        BadCase{"min_on_time_long", One(kArm + R"(, "min_on_time_s": 11)"),
                "thrusters[0].min_on_time_s", "minimum on-time in [0, 10] [s]"},
        BadCase{"min_on_time_default_negative",
                R"({"format": "thrustspace-layout/1",
                    "defaults": {"max_thrust_N": 1, "min_on_time_s": -0.01},
                    "thrusters": [{)" +
                    kArm + "}]}",
                "defaults.min_on_time_s", "minimum on-time in [0, 10] [s]"},
        BadCase{"failure_rate_negative",
                R"({"format": "thrustspace-layout/1",
                    "defaults": {"max_thrust_N": 1, "failure_rate_per_s": -1e-4},
                    "thrusters": [{)" +
                    kArm + "}]}",
                "defaults.failure_rate_per_s", "failure rate in [0, 1e3]"},
        BadCase{"unknown_defaults_key",
                R"({"format": "thrustspace-layout/1", "defaults": {"max_thrust": 1},
                    "thrusters": [{)" +
                    kArm + "}]}",
                "defaults.max_thrust", "one of the keys"},
        BadCase{"direction_zero", One(R"("position_m": [1, 0, 0], "direction": [0, 0, 0])"),
                "thrusters[0].direction", "non-zero length"},
        BadCase{"direction_two_components", One(R"("position_m": [1, 0, 0], "direction": [0, 1])"),
                "thrusters[0].direction", "an array of 3 numbers"},
        BadCase{"direction_component_string",
                One(R"("position_m": [1, 0, 0], "direction": [0, "1", 0])"),
                "thrusters[0].direction[1]", "a number"},
        BadCase{"position_component_null",
                One(R"("position_m": [1, null, 0], "direction": [0, 1, 0])"),
                "thrusters[0].position_m[1]", "a number"},
        BadCase{"position_without_direction", One(R"("position_m": [1, 0, 0])"),
                "thrusters[0].direction", "a direction beside position_m"},
        BadCase{"direction_without_position", One(R"("direction": [1, 0, 0])"),
                "thrusters[0].position_m", "a position"},
        BadCase{"both_forms",
                One(R"("position_m": [1, 0, 0], "direction": [0, 1, 0], "torque_arm_m": [0,0,1])"),
                "thrusters[0].position_m", "either position_m + direction"},
        BadCase{"neither_form", One(R"("id": "x")"), "thrusters[0]",
                "position_m + direction or torque_arm_m"},
        BadCase{"force_direction_without_arm",
                One(R"("position_m": [1, 0, 0], "direction": [0, 1, 0],
                       "force_direction": [0, 1, 0])"),
                "thrusters[0].force_direction", "only beside torque_arm_m"},
        BadCase{"force_direction_zero", One(kArm + R"(, "force_direction": [0, 0, 0])"),
                "thrusters[0].force_direction", "non-zero length"},
        BadCase{"torque_arm_null", One(R"("torque_arm_m": null)"), "thrusters[0].torque_arm_m",
                "an array of 3 numbers"},
        BadCase{
            "duplicate_id",
            Valid(
                R"([{"id": "7", "torque_arm_m": [1,0,0]}, {"id": "7", "torque_arm_m": [0,1,0]}])"),
            "thrusters[1].id", "a unique id (thrusters[0] has it already)"},
        BadCase{"id_not_string", One(R"("id": 3, "torque_arm_m": [1, 0, 0])"), "thrusters[0].id",
                "a string"},
        BadCase{"id_empty", One(R"("id": "", "torque_arm_m": [1, 0, 0])"), "thrusters[0].id",
                "an id of 1 to 64 letters"},
        BadCase{"id_with_comma", One(R"("id": "1,2", "torque_arm_m": [1, 0, 0])"),
                "thrusters[0].id", "no commas, quotes"},
        BadCase{"id_with_quote", One(R"("id": "a\"b", "torque_arm_m": [1, 0, 0])"),
                "thrusters[0].id", "no commas, quotes"},
        BadCase{"id_with_newline", One(R"("id": "a\nb", "torque_arm_m": [1, 0, 0])"),
                "thrusters[0].id", "\\x0a"},
        BadCase{"id_with_nul", One(R"("id": "a\u0000b", "torque_arm_m": [1, 0, 0])"),
                "thrusters[0].id", "\\x00"},
        BadCase{"id_with_colon", One(R"("id": "3:on", "torque_arm_m": [1, 0, 0])"),
                "thrusters[0].id", "colons"},
        BadCase{"centre_of_mass_short", Valid("[{" + kArm + "}]", R"("center_of_mass_m": [0, 0],)"),
                "center_of_mass_m", "an array of 3 numbers"},
        BadCase{"mission_duration_zero",
                Valid("[{" + kArm + "}]", R"("mission": {"duration_s": 0},)"), "mission.duration_s",
                "a duration > 0"},
        BadCase{"mission_required_force_negative",
                Valid("[{" + kArm + "}]", R"("mission": {"required_force_N": -1},)"),
                "mission.required_force_N", "a force >= 0 [N]"},
        BadCase{"mission_reliability_above_one",
                Valid("[{" + kArm + "}]", R"("mission": {"target_reliability": 1.5},)"),
                "mission.target_reliability", "strictly between 0 and 1"},
        BadCase{"mission_redundancy_fraction",
                Valid("[{" + kArm + "}]", R"("mission": {"redundancy_level": 1.5},)"),
                "mission.redundancy_level", "an integer"},
        BadCase{"mission_unknown_key",
                Valid("[{" + kArm + "}]", R"("mission": {"duration": 400},)"), "mission.duration",
                "one of the keys"},
        BadCase{"spacecraft_mass_negative",
                Valid("[{" + kArm + "}]", R"("spacecraft": {"mass_kg": -150},)"),
                "spacecraft.mass_kg", "a mass in [1e-3, 1e7]"},
        BadCase{"spacecraft_mass_absurd",
                Valid("[{" + kArm + "}]", R"("spacecraft": {"mass_kg": 1e300},)"),
                "spacecraft.mass_kg", "a mass in [1e-3, 1e7]"},
        BadCase{
            "inertia_huge",
            Valid(
                "[{" + kArm + "}]",
                R"("spacecraft": {"inertia_kgm2": [[1e308, 0, 0], [0, 1e308, 0], [0, 0, 1e308]]},)"),
            "spacecraft.inertia_kgm2", "principal moments in [1e-9, 1e9]"},
        BadCase{
            "inertia_tiny",
            Valid(
                "[{" + kArm + "}]",
                R"("spacecraft": {"inertia_kgm2": [[1e-300, 0, 0], [0, 1e-300, 0], [0, 0, 1e-300]]},)"),
            "spacecraft.inertia_kgm2", "principal moments in [1e-9, 1e9]"},
        BadCase{
            "inertia_ill_conditioned",
            Valid("[{" + kArm + "}]",
                  R"("spacecraft": {"inertia_kgm2": [[1e6, 0, 0], [0, 1e6, 0], [0, 0, 1e-6]]},)"),
            "spacecraft.inertia_kgm2", "the smallest at least 1e-9 of the largest"},
        BadCase{"nested_deeply",
                Valid("[{" + kArm + "}]", "\"description\": " + std::string(100000, '[') +
                                              std::string(100000, ']') + ","),
                "description", "JSON nested at most 64 levels deep"},
        BadCase{"inertia_not_symmetric",
                Valid("[{" + kArm + "}]",
                      R"("spacecraft": {"inertia_kgm2": [[9, 1, 0], [0, 13, 0], [0, 0, 13]]},)"),
                "spacecraft.inertia_kgm2[0][1]", "symmetric"},
        BadCase{"inertia_not_positive_definite",
                Valid("[{" + kArm + "}]",
                      R"("spacecraft": {"inertia_kgm2": [[9, 0, 0], [0, -13, 0], [0, 0, 13]]},)"),
                "spacecraft.inertia_kgm2", "positive definite"},
        BadCase{"inertia_row_short",
                Valid("[{" + kArm + "}]",
                      R"("spacecraft": {"inertia_kgm2": [[9, 0, 0], [0, 13], [0, 0, 13]]},)"),
                "spacecraft.inertia_kgm2[1]", "an array of 3 numbers"},
        BadCase{"spacecraft_mesh_missing",
                Valid("[{" + kArm + "}]", R"("spacecraft": {"mesh": "nope.glb"},)"),
                "spacecraft.mesh", "an existing mesh file"},
        BadCase{"import_and_thrusters",
                Valid("[{" + kArm + "}]", R"("import": {"mesh": "bus.glb"},)"), "thrusters",
                "not both"},
        BadCase{"import_without_mesh",
                R"({"format": "thrustspace-layout/1", "import": {"thrust_axis": "+z"}})",
                "import.mesh", "the scene file to import"},
        BadCase{"import_unknown_key",
                R"({"format": "thrustspace-layout/1", "import": {"mesh": "a.glb", "axis": "+z"}})",
                "import.axis", "one of the keys"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace thrustspace::geom
