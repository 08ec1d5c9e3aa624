// `thrustspace alloc` and `thrustspace compare` end to end.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/cli/cli_run.h"
#include "tests/test_support.h"

namespace thrustspace::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

TEST(AllocCommand, KeysAndExactTorque) {
  const TempDir dir;
  for (const char* allocator : {"pinv", "rpi", "direct", "lp", "qp"}) {
    SCOPED_TRACE(allocator);
    const CliResult r =
        RunIn(dir, "alloc '" + LayoutPath("ghobadi2020-config3.json") + "' --allocator " +
                       allocator + " --torque 0.1,0.05,-0.02 --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json a = json::parse(r.out);
    EXPECT_EQ(a["status"], "exact");
    EXPECT_EQ(a["thrust_N"].size(), 8u);
    EXPECT_NEAR(a["achieved_torque_Nm"][0].get<double>(), 0.1, 1e-9);
    EXPECT_NEAR(a["achieved_torque_Nm"][2].get<double>(), -0.02, 1e-9);
  }
}

TEST(AllocCommand, SaturatedAndFailuresAndBadVectors) {
  const TempDir dir;
  const std::string layout = LayoutPath("ghobadi2020-config2.json");
  const json far = json::parse(
      RunIn(dir, "alloc '" + layout + "' --allocator direct --torque 9,0,0 --json").out);
  EXPECT_EQ(far["status"], "saturated");
  const json failed = json::parse(
      RunIn(dir, "alloc '" + layout + "' --allocator lp --torque 0.01,0,0 --fail 2 --json").out);
  EXPECT_EQ(failed["thrust_N"][1], 0.0);
  const CliResult bad = RunIn(dir, "alloc '" + layout + "' --torque 1,2");
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_THAT(bad.err, HasSubstr("--torque"));
  EXPECT_EQ(RunIn(dir, "alloc '" + layout + "' --allocator nope --torque 1,2,3").exit_code, 2);
}

// The reproductions of issue 18, with its commands.
TEST(CompareCommand, ExactSetsAndRequiredThrustAgreeWithAudit) {
  const TempDir dir;
  const std::string config3 = LayoutPath("ghobadi2020-config3.json");
  // qp's residual was ~1e-11 and it said "saturated".
  const json qp = json::parse(
      RunIn(dir, "alloc '" + config3 + "' --allocator qp --torque=0,0,0.001 --fail 2,3 --json")
          .out);
  EXPECT_EQ(qp["status"], "exact");
  const CliResult r = RunIn(dir, "compare '" + config3 + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json c = json::parse(r.out);
  const json audit = json::parse(RunIn(dir, "audit '" + config3 + "' --json").out);
  double pinv = 0, smallest = 1e300;
  for (const json& a : c["allocators"]) {
    SCOPED_TRACE(a.dump());
    const std::string name = a["name"];
    if (name == "enum") {
      EXPECT_EQ(a["method"], "finite set");  // compared, not ruled out by a cap
      continue;
    }
    if (a["method"] == "bracket") {
      EXPECT_LE(a["volume_lower"].get<double>(), a["volume_upper"].get<double>());
      EXPECT_LE(a["volume_ratio_upper"].get<double>(), 1.0);
      EXPECT_TRUE(a["attainable_volume"].is_null());
      continue;
    }
    if (name == "pinv") {
      pinv = a["attainable_volume"];
      EXPECT_EQ(a["method"], "exact");
    } else {
      EXPECT_EQ(a["method"], "exact (= AMS)");
      EXPECT_EQ(a["attainable_volume"], c["ams_volume"]);
      EXPECT_EQ(a["volume_ratio"], 1.0);
      // One tool, one answer: the same double as audit's.
      EXPECT_EQ(c["required_thrust_N"][name], audit["required_thrust_N"]);
    }
    smallest = std::min(smallest, a["attainable_volume"].get<double>());
  }
  EXPECT_EQ(pinv, smallest);
  // Paper 1 sized its thrusters on the generalised inverse's set, the smallest: pinv needs the
  // most thrust for the 0.1 N·m sphere after two failures.
  EXPECT_GT(c["required_thrust_N"]["pinv"].get<double>(), audit["required_thrust_N"].get<double>());
}

TEST(CompareCommand, NoRatioAboveOneNoRadiusAboveTheAms) {
  const TempDir dir;
  for (const char* file : {"ghobadi2020-config2.json", "spheres.json"}) {
    for (const char* space : {"torque", "wrench"}) {
      if (std::string(file) != "spheres.json" && std::string(space) == "wrench") continue;
      SCOPED_TRACE(std::string(file) + " " + space);
      const CliResult r = RunIn(
          dir, "compare '" + LayoutPath(file) + "' --space " + space + " --tolerate 0 --json");
      ASSERT_EQ(r.exit_code, 0) << r.err;
      const json c = json::parse(r.out);
      const double radius = c["ams_inscribed_radius"];
      for (const json& a : c["allocators"]) {
        SCOPED_TRACE(a.dump());
        const bool bracket = a["method"] == "bracket";
        const double ratio = bracket ? a["volume_ratio_upper"] : a["volume_ratio"];
        const double r_in = bracket ? a["inscribed_radius_upper"] : a["inscribed_radius"];
        EXPECT_LE(ratio, 1.0);
        EXPECT_LE(r_in, radius);
        if (a["name"] == "direct") {  // the whole attainable set, 6-D too (it said 0.49)
          EXPECT_EQ(a["method"], "exact (= AMS)");
          EXPECT_EQ(a["volume_ratio"], 1.0);
        }
      }
    }
  }
}

// compare --pure: lp, direct and qp reach the whole pure set, pinv its exact part, rpi its
// saturation patterns cut by the slice (SPHERES: all of it, exact), enum says why it is not
// compared.
TEST(CompareCommand, PureTorqueWithSixDimensionalDemands) {
  const TempDir dir;
  const CliResult r =
      RunIn(dir, "compare '" + LayoutPath("spheres.json") + "' --pure torque --sphere 0.02 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json c = json::parse(r.out);
  EXPECT_EQ(c["pure"], "torque");
  EXPECT_EQ(c["pure_set"]["status"], "full");
  ASSERT_EQ(c["allocators"].size(), 6u);
  for (const json& a : c["allocators"]) {
    SCOPED_TRACE(a.dump());
    if (a["name"] == "lp" || a["name"] == "direct" || a["name"] == "qp") {
      EXPECT_EQ(a["method"], "exact (= pure set)");
      EXPECT_EQ(a["volume_ratio"], 1.0);
      EXPECT_EQ(a["sphere_covered"], true);
    } else if (a["name"] == "pinv") {
      EXPECT_EQ(a["method"], "exact");
      EXPECT_EQ(a["status"], "flat");  // one-sided pairs: pinv's commands go negative
      EXPECT_EQ(a["sphere_covered"], false);
    } else if (a["name"] == "rpi") {
      EXPECT_EQ(a["method"], "exact");
      EXPECT_EQ(a["volume_ratio"], 1.0);
      EXPECT_EQ(a["pieces"], 8);
      EXPECT_EQ(a["sphere_covered"], true);
    } else {
      EXPECT_EQ(a["method"], nullptr);
      EXPECT_THAT(a["note"].get<std::string>(), HasSubstr("not compared"));
    }
  }
  const CliResult bad =
      RunIn(dir, "compare '" + LayoutPath("spheres.json") + "' --pure torque --max-failures 1");
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_THAT(bad.err, HasSubstr("audit --pure sweeps failures"));
}

TEST(CompareCommand, QpIsExactOnIllConditionedArms) {
  // Arms (1,0,0), (0,1,0), (0,0,0.01) m, two-sided [-1, 1] N: the AMS is 2 x 2 x 0.02 N·m.
  const TempDir dir;
  const std::string layout = dir.Write("thin.json", R"({
    "format": "thrustspace-layout/1", "name": "thin",
    "defaults": {"max_thrust_N": 1, "min_thrust_N": -1},
    "thrusters": [{"id": "1", "torque_arm_m": [1, 0, 0]},
                  {"id": "2", "torque_arm_m": [0, 1, 0]},
                  {"id": "3", "torque_arm_m": [0, 0, 0.01]}]})");
  const json a = json::parse(
      RunIn(dir, "alloc '" + layout + "' --allocator qp --torque=0,0,0.005 --json").out);
  EXPECT_EQ(a["status"], "exact");
  EXPECT_NEAR(a["thrust_N"][2].get<double>(), 0.5, 1e-15);
  const json c = json::parse(RunIn(dir, "compare '" + layout + "' --json").out);
  for (const json& row : c["allocators"]) {
    if (row["name"] != "qp") continue;
    EXPECT_EQ(row["volume_ratio"], 1.0);
    EXPECT_NEAR(row["inscribed_radius"].get<double>(), 0.01, 1e-15);
  }
}

// Failure events in alloc: a stuck-on jet is out of the allocation, its torque taken from the
// demand first; a degraded jet's bounds shrink. x is then reachable on [1 - 2, 1 + 0.5].
TEST(AllocCommand, StuckOnJetIsCancelledAndDegradedBoundsShrink) {
  const TempDir dir;
  const std::string layout = dir.Write("events.json", R"({"format": "thrustspace-layout/1",
    "defaults": {"max_thrust_N": 1}, "thrusters": [
      {"id": "A", "torque_arm_m": [1, 0, 0], "failure_modes": ["off", "on"]},
      {"id": "B", "torque_arm_m": [1, 0, 0], "failure_modes": ["off", "degraded"],
       "degraded_fraction": 0.5},
      {"id": "C", "torque_arm_m": [-1, 0, 0]}, {"id": "D", "torque_arm_m": [-1, 0, 0]},
      {"id": "E", "torque_arm_m": [0, 1, 0]}, {"id": "F", "torque_arm_m": [0, -1, 0]},
      {"id": "I", "torque_arm_m": [0, 0, 1]}, {"id": "K", "torque_arm_m": [0, 0, -1]}]})");
  for (const char* allocator : {"lp", "direct", "qp", "pinv"}) {
    SCOPED_TRACE(allocator);
    const CliResult r =
        RunIn(dir, "alloc '" + layout + "' --fail A:on,B:degraded --torque=0.5,0.2,0" +
                       " --allocator " + allocator + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json a = json::parse(r.out);
    EXPECT_EQ(a["stuck_on"], json({"A"}));
    EXPECT_EQ(a["degraded"], json({"B"}));
    EXPECT_EQ(a["events"], json({"A:on", "B:degraded"}));
    EXPECT_EQ(a["thrust_N"][0], 1.0) << "stuck at max";
    EXPECT_LE(a["thrust_N"][1].get<double>(), 0.5 + 1e-12) << "degraded bound";
    EXPECT_EQ(a["status"], "exact");
    EXPECT_NEAR(a["achieved_torque_Nm"][0].get<double>(), 0.5, 1e-9);
    EXPECT_NEAR(a["achieved_torque_Nm"][1].get<double>(), 0.2, 1e-9);
  }
  // Beyond the shifted set: -1.5 about x needs more than C and D can give against A.
  const json out = json::parse(
      RunIn(dir, "alloc '" + layout + "' --fail A:on --torque=-1.5,0,0 --allocator lp --json").out);
  EXPECT_NE(out["status"], "exact");
  EXPECT_EQ(out["thrust_N"][0], 1.0);
}

// compare --fail with a stuck-on jet: the AMS is `ams --fail` of the same event (shifted), lp,
// direct and qp reach exactly it, and each row says how its radius was found.
TEST(CompareCommand, StuckOnJetShiftsEveryAllocatorsSet) {
  const TempDir dir;
  const std::string layout = LayoutPath("ghobadi2020-config3.json");
  const CliResult r = RunIn(dir, "compare '" + layout + "' --fail 3:on --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json c = json::parse(r.out);
  EXPECT_EQ(c["stuck_on"], json({"3"}));
  const json ams = json::parse(RunIn(dir, "ams '" + layout + "' --fail 3:on --json").out);
  EXPECT_EQ(c["ams_inscribed_radius"], ams["inscribed_radius"]);
  EXPECT_EQ(c["ams_volume"], ams["volume"]);
  for (const json& row : c["allocators"]) {
    SCOPED_TRACE(row["name"].get<std::string>());
    if (row["name"] == "lp" || row["name"] == "direct" || row["name"] == "qp") {
      EXPECT_EQ(row["method"], "exact (= AMS)");
      EXPECT_EQ(row["inscribed_radius"], ams["inscribed_radius"]);
    }
    if (row["name"] == "pinv") {
      EXPECT_EQ(row["method"], "exact");
    }
    if (row["name"] == "rpi") {
      EXPECT_EQ(row["method"], "bracket");
    }
  }
  // The pure comparison takes it too (spheres: a stuck jet its pair cancels at the boundary).
  const CliResult pure =
      RunIn(dir, "compare '" + LayoutPath("spheres.json") + "' --pure torque --fail 1:on --json");
  ASSERT_EQ(pure.exit_code, 0) << pure.err;
  EXPECT_EQ(json::parse(pure.out)["stuck_on"], json({"1"}));
}

}  // namespace
}  // namespace thrustspace::testing
