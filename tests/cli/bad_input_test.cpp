// The bad-input catalogue: malformed files and flags, each through the CLI. Every case exits 3
// (or 2 for a usage error) with a message naming the file (or flag), the field and what was
// expected, prints nothing on stdout, and leaves no output file behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/cli/cli_run.h"
#include "tests/test_support.h"

namespace thrustspace::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct Case {
  std::string name;
  std::string file_name;  // written into the test folder with `content`; empty: none
  std::string content;
  std::string arguments;             // after the command; FILE and OUT are replaced
  std::vector<std::string> message;  // substrings of stderr (besides the file name)
  int exit_code = 3;
  std::string command = "audit";
};

std::string Layout(const std::string& thrusters, const std::string& extra = "") {
  return R"({"format": "thrustspace-layout/1", "defaults": {"max_thrust_N": 1}, )" + extra +
         R"("thrusters": )" + thrusters + "}";
}

const std::string kSix = R"([{"torque_arm_m": [1, 0, 0]}, {"torque_arm_m": [-1, 0, 0]},
  {"torque_arm_m": [0, 1, 0]}, {"torque_arm_m": [0, -1, 0]}, {"torque_arm_m": [0, 0, 1]},
  {"torque_arm_m": [0, 0, -1]}])";

std::string Many(int n) {
  std::string list = "[";
  for (int i = 0; i < n; ++i) list += std::string(i ? "," : "") + R"({"torque_arm_m":[1,0,0]})";
  return list + "]";
}

// A glTF 2.0 text scene: a body node and the given extra nodes (JSON objects) as children.
std::string Gltf(const std::string& nodes) {
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"name": "bus", "children": [1]}, )" +
         nodes + "]}";
}

// A glTF whose nodes form a chain `depth` deep, a thruster at the end.
std::string DeepGltf(int depth) {
  std::string nodes;
  for (int i = 0; i < depth; ++i) {
    nodes += std::string(i ? "," : "") + "{\"name\": \"" +
             (i + 1 == depth ? "thruster_1" : "n" + std::to_string(i)) + "\"" +
             (i + 1 < depth ? ", \"children\": [" + std::to_string(i + 1) + "]" : "") + "}";
  }
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [)" +
         nodes + "]}";
}

// A COLLADA scene with <node> elements nested `depth` deep.
std::string DeepCollada(int depth) {
  std::string open, close;
  for (int i = 0; i < depth; ++i) {
    open += "<node id=\"n" + std::to_string(i) + "\" name=\"" +
            (i + 1 == depth ? "thruster_1" : "n") + "\">";
    close += "</node>";
  }
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset><unit meter="1"/><up_axis>Z_UP</up_axis></asset>
<library_visual_scenes><visual_scene id="s">)" +
         open + close + R"(</visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#s"/></scene></COLLADA>)";
}

// A glTF with one triangle of the body (first vertex `first`, base64 of 9 floats) and a thruster.
std::string GltfTriangle(const std::string& positions) {
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
    "nodes": [{"name": "body", "mesh": 0}, {"name": "thruster_1", "extras": {"max_thrust_N": 1}}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" +
         positions + R"("}]})";
}

std::vector<Case> Catalogue() {
  std::string corrupt_glb = std::string("glTF") + std::string("\x02\x00\x00\x00", 4) +
                            std::string("\x40\x00\x00\x00", 4) + std::string(52, '\x7f');
  return {
      {"truncated JSON",
       "l.json",
       R"({"format": "thrustspace-layout/1", "thrusters": [)",
       "FILE --jsonl OUT",
       {"expected well-formed JSON"}},
      {"empty file", "l.json", "", "FILE --jsonl OUT", {"expected well-formed JSON"}},
      {"negative misalignment",
       "l.json",
       Layout(kSix, R"("uncertainty": {"direction_error_deg": -1}, )"),
       "FILE --samples 10",
       {"uncertainty.direction_error_deg: expected a cone half-angle in [0, 90)"},
       3,
       "robust"},
      {"misalignment cone of 90 deg",
       "l.json",
       Layout(kSix, R"("uncertainty": {"direction_error_deg": 90}, )"),
       "FILE --samples 10",
       {"uncertainty.direction_error_deg: expected a cone half-angle in [0, 90)", "found 90"},
       3,
       "robust"},
      {"per-thruster cone too wide",
       "l.json",
       Layout(R"([{"torque_arm_m": [1, 0, 0], "uncertainty": {"direction_error_deg": 95}}])"),
       "FILE --samples 10",
       {"thrusters[0].uncertainty.direction_error_deg: expected a cone half-angle"},
       3,
       "robust"},
      {"centre-of-mass path without times",
       "l.json",
       Layout(kSix, R"("uncertainty": {"center_of_mass_path_m": [{"position_m": [0, 0, 0]}]}, )"),
       "FILE --samples 10",
       {"uncertainty.center_of_mass_path_m[0].t_s: expected the point's mission time [s], found "
        "nothing"},
       3,
       "robust"},
      {"centre-of-mass path as bare points",
       "l.json",
       Layout(kSix, R"("uncertainty": {"center_of_mass_path_m": [[0, 0, 0], [0, 0, 1]]}, )"),
       "FILE --samples 10",
       {"uncertainty.center_of_mass_path_m[0]: expected an object {\"t_s\""},
       3,
       "robust"},
      {"centre-of-mass path going back in time",
       "l.json",
       Layout(kSix,
              R"("uncertainty": {"center_of_mass_path_m": [{"t_s": 5, "position_m": [0, 0, 0]},
         {"t_s": 1, "position_m": [0, 0, 0.1]}]}, )"),
       "FILE --samples 10",
       {"uncertainty.center_of_mass_path_m[1].t_s: expected a time after the previous point's"},
       3,
       "robust"},
      {"negative centre-of-mass box",
       "l.json",
       Layout(kSix, R"("uncertainty": {"center_of_mass_box_m": [0.1, -0.1, 0]}, )"),
       "FILE --samples 10",
       {"uncertainty.center_of_mass_box_m: expected half-widths >= 0"},
       3,
       "robust"},
      {"centre of mass moving without force directions",
       "l.json",
       Layout(kSix, R"("uncertainty": {"center_of_mass_box_m": [0.1, 0.1, 0]}, )"),
       "FILE --samples 10",
       {"uncertainty.center_of_mass_box_m: expected a moving centre of mass only when every "
        "thruster has a force direction"},
       3,
       "robust"},
      {"position error on a matrix-form thruster",
       "l.json",
       Layout(kSix, R"("uncertainty": {"position_error_m": 0.01}, )"),
       "FILE --samples 10",
       {"uncertainty.position_error_m: expected a position error only for geometric thrusters"},
       3,
       "robust"},
      {"unknown uncertainty key",
       "l.json",
       Layout(kSix, R"("uncertainty": {"misalignment_deg": 1}, )"),
       "FILE --samples 10",
       {"uncertainty.misalignment_deg: expected one of the keys direction_error_deg"},
       3,
       "robust"},
      {"thrust error of 100 %",
       "l.json",
       Layout(kSix, R"("uncertainty": {"thrust_error_fraction": 1}, )"),
       "FILE --samples 10",
       {"uncertainty.thrust_error_fraction: expected a fraction in [0, 1)"},
       3,
       "robust"},
      {"robust in the wrench space",
       "l.json",
       Layout(kSix),
       "FILE --space wrench",
       {"--space"},
       2,
       "robust"},
      {"not an object", "l.json", "[1, 2]", "FILE --jsonl OUT", {"expected an object"}},
      {"wrong format",
       "l.json",
       R"({"format": "thrustspace-layout/9", "thrusters": []})",
       "FILE --jsonl OUT",
       {"format: expected \"thrustspace-layout/1\""}},
      {"missing format",
       "l.json",
       R"({"thrusters": []})",
       "FILE --jsonl OUT",
       {"format: expected \"thrustspace-layout/1\", found nothing"}},
      {"thrusters not a list",
       "l.json",
       Layout("{}"),
       "FILE --jsonl OUT",
       {"thrusters: expected an array of thrusters"}},
      {"thruster not an object",
       "l.json",
       Layout("[3]"),
       "FILE --jsonl OUT",
       {"thrusters[0]: expected an object"}},
      {"string thrust",
       "l.json",
       Layout(R"([{"torque_arm_m": [1, 0, 0], "max_thrust_N": "2"}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].max_thrust_N: expected a number"}},
      {"NaN literal",
       "l.json",
       Layout(R"([{"torque_arm_m": [NaN, 0, 0]}])"),
       "FILE --jsonl OUT",
       {"expected well-formed JSON (numbers finite, no NaN or Infinity)"}},
      {"Infinity literal",
       "l.json",
       Layout(R"([{"torque_arm_m": [Infinity, 0, 0]}])"),
       "FILE --jsonl OUT",
       {"expected well-formed JSON"}},
      // Failure events (issue 20): groups, modes, failure modes.
      {"unknown group member",
       "l.json",
       Layout(kSix,
              R"("failure_groups": [{"id": "M1", "kind": "manifold", "thrusters": ["1", "9"]}], )"),
       "FILE --jsonl OUT",
       {"failure_groups[0].thrusters[1]: expected the id of a thruster of this layout, found "
        "\"9\""}},
      {"thruster in two isolating groups",
       "l.json",
       Layout(kSix, R"("failure_groups": [{"id": "M1", "kind": "manifold", "thrusters": ["1", "2"],
         "isolates": true}, {"id": "M2", "kind": "valve", "thrusters": ["2"], "isolates": true}], )"),
       "FILE --jsonl OUT",
       {"failure_groups[1].thrusters: expected thrusters in at most one isolating group",
        "\"2\" in two isolating groups"}},
      {"negative group rate",
       "l.json",
       Layout(kSix, R"("failure_groups": [{"id": "P", "kind": "pod", "thrusters": ["1"],
         "failure_rate_per_s": -1e-6}], )"),
       "FILE --jsonl OUT",
       {"failure_groups[0].failure_rate_per_s"}},
      {"negative mode rate",
       "l.json",
       Layout(R"([{"torque_arm_m": [1, 0, 0], "failure_modes": [{"mode": "on",
         "failure_rate_per_s": -2}]}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].failure_modes[0].failure_rate_per_s"}},
      {"unknown failure mode",
       "l.json",
       Layout(R"([{"torque_arm_m": [1, 0, 0], "failure_modes": ["off", "sideways"]}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].failure_modes[1]: expected one of \"off\", \"on\", \"degraded\""}},
      {"degraded without a fraction",
       "l.json",
       Layout(R"([{"torque_arm_m": [1, 0, 0], "failure_modes": ["degraded"]}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].degraded_fraction: expected the degraded thrust as a fraction"}},
      {"unknown inhibited thruster",
       "l.json",
       Layout(kSix, R"("modes": [{"id": "docking", "inhibited": ["7"]}], )"),
       "FILE --jsonl OUT",
       {"modes[0].inhibited[0]: expected the id of a thruster of this layout, found \"7\""}},
      {"unknown mode",
       "l.json",
       Layout(kSix, R"("modes": [{"id": "docking", "inhibited": ["1"]}], )"),
       "FILE --mode cruise --jsonl OUT",
       {"--mode: expected a mode of", "(docking)", "found \"cruise\""}},
      {"unknown group event",
       "l.json",
       Layout(kSix),
       "FILE --fail group:M1",
       {"--fail: expected a failure group of", "found \"group:M1\""},
       3,
       "ams"},
      {"two modes of one thruster",
       "l.json",
       Layout(kSix),
       "FILE --fail 1:on,1",
       {"--fail: expected one failure mode per thruster", "found \"1:on\" and \"1\""},
       3,
       "compare"},
      {"degraded event on a thruster without a degraded fraction",
       "l.json",
       Layout(kSix),
       "FILE --fail 2:degraded --out OUT",
       {"thrusters[1].degraded_fraction: expected the degraded thrust fraction of thruster",
        "--fail 2:degraded"},
       3,
       "simulate"},
      {"negative fault tolerance",
       "l.json",
       Layout(kSix, R"("mission": {"fault_tolerance": -1}, )"),
       "FILE --jsonl OUT",
       {"mission.fault_tolerance: expected an integer >= 0"}},
      {"overflowing number",
       "l.json",
       Layout(R"([{"torque_arm_m": [1e400, 0, 0]}])"),
       "FILE --jsonl OUT",
       {"expected well-formed JSON", "number overflow parsing '1e400'"}},
      {"1e308 position",
       "l.json",
       Layout(R"([{"position_m": [1e308, 0, 0], "direction": [0, 1, 0]}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].position_m: expected coordinates within 1e6 m"}},
      {"1e308 torque arm",
       "l.json",
       Layout(R"([{"torque_arm_m": [1e308, 1e308, 0]}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].torque_arm_m: expected coordinates within 1e6 m"}},
      {"1e308 centre of mass",
       "l.json",
       Layout(kSix, R"("center_of_mass_m": [0, 0, -1e308], )"),
       "FILE --jsonl OUT",
       {"center_of_mass_m: expected coordinates within 1e6 m"}},
      {"zero direction",
       "l.json",
       Layout(R"([{"position_m": [1, 0, 0], "direction": [0, 0, 0]}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].direction: expected a direction of non-zero length"}},
      {"denormal direction",
       "l.json",
       Layout(R"([{"position_m": [1, 0, 0], "direction": [0, 4.9e-324, 0]}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].direction: expected a direction with a component of normal size"}},
      {"duplicate ids",
       "l.json",
       Layout(
           R"([{"id": "a", "torque_arm_m": [1, 0, 0]}, {"id": "a", "torque_arm_m": [0, 1, 0]}])"),
       "FILE --jsonl OUT",
       {"thrusters[1].id: expected a unique id"}},
      {"duplicate key",
       "l.json",
       Layout(R"([{"torque_arm_m": [1, 0, 0], "torque_arm_m": [0, 1, 0]}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].torque_arm_m: expected each key once"}},
      {"unknown thruster key",
       "l.json",
       Layout(R"([{"torque_arm_m": [1, 0, 0], "max_thrust": 2}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].max_thrust: expected one of the keys"}},
      {"unknown top-level key",
       "l.json",
       Layout(kSix, R"("missions": {}, )"),
       "FILE --jsonl OUT",
       {"missions: expected one of the keys"}},
      {"100,000 thrusters",
       "l.json",
       Layout(Many(100000)),
       "FILE --jsonl OUT",
       {"thrusters[10000]: expected an array of at most 10000 entries", "found more"}},
      {"10,001 thrusters",
       "l.json",
       Layout(Many(10001)),
       "FILE --jsonl OUT",
       {"thrusters[10000]: expected an array of at most 10000 entries"}},
      {"no thrusters",
       "l.json",
       Layout("[]"),
       "FILE --jsonl OUT",
       {"thrusters: expected at least one thruster"}},
      {"negative thrust",
       "l.json",
       Layout(R"([{"torque_arm_m": [1, 0, 0], "max_thrust_N": -1}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].max_thrust_N: expected a thrust in (0, 1e6] [N]"}},
      {"huge thrust",
       "l.json",
       Layout(R"([{"torque_arm_m": [1, 0, 0], "max_thrust_N": 1e300}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].max_thrust_N: expected a thrust in (0, 1e6] [N]"}},
      {"min above max",
       "l.json",
       Layout(R"([{"torque_arm_m": [1, 0, 0], "min_thrust_N": 2}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].min_thrust_N: expected min_thrust_N < max_thrust_N"}},
      {"asymmetric inertia",
       "l.json",
       Layout(kSix, R"("spacecraft": {"inertia_kgm2": [[9, 1, 0], [0, 13, 0], [0, 0, 13]]}, )"),
       "FILE --jsonl OUT",
       {"spacecraft.inertia_kgm2[0][1]: expected a symmetric inertia matrix"}},
      {"indefinite inertia",
       "l.json",
       Layout(kSix, R"("spacecraft": {"inertia_kgm2": [[9, 0, 0], [0, -13, 0], [0, 0, 13]]}, )"),
       "FILE --jsonl OUT",
       {"spacecraft.inertia_kgm2: expected a positive definite inertia matrix"}},
      {"both forms",
       "l.json",
       Layout(R"([{"torque_arm_m": [1, 0, 0], "position_m": [1, 0, 0], "direction": [0, 1, 0]}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].position_m: expected either position_m + direction"}},
      {"direction without position",
       "l.json",
       Layout(R"([{"direction": [0, 1, 0]}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].position_m: expected a position [m] beside direction"}},
      {"negative failure rate",
       "l.json",
       Layout(R"([{"torque_arm_m": [1, 0, 0], "failure_rate_per_s": -1e-4}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].failure_rate_per_s: expected a failure rate in [0, 1e3]"}},
      {"reliability above one",
       "l.json",
       Layout(kSix, R"("mission": {"target_reliability": 1.5}, )"),
       "FILE --jsonl OUT",
       {"mission.target_reliability: expected a probability strictly between 0 and 1"}},
      {"import and thrusters",
       "l.json",
       Layout(kSix, R"("import": {"mesh": "x.glb"}, )"),
       "FILE --jsonl OUT",
       {"thrusters: expected thrusters from import.mesh or from this list, not both"}},
      {"glTF without thruster nodes",
       "s.gltf",
       Gltf(R"({"name": "panel"})"),
       "FILE --jsonl OUT",
       {"expected at least one node whose name starts with \"thruster\""}},
      {"corrupt glb",
       "s.glb",
       corrupt_glb,
       "FILE --jsonl OUT",
       {"chunk[0]: expected a JSON chunk inside the file"}},
      {"glb claiming 4 GB (found by scene_fuzzer)",
       "s.glb",
       thrustspace::testing::ReadBytes(std::string(THRUSTSPACE_FUZZ_DIR) +
                                       "/regressions/scene-oom-header-length.glb"),
       "FILE --jsonl OUT",
       {"header.length: expected the file size (2161 bytes), found 4294965138"}},
      {"glTF buffer longer than its data",
       "s.gltf",
       R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 4000000000, "uri": "data:application/octet-stream;base64,AAAA"}],
          "nodes": [{"name": "thruster_1"}], "scenes": [{"nodes": [0]}], "scene": 0})",
       "FILE --jsonl OUT",
       {"buffers[0].byteLength: expected at most the bytes behind the buffer"}},
      {"glTF text that does not parse",
       "s.gltf",
       R"({"asset": {"version": )",
       "FILE --jsonl OUT",
       {"expected well-formed glTF JSON"}},
      {"non-invertible transform",
       "s.gltf",
       Gltf(R"({"name": "thruster_1", "scale": [1, 0, 1]})"),
       "FILE --jsonl OUT",
       {"expected an invertible world transform"}},
      {"missing layout file",
       "",
       "",
       "MISSING/none.json --jsonl OUT",
       {"expected a readable file"}},
      {"unknown --fail id", "l.json", Layout(kSix), "FILE --fail 1,99", {"--fail", "99"}, 3, "ams"},
      {"output in a missing folder",
       "l.json",
       Layout(kSix),
       "FILE --jsonl MISSING/out.jsonl",
       {"expected an output path in an existing folder"}},
      {"output in a read-only place",
       "l.json",
       Layout(kSix),
       "FILE --jsonl /proc/thrustspace.jsonl",
       {"expected a writable output location"}},
      {"negative sphere (usage)",
       "l.json",
       Layout(kSix),
       "FILE --sphere -1 --jsonl OUT",
       {"--sphere"},
       2},
      // Issue 25: crashes and unbounded reads that are now refusals.
      {"100,000 nested arrays",
       "l.json",
       std::string(100000, '[') + std::string(100000, ']'),
       "FILE --jsonl OUT",
       {"expected JSON nested at most 64 levels deep"}},
      {"nesting inside description",
       "l.json",
       Layout(kSix, "\"description\": " + std::string(5000, '[') + std::string(5000, ']') + ", "),
       "FILE --jsonl OUT",
       {"description", "expected JSON nested at most 64 levels deep"}},
      {"control character in the name",
       "l.json",
       Layout(kSix, R"("name": "a\u0000b", )"),
       "FILE --jsonl OUT",
       {"name: expected text without control characters", "\\x00"}},
      {"comma in an id",
       "l.json",
       Layout(R"([{"id": "1,2", "torque_arm_m": [1, 0, 0]}])"),
       "FILE --jsonl OUT",
       {"thrusters[0].id: expected an id of 1 to 64 letters", "no commas"}},
      {"inertia 1e308",
       "l.json",
       Layout(kSix,
              R"("spacecraft": {"inertia_kgm2": [[1e308, 0, 0], [0, 1e308, 0], [0, 0, 1e308]]}, )"),
       "FILE --jsonl OUT",
       {"spacecraft.inertia_kgm2: expected principal moments in [1e-9, 1e9]"}},
      {"inertia 1e-300",
       "l.json",
       Layout(
           kSix,
           R"("spacecraft": {"inertia_kgm2": [[1e-300, 0, 0], [0, 1e-300, 0], [0, 0, 1e-300]]}, )"),
       "FILE --jsonl OUT",
       {"spacecraft.inertia_kgm2: expected principal moments in [1e-9, 1e9]"}},
      {"20,000-node glTF chain",
       "s.gltf",
       DeepGltf(20000),
       "FILE --jsonl OUT",
       {"expected a node hierarchy at most 256 levels deep"}},
      {"10,000-deep COLLADA",
       "s.dae",
       DeepCollada(10000),
       "FILE --jsonl OUT",
       {"expected a node hierarchy at most 256 levels deep"}},
      {"glTF buffer outside the scene's folder",
       "s.gltf",
       R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 4, "uri": "../../../../etc/passwd"}],
          "nodes": [{"name": "thruster_1"}], "scenes": [{"nodes": [0]}], "scene": 0})",
       "FILE --jsonl OUT",
       {"buffers[0].uri: expected a file inside the scene's folder"}},
      {"glTF buffer at an absolute path",
       "s.gltf",
       R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 4, "uri": "/etc/passwd"}],
          "nodes": [{"name": "thruster_1"}], "scenes": [{"nodes": [0]}], "scene": 0})",
       "FILE --jsonl OUT",
       {"buffers[0].uri: expected a file inside the scene's folder"}},
      {"NaN body vertex",
       "s.gltf",
       GltfTriangle("AADAfwAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"),
       "FILE",
       {"node \"body\" mesh 0 vertex 0: expected a finite position"},
       3,
       "info"},
      {"a scene that is /dev/zero",
       "",
       "",
       "/dev/zero --jsonl OUT",
       {"expected a regular scene file"}},
      {"a folder named x.json", "", "", "MISSING", {"expected a file, found a folder"}, 3, "info"},
      {"a path longer than PATH_MAX",
       "",
       "",
       std::string(5000, 'a') + ".json --jsonl OUT",
       {"expected"}},
      {"nesting inside a scenario file",
       "s.json",
       R"({"format": "thrustspace-scenario/1", "description": )" + std::string(100000, '[') +
           std::string(100000, ']') + "}",
       "'" + LayoutPath("ghobadi2020-config3.json") + "' --scenario FILE --out OUT",
       {"expected JSON nested at most 64 levels deep"},
       3,
       "simulate"},
      {"compare --max-failures -3 (usage)",
       "l.json",
       Layout(kSix),
       "FILE --max-failures -3",
       {"--max-failures"},
       2,
       "compare"},
      {"unknown space (usage)",
       "l.json",
       Layout(kSix),
       "FILE --space velocity --jsonl OUT",
       {"--space"},
       2},
  };
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

TEST(BadInput, EveryCaseExitsCleanlyWithFileFieldAndExpectation) {
  const std::vector<Case> cases = Catalogue();
  ASSERT_GE(cases.size(), 30u);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const TempDir dir;
    std::string file;
    if (!c.file_name.empty()) file = dir.Write(c.file_name, c.content);
    const std::string out = dir.File("out.jsonl");
    std::string arguments = Replace(c.arguments, "FILE", "'" + file + "'");
    arguments = Replace(arguments, "OUT", "'" + out + "'");
    if (c.name == "a folder named x.json") fs::create_directory(dir.File("x.json"));
    arguments = Replace(arguments, "MISSING",
                        dir.File(c.name == "a folder named x.json" ? "x.json" : "missing"));
    const CliResult r = RunIn(dir, c.command + " " + arguments);
    EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
    if (!file.empty() && c.exit_code == 3 && c.message[0].rfind("--", 0) != 0 &&
        c.message[0].find("output") == std::string::npos) {
      EXPECT_THAT(r.err, HasSubstr(file + ":")) << "the message names the file";
    }
    for (const std::string& m : c.message) EXPECT_THAT(r.err, HasSubstr(m));
    if (c.exit_code == 3) {
      EXPECT_THAT(r.err, HasSubstr("expected"));
    }
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(fs::exists(out));
    for (const auto& entry : fs::directory_iterator(dir.path())) {
      EXPECT_NE(entry.path().filename().string().rfind(".out.jsonl", 0), 0u) << "temporary left";
    }
  }
}

// Issue 25 item 6, through a sidecar: the deep chain is reached by `import.mesh` of a JSON layout,
// and the refusal names the scene file it is in.
TEST(BadInput, SidecarImportOfADeepSceneIsRefusedNamingTheScene) {
  const TempDir dir;
  const std::string scene = dir.Write("deep.gltf", DeepGltf(20000));
  const std::string collada = dir.Write("deep.dae", DeepCollada(10000));
  for (const std::string& mesh : {std::string("deep.gltf"), std::string("deep.dae")}) {
    SCOPED_TRACE(mesh);
    const std::string sidecar = dir.Write("sidecar.json", R"({"format": "thrustspace-layout/1",
      "name": "sidecar", "import": {"mesh": ")" + mesh + R"(", "thrust_axis": "-z"}})");
    const std::string out = dir.File("out.jsonl");
    for (const std::string& command :
         {"info '" + sidecar + "'", "audit '" + sidecar + "' --jsonl '" + out + "'"}) {
      const CliResult r = RunIn(dir, command);
      EXPECT_EQ(r.exit_code, 3) << r.err;
      EXPECT_THAT(r.err, HasSubstr("expected a node hierarchy at most 256 levels deep"));
      EXPECT_THAT(r.err, HasSubstr(mesh == "deep.gltf" ? scene : collada));
      EXPECT_TRUE(r.out.empty()) << r.out;
      EXPECT_FALSE(fs::exists(out));
    }
  }
}

// Issue 17: a library names its own field, never a flag the user did not give. A scenario file
// with a bad allocator is this file's "allocator" field; the same name given as a flag is the flag.
TEST(BadInput, ABadAllocatorIsNamedWhereItWasGiven) {
  const TempDir dir;
  const std::string scenario = dir.Write("s.json", R"({"format": "thrustspace-scenario/1",
    "allocator": "bogus"})");
  const std::string layout = LayoutPath("ghobadi2020-config3.json");
  CliResult r = RunIn(dir, "simulate '" + layout + "' --scenario '" + scenario + "' --out out");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err,
              HasSubstr(scenario + ": allocator: expected one of pinv, rpi, direct, lp, qp, enum"));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("--allocator")));
  EXPECT_FALSE(fs::exists(dir.File("out")));
  r = RunIn(dir, "alloc '" + layout + "' --torque=0.1,0,0 --allocator bogus");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("--allocator"));
}

}  // namespace
}  // namespace thrustspace::testing
