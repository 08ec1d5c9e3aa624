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

TEST(CompareCommand, PinvIsTheSmallestOnConfig3) {
  const TempDir dir;
  const CliResult r = RunIn(dir, "compare '" + LayoutPath("ghobadi2020-config3.json") +
                                     "' --samples 400 --sweep-samples 40 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json c = json::parse(r.out);
  EXPECT_GT(c["ams_volume"].get<double>(), 10.0);
  double pinv = 0, smallest = 1e300;
  for (const json& a : c["allocators"]) {
    if (!a.contains("attainable_volume")) {
      EXPECT_EQ(a["name"], "enum");  // too many combinations for 8 independent thrusters
      continue;
    }
    if (a["name"] == "pinv") {
      pinv = a["attainable_volume"];
      EXPECT_EQ(a["method"], "exact polytope");
    }
    smallest = std::min(smallest, a["attainable_volume"].get<double>());
  }
  EXPECT_EQ(pinv, smallest);
  // Paper 1 sized its thrusters on the generalised inverse's set, the smallest: pinv needs the
  // most thrust for the 0.1 N·m sphere after two failures.
  EXPECT_GT(c["required_thrust_N"]["pinv"].get<double>(),
            c["required_thrust_N"]["lp"].get<double>());
}

}  // namespace
}  // namespace thrustspace::testing
