#include "geom/scene.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "geom/effectiveness.h"
#include "geom/formats.h"
#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "tests/test_support.h"

namespace thrustspace::geom {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const double kHalf = std::sqrt(0.5);  // sin 45°, cos 45°

std::string Base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    unsigned value = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) value |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) value |= static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(value >> 18) & 63];
    out += kAlphabet[(value >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(value >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[value & 63] : '=';
  }
  return out;
}

// A glTF 2.0 document with the given nodes (node 0 is the scene root) and, when `box_node` is a
// node index, a unit cube mesh (12 triangles, corners at +-0.5) attached to that node.
std::string Gltf(json nodes, int box_node = -1) {
  json gltf = {{"asset", {{"version", "2.0"}}},
               {"scene", 0},
               {"scenes", json::array({{{"nodes", json::array({0})}}})},
               {"nodes", nodes}};
  if (box_node >= 0) {
    std::string bytes;
    for (int k = 0; k < 8; ++k) {
      const float corner[3] = {k & 1 ? 0.5f : -0.5f, k & 2 ? 0.5f : -0.5f, k & 4 ? 0.5f : -0.5f};
      bytes.append(reinterpret_cast<const char*>(corner), sizeof corner);
    }
    const int faces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                              {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
    for (const auto& face : faces) {
      for (int v : face) {
        const uint16_t index = static_cast<uint16_t>(v);
        bytes.append(reinterpret_cast<const char*>(&index), sizeof index);
      }
    }
    gltf["nodes"][box_node]["mesh"] = 0;
    gltf["meshes"] = json::array(
        {{{"primitives", json::array({{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}})}}});
    gltf["buffers"] =
        json::array({{{"byteLength", bytes.size()},
                      {"uri", "data:application/octet-stream;base64," + Base64(bytes)}}});
    gltf["bufferViews"] = json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 96}},
                                       {{"buffer", 0}, {"byteOffset", 96}, {"byteLength", 72}}});
    gltf["accessors"] = json::array(
        {{{"bufferView", 0},
          {"componentType", 5126},
          {"count", 8},
          {"type", "VEC3"},
          {"min", {-0.5, -0.5, -0.5}},
          {"max", {0.5, 0.5, 0.5}}},
         {{"bufferView", 1}, {"componentType", 5123}, {"count", 36}, {"type", "SCALAR"}}});
  }
  return gltf.dump(1);
}

json Node(const std::string& name, std::vector<double> translation = {0, 0, 0},
          std::vector<double> rotation = {0, 0, 0, 1}, json extras = json::object()) {
  json node = {{"name", name}, {"translation", translation}, {"rotation", rotation}};
  if (!extras.empty()) node["extras"] = extras;
  return node;
}

// A parent "bus" rotated +90° about z with its thruster children.
json Bus(std::vector<json> thrusters) {
  json nodes = json::array({{{"name", "bus"}, {"rotation", {0, 0, kHalf, kHalf}}}});
  json children = json::array();
  for (json& t : thrusters) {
    children.push_back(nodes.size());
    nodes.push_back(t);
  }
  nodes[0]["children"] = children;
  return nodes;
}

// `nodes` under a new identity root node.
json Wrapped(json nodes) {
  for (json& node : nodes) {
    if (node.contains("children")) {
      for (json& child : node["children"]) child = child.get<int>() + 1;
    }
  }
  json out = json::array({{{"name", "root"}, {"children", {1}}}});
  for (json& node : nodes) out.push_back(node);
  return out;
}

SceneOptions NoSnap() {
  SceneOptions options;
  options.snap_grid_m = 0.0;
  return options;
}

TEST(Scene, RotatedParentNodeGivesHandComputedWorldValues) {
  const thrustspace::testing::TempDir dir;
  // Child: at (0.3, 0, 0.3), rotated +90° about x, so its +z points along -y; the parent's +90°
  // about z then takes position to (0, 0.3, 0.3) and -y to +x.
  const std::string path =
      dir.Write("bus.gltf", Gltf(Bus({Node("thruster_1", {0.3, 0, 0.3}, {kHalf, 0, 0, kHalf},
                                           {{"max_thrust_N", 0.5}})})));
  const Layout layout = layout_from_scene(path, {});
  ASSERT_EQ(layout.size(), 1);
  const Thruster& t = layout.thrusters[0];
  EXPECT_EQ(t.id, "1");
  EXPECT_EQ(*t.r_TB_B_m, Eigen::Vector3d(0, 0.3, 0.3));
  EXPECT_EQ(*t.u_T_B, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(t.max_thrust_N, 0.5);
  EXPECT_TRUE(layout.warnings.empty());
}

TEST(Scene, WithoutSnappingSinglePrecisionNoiseShows) {
  const thrustspace::testing::TempDir dir;
  const std::string path =
      dir.Write("bus.gltf", Gltf(Bus({Node("thruster_1", {0.3, 0, 0.3}, {kHalf, 0, 0, kHalf},
                                           {{"max_thrust_N", 0.5}})})));
  const Thruster t = layout_from_scene(path, NoSnap()).thrusters[0];
  // The noise that would make exact geometry see a non-degenerate layout: about 1e-8, not 0.
  EXPECT_NE((*t.r_TB_B_m)[0], 0.0);
  EXPECT_LT(std::abs((*t.r_TB_B_m)[0]), 1e-6);
  EXPECT_NE(*t.u_T_B, Eigen::Vector3d(1, 0, 0));
  EXPECT_NEAR((*t.u_T_B - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-6);
}

TEST(Scene, SnapRestoresCanonicalDiagonalDirections) {
  const thrustspace::testing::TempDir dir;
  // +z rotated by 45° about x points along (0, -1, 1)/sqrt 2.
  const double s = std::sin(M_PI / 8), c = std::cos(M_PI / 8);
  const std::string path = dir.Write(
      "d.gltf", Gltf(json::array(
                    {Node("thruster_1", {0.1, 0.2, 0.3}, {s, 0, 0, c}, {{"max_thrust_N", 1}})})));
  const Thruster t = layout_from_scene(path, {}).thrusters[0];
  EXPECT_EQ(*t.u_T_B, unit_direction({0, -1, 1}));
  EXPECT_EQ(*t.r_TB_B_m, Eigen::Vector3d(0.1, 0.2, 0.3));
}

TEST(Scene, SnapThatMovesMoreThanFloatNoiseWarns) {
  const thrustspace::testing::TempDir dir;
  const std::string path =
      dir.Write("w.gltf", Gltf(json::array({Node("thruster_1", {0.1234564, 0, 0.05}, {0, 0, 0, 1},
                                                 {{"max_thrust_N", 1}})})));
  const Layout layout = layout_from_scene(path, {});
  EXPECT_EQ((*layout.thrusters[0].r_TB_B_m)[0], 0.123456);
  ASSERT_EQ(layout.warnings.size(), 1u);
  EXPECT_THAT(layout.warnings[0], HasSubstr("node \"thruster_1\" position x"));
  EXPECT_THAT(layout.warnings[0], HasSubstr("snapped to 0.123456"));
  // A coarser grid is a choice the user states; snapping off keeps the float value.
  SceneOptions fine;
  fine.snap_grid_m = 1e-9;
  EXPECT_TRUE(layout_from_scene(path, fine).warnings.empty());
  EXPECT_NEAR((*layout_from_scene(path, NoSnap()).thrusters[0].r_TB_B_m)[0], 0.1234564, 1e-8);
}

TEST(Scene, MetadataFromExtrasAndDefaults) {
  const thrustspace::testing::TempDir dir;
  const std::string path =
      dir.Write("m.gltf", Gltf(json::array({{{"name", "root"}, {"children", {1, 2}}},
                                            Node("thruster_a", {1, 0, 0}, {0, 0, 0, 1},
                                                 {{"id", "A1"},
                                                  {"max_thrust_N", 2},
                                                  {"min_thrust_N", -2},
                                                  {"isp_s", 220.5},
                                                  {"failure_rate_per_s", 1e-5}}),
                                            Node("thruster_b", {-1, 0, 0})})));
  ThrusterDefaults defaults;
  defaults.max_thrust_N = 0.7;
  defaults.isp_s = 72;
  const Layout layout = layout_from_scene(path, {}, defaults);
  ASSERT_EQ(layout.size(), 2);
  const Thruster& a = layout.thrusters[0];
  EXPECT_EQ(a.id, "A1");
  EXPECT_EQ(a.max_thrust_N, 2.0);
  EXPECT_EQ(a.min_thrust_N, -2.0);
  EXPECT_EQ(*a.isp_s, 220.5);
  EXPECT_EQ(*a.failure_rate_per_s, 1e-5);
  const Thruster& b = layout.thrusters[1];
  EXPECT_EQ(b.id, "b");  // from the node name after the prefix
  EXPECT_EQ(b.max_thrust_N, 0.7);
  EXPECT_EQ(*b.isp_s, 72.0);
  EXPECT_FALSE(b.failure_rate_per_s.has_value());
}

TEST(Scene, PrefixAxisAndScaleFlags) {
  const thrustspace::testing::TempDir dir;
  // A millimetre scene whose nozzles push along local -x, named rcs*.
  const std::string path = dir.Write(
      "mm.gltf", Gltf(json::array({{{"name", "root"}, {"children", {1, 2}}},
                                   Node("rcs1", {300, 0, 0}, {0, 0, 0, 1}, {{"max_thrust_N", 1}}),
                                   Node("thruster_not_this", {0, 0, 0})})));
  SceneOptions options;
  options.thruster_prefix = "rcs";
  options.thrust_axis = "-x";
  options.mesh_scale = 0.001;
  const Layout layout = layout_from_scene(path, options);
  ASSERT_EQ(layout.size(), 1);
  EXPECT_EQ(layout.thrusters[0].id, "1");
  EXPECT_EQ(*layout.thrusters[0].r_TB_B_m, Eigen::Vector3d(0.3, 0, 0));
  EXPECT_EQ(*layout.thrusters[0].u_T_B, Eigen::Vector3d(-1, 0, 0));
}

TEST(Scene, BodyMeshExcludesThrusterSubtreesAndIsInWorldCoordinates) {
  const thrustspace::testing::TempDir dir;
  json nodes = json::array({{{"name", "root"}, {"children", {1, 2}}},
                            Node("body", {0, 0, 2}),
                            Node("thruster_1", {1, 0, 0}, {0, 0, 0, 1}, {{"max_thrust_N", 1}})});
  nodes[2]["children"] = {3};
  nodes.push_back(Node("nozzle", {0, 0, 0.1}));
  std::string text = Gltf(nodes, 1);
  const std::string path = dir.Write("body.gltf", text);
  const Layout layout = layout_from_scene(path, {});
  ASSERT_EQ(layout.size(), 1);
  EXPECT_EQ(layout.body.triangles.rows(), 12);
  EXPECT_NEAR(layout.body.vertices_m.col(2).minCoeff(), 1.5, 1e-7);
  EXPECT_NEAR(layout.body.vertices_m.col(2).maxCoeff(), 2.5, 1e-7);

  // The same mesh on the nozzle under the thruster is not body.
  json nozzle_mesh = nodes;
  const std::string path2 = dir.Write("nozzle.gltf", Gltf(nozzle_mesh, 3));
  EXPECT_TRUE(layout_from_scene(path2, {}).body.empty());
  // spacecraft.mesh reads every mesh of a file.
  EXPECT_EQ(body_mesh_from_file(path2, 1.0).triangles.rows(), 12);
}

// Every per-thruster value of the extras schema (layouts/README.md): failure modes (names and
// objects, and as one comma-separated string, the form Blender's custom properties give),
// degraded fraction, minimum on-time, uncertainty and failure groups, read exactly as a layout
// file's thrusters[] would give them.
TEST(Scene, ExtrasCarryFailureModesGroupsOnTimeAndUncertainty) {
  const thrustspace::testing::TempDir dir;
  const json pod = {{"id", "podA"}, {"kind", "pod"}, {"failure_rate_per_s", 2e-7}};
  const std::string path = dir.Write(
      "x.gltf",
      Gltf(json::array(
          {{{"name", "root"}, {"children", {1, 2, 3}}},
           Node("thruster_1", {1, 0, 0}, {0, 0, 0, 1},
                {{"max_thrust_N", 1},
                 {"min_on_time_s", 0.02},
                 {"failure_modes",
                  json::array({"off", {{"mode", "on"}, {"failure_rate_per_s", 3e-6}}, "degraded"})},
                 {"degraded_fraction", 0.5},
                 {"uncertainty", {{"direction_error_deg", 0.5}, {"position_error_m", 0.001}}},
                 {"failure_groups", json::array({pod, "valve1"})}}),
           Node("thruster_2", {-1, 0, 0}, {0, 0, 0, 1},
                {{"max_thrust_N", 1},
                 {"failure_modes", "off, on"},
                 {"failure_groups", json::array({"podA"})}}),
           Node("thruster_3", {0, 1, 0}, {0, 0, 0, 1},
                {{"max_thrust_N", 1},
                 {"failure_groups",
                  json::array({{{"id", "valve1"}, {"kind", "valve"}, {"isolates", true}}})}})})));
  const Layout layout = layout_from_scene(path, {});
  ASSERT_EQ(layout.size(), 3);
  const Thruster& a = layout.thrusters[0];
  EXPECT_EQ(*a.min_on_time_s, 0.02);
  ASSERT_EQ(a.failure_modes.size(), 3u);
  EXPECT_EQ(a.failure_modes[1].mode, FailureMode::kOn);
  EXPECT_EQ(*a.failure_modes[1].failure_rate_per_s, 3e-6);
  EXPECT_EQ(a.failure_modes[2].mode, FailureMode::kDegraded);
  EXPECT_EQ(*a.degraded_fraction, 0.5);
  EXPECT_EQ(a.errors.direction_error_deg, 0.5);
  EXPECT_EQ(a.errors.position_error_m, 0.001);
  EXPECT_EQ(a.errors.thrust_error_fraction, 0.0);
  const Thruster& b = layout.thrusters[1];
  ASSERT_EQ(b.failure_modes.size(), 2u);
  EXPECT_EQ(b.failure_modes[1].mode, FailureMode::kOn);
  EXPECT_FALSE(b.min_on_time_s.has_value());
  EXPECT_FALSE(b.errors.any());
  ASSERT_EQ(layout.failure_groups.size(), 2u);
  const auto& g0 = layout.failure_groups[0];
  EXPECT_EQ(g0.id, "podA");
  EXPECT_EQ(g0.kind, "pod");
  EXPECT_EQ(g0.thrusters, (std::vector<int>{0, 1}));
  EXPECT_EQ(*g0.failure_rate_per_s, 2e-7);
  EXPECT_FALSE(g0.isolates);
  const auto& g1 = layout.failure_groups[1];
  EXPECT_EQ(g1.id, "valve1");
  EXPECT_EQ(g1.kind, "valve");  // defined by the third node, named by the first
  EXPECT_EQ(g1.thrusters, (std::vector<int>{0, 2}));
  EXPECT_TRUE(g1.isolates);

  // The same thrusters written as a layout file give the same layout.
  const std::string file = dir.Write("x.json", R"({"format": "thrustspace-layout/1",
    "thrusters": [
      {"id": "1", "position_m": [1, 0, 0], "direction": [0, 0, 1], "max_thrust_N": 1,
       "min_on_time_s": 0.02,
       "failure_modes": ["off", {"mode": "on", "failure_rate_per_s": 3e-6}, "degraded"],
       "degraded_fraction": 0.5,
       "uncertainty": {"direction_error_deg": 0.5, "position_error_m": 0.001}},
      {"id": "2", "position_m": [-1, 0, 0], "direction": [0, 0, 1], "max_thrust_N": 1,
       "failure_modes": ["off", "on"]},
      {"id": "3", "position_m": [0, 1, 0], "direction": [0, 0, 1], "max_thrust_N": 1}],
    "failure_groups": [
      {"id": "podA", "kind": "pod", "thrusters": ["1", "2"], "failure_rate_per_s": 2e-7},
      {"id": "valve1", "kind": "valve", "thrusters": ["1", "3"], "isolates": true}]})");
  const Layout same = layout_from_json_file(file);
  EXPECT_EQ(export_layout(same, LayoutFormat::kThrustspace, nullptr),
            export_layout(
                [&] {
                  Layout l = layout;
                  l.name = same.name;
                  return l;
                }(),
                LayoutFormat::kThrustspace, nullptr));
}

// A sidecar gives the kind of a group the scene only names, and its uncertainty sits under a
// node's own; a sidecar entry may not list members for a group the scene's nodes name.
TEST(Scene, SidecarCompletesSceneGroupsAndUncertainty) {
  const thrustspace::testing::TempDir dir;
  dir.Write(
      "g.gltf",
      Gltf(Wrapped(json::array(
          {{{"name", "bus"}, {"children", {1, 2}}},
           Node("thruster_1", {0.3, 0, 0.3}, {0, 0, 0, 1},
                {{"failure_groups", "m1"}, {"uncertainty", {{"direction_error_deg", 1}}}}),
           Node("thruster_2", {-0.3, 0, 0.3}, {0, 0, 0, 1}, {{"failure_groups", "m1, m2"}})}))));
  const auto sidecar = [&](const std::string& groups) {
    return dir.Write("g.json", R"({
    "format": "thrustspace-layout/1", "import": {"mesh": "g.gltf"},
    "defaults": {"max_thrust_N": 1},
    "uncertainty": {"direction_error_deg": 0.25, "thrust_error_fraction": 0.02},
    "failure_groups": )" + groups + "}");
  };
  const Layout layout = layout_from_json_file(
      sidecar(R"([{"id": "m2", "kind": "manifold", "failure_rate_per_s": 1e-7},
                  {"id": "extra", "kind": "driver", "thrusters": ["1"]},
                  {"id": "m1", "kind": "pod"}])"));
  ASSERT_EQ(layout.failure_groups.size(), 3u);
  EXPECT_EQ(layout.failure_groups[0].id, "m2");
  EXPECT_EQ(layout.failure_groups[0].thrusters, (std::vector<int>{1}));
  EXPECT_EQ(*layout.failure_groups[0].failure_rate_per_s, 1e-7);
  EXPECT_EQ(layout.failure_groups[1].id, "extra");
  EXPECT_EQ(layout.failure_groups[2].id, "m1");
  EXPECT_EQ(layout.failure_groups[2].kind, "pod");
  EXPECT_EQ(layout.failure_groups[2].thrusters, (std::vector<int>{0, 1}));
  EXPECT_EQ(layout.thrusters[0].errors.direction_error_deg, 1.0);  // its own
  EXPECT_EQ(layout.thrusters[0].errors.thrust_error_fraction, 0.02);
  EXPECT_EQ(layout.thrusters[1].errors.direction_error_deg, 0.25);  // the layout's

  // m1 has no kind anywhere: an error naming the node that names it.
  const auto names_m1 = ThrowsMessage<InputError>(
      ::testing::AllOf(HasSubstr("node \"thruster_1\" extras.failure_groups[0]"),
                       HasSubstr("the kind of group \"m1\"")));
  EXPECT_THAT([&] { layout_from_json_file(sidecar(R"([{"id": "m2", "kind": "manifold"}])")); },
              names_m1);
  ThrusterDefaults defaults;
  defaults.max_thrust_N = 1.0;
  EXPECT_THAT([&] { layout_from_scene(dir.File("g.gltf"), {}, defaults); }, names_m1);
  EXPECT_THAT(
      [&] {
        layout_from_json_file(sidecar(R"([{"id": "m1", "kind": "pod", "thrusters": ["1"]}])"));
      },
      ThrowsMessage<InputError>(::testing::AllOf(HasSubstr("failure_groups[0].thrusters"),
                                                 HasSubstr("no thrusters list for a group"))));
}

TEST(SceneBadInput, ExtrasFailureValuesAreCheckedLikeALayoutFile) {
  const thrustspace::testing::TempDir dir;
  const auto fails = [&](json extras, const std::string& message) {
    extras["max_thrust_N"] = 1;
    const std::string path = dir.Write(
        "b.gltf", Gltf(json::array({Node("thruster_1", {0, 0, 0}, {0, 0, 0, 1}, extras)})));
    EXPECT_THAT([&] { layout_from_scene(path, {}); }, ThrowsMessage<InputError>(HasSubstr(message)))
        << extras.dump();
  };
  fails({{"failure_modes", "off, stuck"}},
        "node \"thruster_1\" extras.failure_modes[1]: expected one of \"off\", \"on\"");
  fails({{"failure_modes", json::array({"degraded"})}},
        "extras.degraded_fraction: expected the degraded thrust");
  fails({{"min_on_time_s", -0.01}}, "extras.min_on_time_s: expected a minimum on-time in [0, 10]");
  fails({{"uncertainty", {{"direction_error_deg", 95}}}},
        "extras.uncertainty.direction_error_deg: expected a cone half-angle");
  fails({{"uncertainty", {{"center_of_mass_box_m", {1, 1, 1}}}}},
        "extras.uncertainty.center_of_mass_box_m");
  fails({{"failure_groups", json::array({{{"kind", "pod"}}})}},
        "extras.failure_groups[0].id: expected a group id");
  fails({{"failure_groups", "a, a"}}, "extras.failure_groups[1]: expected each group once");
  fails({{"failure_groups", "has space"}}, "extras.failure_groups[0]: expected an id");
}

TEST(Scene, SidecarJsonImportsTheSceneWithItsDefaultsAndMission) {
  const thrustspace::testing::TempDir dir;
  dir.Write("bus.gltf",
            Gltf(Bus({Node("thruster_1", {0.3, 0, 0.3}), Node("thruster_2", {-0.3, 0, 0.3})})));
  const std::string sidecar = dir.Write("bus.json", R"({
    "format": "thrustspace-layout/1", "name": "sidecar",
    "import": {"mesh": "bus.gltf", "thrust_axis": "-z"},
    "defaults": {"max_thrust_N": 0.9, "isp_s": 70},
    "mission": {"duration_s": 100}})");
  const Layout layout = layout_from_json_file(sidecar);
  EXPECT_EQ(layout.name, "sidecar");
  ASSERT_EQ(layout.size(), 2);
  EXPECT_EQ(layout.thrusters[1].max_thrust_N, 0.9);
  EXPECT_EQ(*layout.thrusters[1].isp_s, 70.0);
  EXPECT_EQ(*layout.thrusters[1].u_T_B, Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(*layout.thrusters[1].r_TB_B_m, Eigen::Vector3d(0, -0.3, 0.3));
  EXPECT_EQ(*layout.mission.duration_s, 100.0);
  // A command-line flag overrides the import's value.
  SceneOptions flags;
  flags.thrust_axis = "+z";
  EXPECT_EQ(*layout_from_json_file(sidecar, flags).thrusters[1].u_T_B, Eigen::Vector3d(0, 0, 1));
}

TEST(Scene, ExampleBusSceneAndEquivalentJsonGiveIdenticalMatrices) {
  const Layout scene = load_layout(thrustspace::testing::LayoutPath("example-bus.gltf"));
  const Layout sidecar = load_layout(thrustspace::testing::LayoutPath("example-bus.json"));
  const Layout json_form =
      load_layout(thrustspace::testing::LayoutPath("example-bus-geometric.json"));
  ASSERT_EQ(scene.size(), 8);
  for (Space space : {Space::kTorque, Space::kForce, Space::kWrench}) {
    SCOPED_TRACE(space_name(space));
    const Eigen::MatrixXd expected = effectiveness_matrix(json_form, space);
    EXPECT_EQ(effectiveness_matrix(scene, space), expected);
    EXPECT_EQ(effectiveness_matrix(sidecar, space), expected);
  }
  EXPECT_EQ(scene.ids(), json_form.ids());
  EXPECT_EQ(sidecar.body.triangles.rows(), 12);
  EXPECT_EQ(*sidecar.thrusters[0].isp_s, *json_form.thrusters[0].isp_s);
}

// Binary glTF, FBX and COLLADA go through the same node walk: convert a glTF with assimp's exporter
// and read it back. assimp 5.2's binary FBX exporter fails its own assertion (SceneCombiner) and
// writes a file its importer rejects, so the FBX case uses its ASCII FBX exporter ("fbxa"); that
// exporter also drops the root node's own transform, so the rotated "bus" sits under an identity
// root here.
class SceneFormats : public ::testing::TestWithParam<const char*> {};

TEST_P(SceneFormats, OtherFormatsThroughTheSameCode) {
  const std::string format = GetParam();
  const thrustspace::testing::TempDir dir;
  const std::string gltf = dir.Write(
      "bus.gltf", Gltf(Wrapped(Bus({Node("thruster_1", {0.3, 0, 0.3}, {kHalf, 0, 0, kHalf}),
                                    Node("thruster_2", {-0.2, 0.1, 0.3})}))));
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(gltf, 0);
  ASSERT_NE(scene, nullptr);
  Assimp::Exporter exporter;
  const std::string extension = format == "collada" ? "dae" : format == "glb2" ? "glb" : "fbx";
  const std::string out = dir.File("bus." + extension);
  ASSERT_EQ(exporter.Export(scene, format, out), AI_SUCCESS) << exporter.GetErrorString();

  ThrusterDefaults defaults;
  defaults.max_thrust_N = 1;
  const Layout layout = layout_from_scene(out, {}, defaults);
  ASSERT_EQ(layout.size(), 2);
  EXPECT_EQ(layout.ids(), (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(*layout.thrusters[0].r_TB_B_m, Eigen::Vector3d(0, 0.3, 0.3));
  EXPECT_EQ(*layout.thrusters[0].u_T_B, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(*layout.thrusters[1].r_TB_B_m, Eigen::Vector3d(-0.1, -0.2, 0.3));
  EXPECT_EQ(*layout.thrusters[1].u_T_B, Eigen::Vector3d(0, 0, 1));
}

INSTANTIATE_TEST_SUITE_P(Exported, SceneFormats, ::testing::Values("collada", "fbxa", "glb2"));

// --- bad scenes: each names the file and the node -------------------------------------------

TEST(SceneBadInput, NoThrusterNodes) {
  const thrustspace::testing::TempDir dir;
  const std::string path = dir.Write("none.gltf", Gltf(json::array({Node("bus")})));
  EXPECT_THAT([&] { layout_from_scene(path, {}); },
              ThrowsMessage<InputError>(::testing::AllOf(HasSubstr("none.gltf"),
                                                         HasSubstr("starts with \"thruster\""),
                                                         HasSubstr("none among 1 nodes"))));
}

TEST(SceneBadInput, CorruptBinaryGltf) {
  const thrustspace::testing::TempDir dir;
  const std::string path = dir.Write("bad.glb", std::string("glTF\x02\0\0\0garbage", 15));
  EXPECT_THAT([&] { layout_from_scene(path, {}); },
              ThrowsMessage<InputError>(::testing::AllOf(
                  HasSubstr("bad.glb"), HasSubstr("expected a binary glTF of at least 20 bytes"))));
}

TEST(SceneBadInput, MissingFile) {
  EXPECT_THAT([] { layout_from_scene("/nonexistent/bus.glb", {}); },
              ThrowsMessage<InputError>(HasSubstr("no such file")));
}

TEST(SceneBadInput, UnknownExtrasKeyInGltf) {
  const thrustspace::testing::TempDir dir;
  const std::string path = dir.Write(
      "k.gltf",
      Gltf(json::array({Node("thruster_1", {0, 0, 0}, {0, 0, 0, 1}, {{"max_thrust", 1}})})));
  EXPECT_THAT([&] { layout_from_scene(path, {}); },
              ThrowsMessage<InputError>(HasSubstr("node \"thruster_1\" extras.max_thrust")));
}

TEST(SceneBadInput, WrongExtrasTypeAndValue) {
  const thrustspace::testing::TempDir dir;
  const std::string text_path = dir.Write(
      "t.gltf",
      Gltf(json::array({Node("thruster_1", {0, 0, 0}, {0, 0, 0, 1}, {{"max_thrust_N", "much"}})})));
  EXPECT_THAT([&] { layout_from_scene(text_path, {}); },
              ThrowsMessage<InputError>(HasSubstr("extras.max_thrust_N: expected a number")));
  const std::string negative_path = dir.Write(
      "n.gltf",
      Gltf(json::array({Node("thruster_1", {0, 0, 0}, {0, 0, 0, 1}, {{"max_thrust_N", -1}})})));
  EXPECT_THAT(
      [&] { layout_from_scene(negative_path, {}); },
      ThrowsMessage<InputError>(HasSubstr("extras.max_thrust_N: expected a thrust in (0, 1e6]")));
}

TEST(SceneBadInput, MissingMaxThrust) {
  const thrustspace::testing::TempDir dir;
  const std::string path = dir.Write("m.gltf", Gltf(json::array({Node("thruster_1")})));
  EXPECT_THAT([&] { layout_from_scene(path, {}); },
              ThrowsMessage<InputError>(HasSubstr("node \"thruster_1\" extras.max_thrust_N")));
}

TEST(SceneBadInput, DuplicateIdsNameBothNodes) {
  const thrustspace::testing::TempDir dir;
  const std::string path = dir.Write(
      "d.gltf",
      Gltf(json::array(
          {{{"name", "root"}, {"children", {1, 2}}},
           Node("thruster_1", {1, 0, 0}, {0, 0, 0, 1}, {{"max_thrust_N", 1}}),
           Node("thruster_2", {0, 1, 0}, {0, 0, 0, 1}, {{"max_thrust_N", 1}, {"id", "1"}})})));
  EXPECT_THAT([&] { layout_from_scene(path, {}); },
              ThrowsMessage<InputError>(::testing::AllOf(HasSubstr("node \"thruster_2\""),
                                                         HasSubstr("node \"thruster_1\" has it"))));
}

TEST(SceneBadInput, NonInvertibleTransform) {
  const thrustspace::testing::TempDir dir;
  json node = Node("thruster_1", {1, 0, 0}, {0, 0, 0, 1}, {{"max_thrust_N", 1}});
  node["scale"] = {1, 1, 0};
  const std::string path = dir.Write("s.gltf", Gltf(json::array({node})));
  EXPECT_THAT([&] { layout_from_scene(path, {}); },
              ThrowsMessage<InputError>(
                  ::testing::AllOf(HasSubstr("node \"thruster_1\""), HasSubstr("invertible"))));
}

TEST(SceneBadInput, BadOptions) {
  const thrustspace::testing::TempDir dir;
  const std::string path = dir.Write(
      "o.gltf",
      Gltf(json::array({Node("thruster_1", {0, 0, 0}, {0, 0, 0, 1}, {{"max_thrust_N", 1}})})));
  SceneOptions axis;
  axis.thrust_axis = "z";
  EXPECT_THAT([&] { layout_from_scene(path, axis); },
              ThrowsMessage<InputError>(HasSubstr("thrust_axis: expected one of +x -x")));
  SceneOptions scale;
  scale.mesh_scale = 0;
  EXPECT_THAT([&] { layout_from_scene(path, scale); },
              ThrowsMessage<InputError>(HasSubstr("mesh_scale")));
  SceneOptions grid;
  grid.snap_grid_m = -1;
  EXPECT_THAT([&] { layout_from_scene(path, grid); },
              ThrowsMessage<InputError>(HasSubstr("snap_grid_m")));
}

}  // namespace
}  // namespace thrustspace::geom
