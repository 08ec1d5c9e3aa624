// `thrustspace robust` and `audit --uncertain` end to end (issue 21).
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

// Configuration 3 with a cone on every jet (and its per-thruster override on jet 2).
std::string UncertainConfig3(const TempDir& dir, double cone_deg) {
  std::ifstream in(LayoutPath("ghobadi2020-config3.json"));
  json layout = json::parse(in);
  layout["uncertainty"] = {{"direction_error_deg", cone_deg}};
  layout["thrusters"][1]["uncertainty"] = {{"direction_error_deg", 2 * cone_deg}};
  return dir.Write("c3.json", layout.dump());
}

TEST(RobustCommand, StableKeysAndTheExactRadiusWithoutUncertainty) {
  const TempDir dir;
  const std::string path = LayoutPath("ghobadi2020-config3.json");
  const CliResult r = RunIn(dir, "robust '" + path + "' --max-failures 2 --samples 50 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "") << "no progress in a captured log";
  const json s = json::parse(r.out);
  for (const char* key : {"guaranteed_lower", "witness_upper", "verdict", "margins", "monte_carlo",
                          "witness", "by_failures", "relative_gap", "converged"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  const CliResult ams = RunIn(dir, "ams '" + path + "' --json");
  ASSERT_EQ(ams.exit_code, 0) << ams.err;
  EXPECT_EQ(s["guaranteed_lower"], json::parse(ams.out)["inscribed_radius"]);
  EXPECT_EQ(s["witness_upper"], s["guaranteed_lower"]);
  EXPECT_EQ(s["exact"], true);
  EXPECT_EQ(s["verdict"], "guaranteed");
  // Paper 1's configuration 3 keeps 0.100399 N·m after {1,4}: any two failures tolerate a thrust
  // error of 1 - 0.1 / 0.100399 = 0.397 % only, and the limiting pair is {1,4}.
  bool found = false;
  for (const json& m : s["margins"]) {
    if (m["parameter"] == "thrust_error_fraction" && m["failures"] == 2) {
      found = true;
      EXPECT_LE(m["tolerated"].get<double>(), 1.0 - 0.1 / 0.10039920318408904);
      EXPECT_GE(m["not_tolerated"].get<double>(), 1.0 - 0.1 / 0.10039920318408904);
      EXPECT_EQ(m["limiting_failed"], json({"1", "4"}));
      EXPECT_EQ(m["violation_proven"], true);
    }
    if (m["parameter"] == "center_of_mass_offset_m") {
      EXPECT_FALSE(m["not_applicable"].is_null());
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(s["by_failures"][2]["subsets"], 28);
}

TEST(RobustCommand, ABracketWithAnAdmissibleWitnessAndTheMonteCarloAboveIt) {
  const TempDir dir;
  const std::string path = UncertainConfig3(dir, 1.0);
  const CliResult r = RunIn(dir, "robust '" + path + "' --samples 500 --seed 4 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = json::parse(r.out);
  const double lower = s["guaranteed_lower"], upper = s["witness_upper"];
  EXPECT_LT(lower, upper);
  EXPECT_LE(upper - lower, 0.01 * upper);
  EXPECT_EQ(s["converged"], true);
  EXPECT_GE(s["monte_carlo"]["inscribed_radius"]["min"].get<double>(), lower);
  EXPECT_EQ(s["monte_carlo"]["above_guaranteed_lower"], true);
  EXPECT_THAT(s["monte_carlo"]["method"].get<std::string>(), HasSubstr("estimated"));
  // Each witness direction within its own cone (jet 2's is twice the others').
  for (const json& t : s["witness"]["thrusters"]) {
    EXPECT_LE(t["thrust_scale"].get<double>(), 1.0 + 1e-12);
  }
  // The same seed gives the same Monte Carlo; another seed another.
  const CliResult again = RunIn(dir, "robust '" + path + "' --samples 500 --seed 4 --json");
  EXPECT_EQ(json::parse(again.out)["monte_carlo"], s["monte_carlo"]);
  const CliResult other = RunIn(dir, "robust '" + path + "' --samples 500 --seed 5 --json");
  EXPECT_NE(json::parse(other.out)["monte_carlo"]["inscribed_radius"],
            s["monte_carlo"]["inscribed_radius"]);
}

TEST(RobustCommand, StrictExitsOneWhenTheSphereIsNotGuaranteed) {
  const TempDir dir;
  const std::string path = UncertainConfig3(dir, 1.0);
  const CliResult ok = RunIn(dir, "robust '" + path + "' --samples 0 --no-margins --strict");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_THAT(ok.out, HasSubstr("guaranteed"));
  const CliResult bad =
      RunIn(dir, "robust '" + path + "' --fail 1,4 --samples 0 --no-margins --strict");
  EXPECT_EQ(bad.exit_code, 1) << bad.err;
  EXPECT_THAT(bad.out, HasSubstr("violated"));
}

TEST(RobustCommand, AuditUncertainWritesOneBracketPerSubset) {
  const TempDir dir;
  const std::string path = UncertainConfig3(dir, 1.0);
  const std::string jsonl = dir.File("b.jsonl");
  const CliResult r = RunIn(
      dir, "audit '" + path + "' --uncertain --max-failures 2 --jsonl '" + jsonl + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = json::parse(r.out);
  EXPECT_EQ(s["subsets_checked"], 37);
  EXPECT_EQ(s["sphere_guaranteed"], false) << "{1,4} keeps 0.1004 N·m as drawn, less tilted";
  std::ifstream in(jsonl);
  int lines = 0;
  for (std::string line; std::getline(in, line); ++lines) {
    const json record = json::parse(line);
    EXPECT_LE(record["guaranteed_lower"].get<double>(), record["witness_upper"].get<double>());
  }
  EXPECT_EQ(lines, 37);
  // The same brackets as robust's per-subset rows.
  const CliResult robust =
      RunIn(dir, "robust '" + path + "' --max-failures 2 --samples 0 --no-margins --json");
  ASSERT_EQ(robust.exit_code, 0) << robust.err;
  EXPECT_EQ(json::parse(robust.out)["by_failures"], s["by_failures"]);
  const CliResult pure = RunIn(dir, "audit '" + path + "' --uncertain --pure torque");
  EXPECT_EQ(pure.exit_code, 3);
  EXPECT_THAT(pure.err, HasSubstr("--uncertain"));
}

}  // namespace
}  // namespace thrustspace::testing
