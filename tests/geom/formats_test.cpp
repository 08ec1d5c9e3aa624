// Other tools' formats (geom/formats.h): hand-written files in each format import to the matrices
// worked out by hand here; every shipped layout survives each export and import to 1e-12; malformed
// files are refused naming the file and the element.
#include "geom/formats.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "geom/effectiveness.h"
#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "tests/test_support.h"

namespace thrustspace::geom {
namespace {

using ::testing::HasSubstr;
using thrustspace::testing::LayoutPath;
using thrustspace::testing::ListedLayouts;
using thrustspace::testing::TempDir;

std::string FormatFile(const std::string& name) {
  return std::string(THRUSTSPACE_FORMATS_DIR) + "/" + name;
}

// Columns given as rows of the expected matrix (3 x n).
void ExpectMatrix(const Eigen::MatrixXd& actual, const std::vector<std::vector<double>>& columns,
                  double tolerance = 1e-12) {
  ASSERT_EQ(actual.cols(), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t j = 0; j < columns.size(); ++j) {
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(actual(r, static_cast<Eigen::Index>(j)), columns[j][static_cast<std::size_t>(r)],
                  tolerance)
          << "row " << r << ", column " << j;
    }
  }
}

TEST(Formats, HandWrittenGazeboSdfImports) {
  const Layout layout = load_layout(FormatFile("gazebo_spacecraft.sdf"));
  EXPECT_EQ(layout.name, "spacecraft");
  EXPECT_EQ(layout.ids(), (std::vector<std::string>{"0", "1", "2"}));  // actuatorNumber order
  EXPECT_TRUE(layout.center_of_mass_m.isApprox(Eigen::Vector3d(0.01, 0, 0)));
  EXPECT_EQ(*layout.spacecraft.mass_kg, 10.0);
  EXPECT_EQ((*layout.spacecraft.inertia_kgm2)(2, 2), 0.4);
  // thruster_0 at (0.2, 0.1, 0) pushing +x (pitch 90 deg), thruster_1 at (-0.2, 0, 0.1) pushing -y
  // (quaternion: 90 deg about x), thruster_2 at (0, 0, -0.3) pushing +z; arms about c = (0.01, 0,
  // 0).
  ExpectMatrix(effectiveness_matrix(layout, Space::kForce), {{1, 0, 0}, {0, -1, 0}, {0, 0, 1}});
  ExpectMatrix(effectiveness_matrix(layout, Space::kTorque),
               {{0, 0, -0.1}, {0.1, 0, 0.21}, {0, 0.01, 0}});
  EXPECT_EQ(layout.thrusters[2].max_thrust_N, 0.7);
  EXPECT_EQ(layout.thrusters[0].min_thrust_N, 0.0);
}

TEST(Formats, HandWrittenRosUrdfImports) {
  const Layout layout = load_layout(FormatFile("ros_thrusters.urdf"));
  EXPECT_EQ(layout.ids(), (std::vector<std::string>{"rcs_a", "rcs_b"}));
  EXPECT_TRUE(layout.center_of_mass_m.isApprox(Eigen::Vector3d(0, 0, 0.05)));
  EXPECT_EQ(*layout.spacecraft.mass_kg, 20.0);
  // Through the bracket at (0.5, 0, 0): rcs_a at (0.5, 0.1, 0) pushing +y, rcs_b at (0.5, -0.1, 0)
  // pushing -z.
  ExpectMatrix(effectiveness_matrix(layout, Space::kForce), {{0, 1, 0}, {0, 0, -1}});
  ExpectMatrix(effectiveness_matrix(layout, Space::kTorque), {{0.05, 0, 0.5}, {0.1, 0.5, 0}});
  EXPECT_EQ(layout.thrusters[1].max_thrust_N, 3.0);
}

TEST(Formats, HandWrittenPx4ParametersImportWithTheirReactionTorques) {
  // A quadrotor X: column (p x a) - KM a = (-py, px, KM) for a = (0, 0, -1).
  for (const char* file : {"quad_x.params", "quad_x_airframe"}) {
    SCOPED_TRACE(file);
    const Layout layout = import_layout(FormatFile(file), LayoutFormat::kPx4);
    EXPECT_EQ(layout.ids(), (std::vector<std::string>{"rotor0", "rotor1", "rotor2", "rotor3"}));
    EXPECT_TRUE(layout.is_matrix_form());
    ExpectMatrix(
        effectiveness_matrix(layout, Space::kTorque),
        {{-0.25, 0.15, 0.05}, {0.25, -0.15, 0.05}, {0.25, 0.15, -0.05}, {-0.25, -0.15, -0.05}},
        1e-7);
    ExpectMatrix(effectiveness_matrix(layout, Space::kForce),
                 {{0, 0, -1}, {0, 0, -1}, {0, 0, -1}, {0, 0, -1}});
    EXPECT_EQ(layout.thrusters[0].max_thrust_N, 6.5);
  }
  // The airframe script leaves axes and two KMs to PX4's defaults: said, not silent.
  const Layout script = import_layout(FormatFile("quad_x_airframe"), LayoutFormat::kPx4);
  ASSERT_EQ(script.warnings.size(), 1u);
  EXPECT_THAT(script.warnings[0], HasSubstr("CA_ROTOR0_KM = 0.05"));
  EXPECT_THAT(script.warnings[0], HasSubstr("CA_ROTOR3_AZ = -1"));
}

TEST(Formats, HandWrittenBasiliskFilesImport) {
  // The message dump: numThrusters of the fixed-size array; c = r_BcB_B = (0, 0, 0.1); the third
  // thruster's swirl torque 0.02 N·m at 2 N adds 0.01 along its axis.
  const Layout dump = load_layout(FormatFile("basilisk_thr_config.json"));
  ASSERT_EQ(dump.size(), 3);
  ExpectMatrix(effectiveness_matrix(dump, Space::kTorque),
               {{0.1, 0, 1}, {-1, 0, 0}, {0.01, 0.9, 0}});
  ExpectMatrix(effectiveness_matrix(dump, Space::kForce), {{0, 1, 0}, {0, 0, -1}, {1, 0, 0}});
  // The factory snippet: MOOG_Monarc_1's own 0.9 N and 227.5 s, explicit values otherwise.
  const Layout snippet = load_layout(FormatFile("basilisk_scenario.py"));
  EXPECT_EQ(snippet.ids(), (std::vector<std::string>{"1", "T2", "3"}));
  ExpectMatrix(effectiveness_matrix(snippet, Space::kTorque), {{0, 0, 1}, {0, 0, 1}, {0.5, 0, 0}});
  EXPECT_EQ(snippet.thrusters[0].max_thrust_N, 0.9);
  EXPECT_EQ(*snippet.thrusters[0].isp_s, 227.5);
  EXPECT_EQ(snippet.thrusters[1].max_thrust_N, 1.5);
  EXPECT_EQ(*snippet.thrusters[2].isp_s, 60.0);
  // MinOnTime in force only with useMinPulseTime=True (the type's 20 ms, an explicit 50 ms); the
  // second's MinOnTime without it is what Basilisk zeroes, said in a warning.
  EXPECT_EQ(*snippet.thrusters[0].min_on_time_s, 0.020);
  EXPECT_FALSE(snippet.thrusters[1].min_on_time_s.has_value());
  EXPECT_EQ(*snippet.thrusters[2].min_on_time_s, 0.05);
  ASSERT_EQ(snippet.warnings.size(), 1u);
  EXPECT_THAT(snippet.warnings[0], HasSubstr("MinOnTime without useMinPulseTime=True"));
  // Both Basilisk writers carry it back.
  for (LayoutFormat format : {LayoutFormat::kBasiliskPython, LayoutFormat::kBasiliskJson}) {
    std::vector<std::string> dropped;
    const Layout back =
        import_layout_text(export_layout(snippet, format, &dropped), "back", format);
    EXPECT_EQ(*back.thrusters[0].min_on_time_s, 0.020);
    EXPECT_FALSE(back.thrusters[1].min_on_time_s.has_value());
    EXPECT_EQ(*back.thrusters[2].min_on_time_s, 0.05);
    EXPECT_TRUE(dropped.empty()) << dropped.front();
  }
  std::vector<std::string> dropped;
  export_layout(snippet, LayoutFormat::kSdf, &dropped);
  EXPECT_THAT(dropped, ::testing::Contains(HasSubstr("the minimum on-times (min_on_time_s)")));
}

// Our own format is lossless: every shipped layout (failure modes, groups, inhibit modes,
// uncertainty, mission, spacecraft) writes, reads back and writes again to the same text, and
// says it dropped nothing.
TEST(Formats, ThrustspaceFormatCarriesEverything) {
  int layouts = 0, with_events = 0;
  for (const std::string& name : ListedLayouts()) {
    if (name.find(".json") == std::string::npos) continue;
    SCOPED_TRACE(name);
    const Layout layout = load_layout(LayoutPath(name));
    std::vector<std::string> dropped;
    const std::string text = export_layout(layout, LayoutFormat::kThrustspace, &dropped);
    if (layout.body.vertices_m.rows() == 0) {
      EXPECT_TRUE(dropped.empty()) << dropped.front();
    }
    const Layout back = import_layout_text(text, LayoutPath(name), LayoutFormat::kThrustspace);
    EXPECT_EQ(export_layout(back, LayoutFormat::kThrustspace, nullptr), text);
    ASSERT_EQ(back.failure_groups.size(), layout.failure_groups.size());
    ASSERT_EQ(back.modes.size(), layout.modes.size());
    EXPECT_EQ(back.has_uncertainty(), layout.has_uncertainty());
    for (int i = 0; i < layout.size(); ++i) {
      EXPECT_EQ(back.thrusters[i].failure_modes.size(), layout.thrusters[i].failure_modes.size());
      EXPECT_EQ(back.thrusters[i].degraded_fraction, layout.thrusters[i].degraded_fraction);
      EXPECT_EQ(back.thrusters[i].errors.direction_error_deg,
                layout.thrusters[i].errors.direction_error_deg);
    }
    with_events += !layout.failure_groups.empty();
    ++layouts;
  }
  EXPECT_GE(layouts, 7);
  EXPECT_GE(with_events, 1);
}

TEST(Formats, HandWritten42ThrusterBlockImports) {
  const Layout layout = import_layout(FormatFile("SC_Thrusters.txt"), LayoutFormat::kNasa42);
  ASSERT_EQ(layout.size(), 2);
  ExpectMatrix(effectiveness_matrix(layout, Space::kTorque), {{0, -1, 1}, {2, 0, 0}});
  EXPECT_EQ(layout.thrusters[1].max_thrust_N, 0.5);
}

// What each format can express of a layout: geometric one-sided jets everywhere; matrix form with
// force directions and reversible jets in PX4 and ArduPilot.
bool Expressible(const Layout& layout, LayoutFormat format) {
  if (format == LayoutFormat::kThrustspace) return true;
  if (!layout.has_force_directions()) return false;
  const bool one_sided = std::all_of(layout.thrusters.begin(), layout.thrusters.end(),
                                     [](const Thruster& t) { return t.min_thrust_N == 0.0; });
  const bool symmetric = std::all_of(
      layout.thrusters.begin(), layout.thrusters.end(),
      [](const Thruster& t) { return t.min_thrust_N == 0.0 || t.min_thrust_N == -t.max_thrust_N; });
  if (format == LayoutFormat::kPx4 || format == LayoutFormat::kArduPilot) return symmetric;
  return layout.is_geometric() && one_sided;
}

TEST(Formats, EveryShippedLayoutSurvivesEachExportAndImport) {
  int round_trips = 0;
  for (const std::string& name : ListedLayouts()) {
    if (name.find(".json") == std::string::npos) continue;
    const Layout layout = load_layout(LayoutPath(name));
    for (const LayoutFormatInfo& format : layout_formats()) {
      SCOPED_TRACE(name + " via " + format.name);
      if (!Expressible(layout, format.format)) {
        EXPECT_THROW(export_layout(layout, format.format, nullptr), InputError);
        continue;
      }
      std::vector<std::string> dropped;
      const std::string text = export_layout(layout, format.format, &dropped);
      const Layout back =
          import_layout_text(text, "exported." + std::string(format.name), format.format);
      ASSERT_EQ(back.size(), layout.size());
      for (Space space : {Space::kTorque, Space::kForce}) {
        if (!has_space(layout, space)) continue;
        ASSERT_TRUE(has_space(back, space));
        const Eigen::MatrixXd difference =
            effectiveness_matrix(back, space) - effectiveness_matrix(layout, space);
        EXPECT_LE(difference.cwiseAbs().maxCoeff(), 1e-12);
      }
      for (int i = 0; i < layout.size(); ++i) {
        EXPECT_EQ(back.thrusters[i].max_thrust_N, layout.thrusters[i].max_thrust_N);
        EXPECT_EQ(back.thrusters[i].min_thrust_N, layout.thrusters[i].min_thrust_N);
      }
      if (format.format != LayoutFormat::kPx4 && format.format != LayoutFormat::kArduPilot &&
          format.format != LayoutFormat::kNasa42) {
        EXPECT_EQ(back.ids(), layout.ids());
      }
      ++round_trips;
    }
  }
  EXPECT_GE(round_trips, 30);
}

TEST(Formats, ArduPilotFactorTableReproducesTheWrenchMatrix) {
  const Layout layout = load_layout(LayoutPath("spheres.json"));
  const std::string lua = export_layout(layout, LayoutFormat::kArduPilot, nullptr);
  EXPECT_THAT(lua, HasSubstr("Motors_6DoF:add_motor(0, "));
  EXPECT_THAT(lua, HasSubstr("assert(Motors_6DoF:init(12)"));
  const ArduPilotTable table = parse_ardupilot_table(lua, "spheres.lua");
  ASSERT_EQ(table.factors.rows(), 12);
  EXPECT_LE(table.factors.cwiseAbs().maxCoeff(), 1.0);  // normalised per axis
  const Eigen::MatrixXd wrench = effectiveness_matrix(layout, Space::kWrench);
  EXPECT_LE((table.effectiveness() - wrench).cwiseAbs().maxCoeff(), 1e-12);
  // Throttle is upward thrust (-z), forward +x, right +y: a jet pushing +x has forward factor > 0.
  for (int i = 0; i < layout.size(); ++i) {
    const Eigen::Vector3d u = *layout.thrusters[i].u_T_B;
    EXPECT_EQ(table.factors(i, 4) > 0.0, u.x() > 0.5);
    EXPECT_EQ(table.factors(i, 3) > 0.0, u.z() < -0.5);
  }
}

void ExpectRefused(const std::string& text, LayoutFormat format, const std::string& file,
                   const std::string& element) {
  SCOPED_TRACE(file);
  try {
    import_layout_text(text, file, format);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.source(), file);
    EXPECT_THAT(std::string(error.what()), HasSubstr(element));
  }
}

TEST(Formats, MalformedFilesAreRefusedNamingTheFileAndElement) {
  ExpectRefused("<sdf><model name='m'>", LayoutFormat::kSdf, "broken.sdf", "line 1");
  ExpectRefused("<sdf version='1.9'><model name='m'><link name='base'/></model></sdf>",
                LayoutFormat::kSdf, "plain.sdf", "SpacecraftThrusterModel");
  ExpectRefused(
      "<sdf><model name='m'><link name='t'/><plugin "
      "name='gz::sim::systems::SpacecraftThrusterModel'>"
      "<linkName>t</linkName><maxThrust>-1</maxThrust></plugin></model></sdf>",
      LayoutFormat::kSdf, "negative.sdf",
      "<plugin name=\"gz::sim::systems::SpacecraftThrusterModel\">/maxThrust");
  ExpectRefused(
      "<sdf><model name='m'><link name='t'><pose>0 0 x 0 0 0</pose></link>"
      "<plugin "
      "name='gz::sim::systems::SpacecraftThrusterModel'><linkName>t</linkName><maxThrust>1</"
      "maxThrust>"
      "</plugin></model></sdf>",
      LayoutFormat::kSdf, "pose.sdf", "<pose>");
  ExpectRefused(
      "<sdf><model name='m'><plugin "
      "name='gz::sim::systems::SpacecraftThrusterModel'><linkName>nope</linkName>"
      "<maxThrust>1</maxThrust></plugin></model></sdf>",
      LayoutFormat::kSdf, "link.sdf", "linkName");
  ExpectRefused("<robot name='r'><link name='a'/><link name='b'/></robot>", LayoutFormat::kUrdf,
                "roots.urdf", "<gazebo>");
  ExpectRefused("1\t1\tCA_ROTOR0_PX\t0.1\t9\n", LayoutFormat::kPx4, "count.params",
                "CA_ROTOR_COUNT");
  ExpectRefused("1\t1\tCA_ROTOR_COUNT\t2\t6\n1\t1\tCA_ROTOR0_PX\tabc\t9\n", LayoutFormat::kPx4,
                "value.params", "line 2: CA_ROTOR0_PX");
  ExpectRefused("param set CA_ROTOR_COUNT\n", LayoutFormat::kPx4, "script", "line 1");
  ExpectRefused(
      "{\"thrusters\": [{\"rThrust_B\": [0, 0], \"tHatThrust_B\": [1, 0, 0], \"maxThrust\": 1}]}",
      LayoutFormat::kBasiliskJson, "short.json", "thrusters[0].rThrust_B");
  ExpectRefused(
      "{\"thrusters\": [{\"rThrust_B\": [0, 0, 0], \"tHatThrust_B\": [1, 0, 0], \"maxThrust\": 1, "
      "\"thrust\": 2}]}",
      LayoutFormat::kBasiliskJson, "key.json", "thrusters[0].thrust");
  ExpectRefused(
      "{\"thrusters\": [{\"rThrust_B\": [0, 0, 0], \"tHatThrust_B\": [0, 0, 0], \"maxThrust\": "
      "1}]}",
      LayoutFormat::kBasiliskJson, "zero.json", "thrusters[0]/tHatThrust_B");
  ExpectRefused("thFactory.create('Blank_Thruster', [0, 0, 0], [1, 0, 0])\n",
                LayoutFormat::kBasiliskPython, "blank.py", "line 1: MaxThrust");
  ExpectRefused(
      "************************* Thruster Parameters **************************\n"
      "1                             ! Number of Thrusters\n"
      "==============================  Thr 0  =================================\n"
      "PULSED                        ! Mode\n1.0 ! Thrust Force (N)\n-1 0 0 ! Thrust Axis\n0 ! "
      "Body\n0 ! Node\n",
      LayoutFormat::kNasa42, "node.42", "Location in Body");
  ExpectRefused("Motors_6DoF:add_motor(0, 1, 0, 0, 0, 0, 0, false, 1)\n", LayoutFormat::kArduPilot,
                "plain.lua", "thrustspace-axis-scale");
}

TEST(Formats, ExportsRefuseWhatTheFormatCannotSay) {
  const Layout matrix =
      load_layout(LayoutPath("ghobadi2020-config3.json"));  // matrix form, no forces
  for (LayoutFormat format : {LayoutFormat::kSdf, LayoutFormat::kUrdf, LayoutFormat::kPx4,
                              LayoutFormat::kBasiliskJson, LayoutFormat::kNasa42}) {
    try {
      export_layout(matrix, format, nullptr);
      ADD_FAILURE() << format_info(format).name;
    } catch (const InputError& error) {
      EXPECT_EQ(error.source(), "export_layout(" + std::string(format_info(format).name) + ")");
    }
  }
  std::vector<std::string> dropped;
  export_layout(load_layout(LayoutPath("example-bus-geometric.json")), LayoutFormat::kSdf,
                &dropped);
  ASSERT_FALSE(dropped.empty());
  EXPECT_THAT(dropped[0], HasSubstr("SDF: no place for the mission"));
}

TEST(Formats, FormatByExtensionAndName) {
  EXPECT_EQ(format_of_path("a.sdf", true), LayoutFormat::kSdf);
  EXPECT_EQ(format_of_path("a.URDF", true), LayoutFormat::kUrdf);
  EXPECT_EQ(format_of_path("a.params", true), LayoutFormat::kPx4);
  EXPECT_EQ(format_of_path("a.json", true), LayoutFormat::kThrustspace);
  EXPECT_EQ(format_of_path(FormatFile("basilisk_thr_config.json"), false),
            LayoutFormat::kBasiliskJson);
  EXPECT_EQ(parse_layout_format("px4", "--to"), LayoutFormat::kPx4);
  EXPECT_THROW(format_of_path("a.docx", true), InputError);
  EXPECT_THROW(parse_layout_format("gazebo", "--to"), InputError);
}

}  // namespace
}  // namespace thrustspace::geom
