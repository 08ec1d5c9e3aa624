// `thrustspace ams` and `thrustspace redundancy` end to end.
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

json RunJson(const TempDir& dir, const std::string& arguments, int expected_exit = 0) {
  const CliResult result = RunIn(dir, arguments);
  EXPECT_EQ(result.exit_code, expected_exit) << result.err;
  return expected_exit == 0 ? json::parse(result.out) : json();
}

TEST(AmsCommand, Config3KeysAndMissionSphere) {
  const TempDir dir;
  const json ams = RunJson(dir, "ams '" + LayoutPath("ghobadi2020-config3.json") + "' --json");
  for (const char* key : {"volume", "facets", "vertices", "inscribed_radius", "origin_interior"}) {
    EXPECT_TRUE(ams.contains(key)) << key;
  }
  EXPECT_EQ(ams["facets"].size(), 56u);
  EXPECT_EQ(ams["vertices"].size(), 58u);
  EXPECT_EQ(ams["origin_interior"], true);
  EXPECT_EQ(ams["sphere_radius"], 0.1);
  EXPECT_EQ(ams["sphere_source"], "mission.required_torque_Nm");
  EXPECT_EQ(ams["sphere_covered"], true);
  EXPECT_EQ(ams["facets"][0]["at_max"].size() + ams["facets"][0]["at_min"].size() +
                ams["facets"][0]["free"].size(),
            8u);
}

TEST(AmsCommand, FailureSubsetByIdsAndVerify) {
  const TempDir dir;
  const json ams = RunJson(dir, "ams '" + LayoutPath("ghobadi2020-config2.json") +
                                    "' --fail 1,8 --sphere 0.05 --verify --json");
  EXPECT_EQ(ams["failed"], json({"1", "8"}));
  EXPECT_EQ(ams["origin_interior"], false);
  EXPECT_EQ(ams["inscribed_radius"], 0.0);
  EXPECT_EQ(ams["sphere_covered"], false);
  EXPECT_EQ(ams["verified"]["hull"], true);
  EXPECT_EQ(ams["verified"]["mesh_volume"], true);
  EXPECT_EQ(ams["verified"]["closed_form"], true);
}

TEST(AmsCommand, WrenchSpaceWithForceScale) {
  const TempDir dir;
  const json ams = RunJson(
      dir, "ams '" + LayoutPath("spheres.json") + "' --space wrench --force-scale 0.1 --json");
  EXPECT_EQ(ams["ambient_dimension"], 6);
  EXPECT_EQ(ams["dimension"], 6);
  EXPECT_EQ(ams["force_scale_m"], 0.1);
  EXPECT_EQ(ams["facets"].size(), 12u);
  EXPECT_EQ(ams["facets"][0]["normal"].size(), 6u);
  // Six distinct generators in 6-D, a parallelotope: 2^6 vertices (the text said "0 vertices").
  EXPECT_EQ(ams["vertex_count"], 64);
  const CliResult text = RunIn(dir, "ams '" + LayoutPath("spheres.json") + "' --space wrench");
  EXPECT_THAT(text.out, HasSubstr("12 facets, 64 vertices (not listed in 6-D)"));
}

// ams --pure (issue 18 item 4): the exact pure-torque / pure-force slices of the wrench set.
TEST(AmsCommand, PureTorqueAndForceOfSpheresAndTheBus) {
  const TempDir dir;
  const json torque =
      RunJson(dir, "ams '" + LayoutPath("spheres.json") + "' --pure torque --sphere 0.02 --json");
  EXPECT_EQ(torque["pure"], "torque");
  EXPECT_EQ(torque["status"], "full");
  EXPECT_EQ(torque["dimension"], 3);
  EXPECT_EQ(torque["wrench_rank"], 6);
  EXPECT_EQ(torque["method"], "facets of W");
  EXPECT_EQ(torque["facet_count"], 6);  // six opposed pairs: a parallelepiped
  EXPECT_EQ(torque["vertices"].size(), 8u);
  EXPECT_EQ(torque["origin_interior"], true);
  EXPECT_NEAR(torque["inscribed_radius"].get<double>(), 0.02316, 1e-5);
  EXPECT_EQ(torque["sphere_covered"], true);
  EXPECT_EQ(torque["sphere_source"], "--sphere");
  // One jet lost: its partner can no longer be balanced the other way; 0 is on the boundary.
  const json failed =
      RunJson(dir, "ams '" + LayoutPath("spheres.json") + "' --pure torque --fail 1 --json");
  EXPECT_EQ(failed["failed"], json({"1"}));
  EXPECT_EQ(failed["origin_interior"], false);
  EXPECT_EQ(failed["inscribed_radius"], 0.0);
  EXPECT_LT(failed["volume"].get<double>(), torque["volume"].get<double>());
  // The example bus: its four opposed pairs all give torque in the x-y plane, so pure torque is
  // a polygon (no pure torque about z) and the mission's 0.2 N·m sphere is not covered.
  const std::string bus = LayoutPath("example-bus-geometric.json");
  const json flat = RunJson(dir, "ams '" + bus + "' --pure torque --json");
  EXPECT_EQ(flat["status"], "flat");
  EXPECT_EQ(flat["dimension"], 2);
  EXPECT_EQ(flat["wrench_rank"], 5);
  EXPECT_EQ(flat["method"], "projection");
  EXPECT_NEAR(std::abs(flat["plane_normal"][2].get<double>()), 1.0, 1e-12);
  EXPECT_EQ(flat["sphere_source"], "mission.required_torque_Nm");
  EXPECT_EQ(flat["sphere_covered"], false);
  const CliResult text = RunIn(dir, "ams '" + bus + "' --pure torque --strict");
  EXPECT_EQ(text.exit_code, 1);
  EXPECT_THAT(text.out, HasSubstr("flat (dimension 2): volume 0, area"));
  EXPECT_THAT(text.out,
              HasSubstr("required sphere 0.2 N·m (mission.required_torque_Nm): NOT covered"));
  // A torque-only layout has no force to hold at zero.
  const CliResult matrix = RunCli(
      "ams '" + LayoutPath("ghobadi2020-config3.json") + "' --pure torque", dir.File("stderr.txt"));
  EXPECT_EQ(matrix.exit_code, 3);
  EXPECT_THAT(matrix.err, HasSubstr("force_direction"));
}

TEST(AmsCommand, MatrixFormLayoutHasNoForceSpace) {
  const TempDir dir;
  const CliResult result = RunCli(
      "ams '" + LayoutPath("ghobadi2020-config1.json") + "' --space force", dir.File("stderr.txt"));
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_THAT(result.err, HasSubstr("force_direction"));
}

TEST(AmsCommand, UnknownFailIdExits3NamingTheFlag) {
  const TempDir dir;
  const CliResult result = RunCli("ams '" + LayoutPath("ghobadi2020-config2.json") + "' --fail 1,9",
                                  dir.File("stderr.txt"));
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_THAT(result.err, HasSubstr("--fail"));
  EXPECT_THAT(result.err, HasSubstr("\"9\""));
  EXPECT_TRUE(result.out.empty());
}

TEST(AmsCommand, HumanReadableSummary) {
  const TempDir dir;
  const CliResult result = RunCli("ams '" + LayoutPath("ghobadi2020-config1.json") + "' --vertices",
                                  dir.File("stderr.txt"));
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_THAT(result.out, HasSubstr("6 facets, 8 vertices"));
  EXPECT_THAT(result.out, HasSubstr("inscribed radius 0.63 N·m"));
  EXPECT_THAT(result.out, HasSubstr("covered"));
}

TEST(RedundancyCommand, PaperLevelsAndCutSets) {
  const TempDir dir;
  EXPECT_EQ(RunJson(dir, "redundancy '" + LayoutPath("ghobadi2020-config1.json") +
                             "' --json")["redundancy_level"],
            2);
  EXPECT_EQ(RunJson(dir, "redundancy '" + LayoutPath("ghobadi2020-config3.json") +
                             "' --json")["redundancy_level"],
            2);
  const json config2 =
      RunJson(dir, "redundancy '" + LayoutPath("ghobadi2020-config2.json") + "' --json");
  EXPECT_EQ(config2["redundancy_level"], 1);
  EXPECT_THAT(config2["minimal_cut_sets"], ::testing::Contains(json({"1", "8"})));
  EXPECT_FALSE(config2["critical_hyperplanes"].empty());
  const json spheres =
      RunJson(dir, "redundancy '" + LayoutPath("spheres.json") + "' --space wrench --json");
  EXPECT_EQ(spheres["redundancy_level"], 0);
  EXPECT_EQ(spheres["positively_spanning"], true);
}

TEST(RedundancyCommand, AfterFailures) {
  const TempDir dir;
  const json after =
      RunJson(dir, "redundancy '" + LayoutPath("ghobadi2020-config2.json") + "' --fail 1,8 --json");
  EXPECT_EQ(after["redundancy_level"], -1);
  EXPECT_EQ(after["positively_spanning"], false);
}

// --export writes the exact set the command computed: the binary STL holds one triangle per fanned
// facet corner (84 + 50 T bytes), the PLY header the pure set's vertex count. (The round trip
// through assimp's importer is tests/geom/mesh_file_test.cpp.)
TEST(AmsCommand, ExportWritesTheExactSetAsAMesh) {
  const TempDir dir;
  const json ams = RunJson(dir, "ams '" + LayoutPath("ghobadi2020-config3.json") +
                                    "' --json --export '" + dir.File("ams.stl") + "'");
  std::size_t triangles = 0;
  for (const json& facet : ams["facets"]) triangles += facet["vertices"].size() - 2;
  EXPECT_EQ(ams["exported"], json::array({dir.File("ams.stl")}));
  EXPECT_EQ(ReadBytes(dir.File("ams.stl")).size(), 84 + 50 * triangles);

  const json gltf = RunJson(dir, "ams '" + LayoutPath("spheres.json") +
                                     "' --fail 3 --json --export '" + dir.File("s.gltf") + "'");
  EXPECT_EQ(gltf["exported"], json::array({dir.File("s.gltf"), dir.File("s.bin")}));
  EXPECT_THAT(ReadBytes(dir.File("s.gltf")), HasSubstr("\"uri\": \"s.bin\""));
  EXPECT_EQ(ReadBytes(dir.File("s.bin")).size() % 4, 0u);

  const json pure = RunJson(dir, "ams '" + LayoutPath("spheres.json") +
                                     "' --pure torque --json --export '" + dir.File("p.ply") + "'");
  EXPECT_THAT(ReadBytes(dir.File("p.ply")),
              HasSubstr("element vertex " + std::to_string(pure["vertices"].size()) + "\n"));
  const CliResult text = RunIn(dir, "ams '" + LayoutPath("ghobadi2020-config2.json") +
                                        "' --export '" + dir.File("c2.glb") + "'");
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_THAT(text.out, HasSubstr("exported " + dir.File("c2.glb")));
  EXPECT_EQ(ReadBytes(dir.File("c2.glb")).substr(0, 4), "glTF");
}

TEST(AmsCommand, ExportRefusesAnUnknownFormatOrA6DSetAndWritesNothing) {
  const TempDir dir;
  const CliResult dae =
      RunIn(dir, "ams '" + LayoutPath("spheres.json") + "' --export '" + dir.File("a.dae") + "'");
  EXPECT_EQ(dae.exit_code, 3);
  EXPECT_THAT(dae.err, HasSubstr("--export: expected a mesh file ending .gltf, .glb, .ply, .stl"));
  EXPECT_TRUE(dae.out.empty());
  const CliResult wrench = RunIn(dir, "ams '" + LayoutPath("spheres.json") +
                                          "' --space wrench --export '" + dir.File("w.glb") + "'");
  EXPECT_EQ(wrench.exit_code, 3);
  EXPECT_THAT(wrench.err, HasSubstr("--space wrench (6-D)"));
  EXPECT_FALSE(std::filesystem::exists(dir.File("a.dae")));
  EXPECT_FALSE(std::filesystem::exists(dir.File("w.glb")));
}

}  // namespace
}  // namespace thrustspace::testing
