// `thrustspace simulate-6dof` end to end, on coarse policies (the full-resolution runs are in
// tests/alloc/sim/six_dof_test.cpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/cli/cli_run.h"
#include "tests/test_support.h"

namespace thrustspace::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

#ifdef THRUSTSPACE_SANITIZED
constexpr int kCoarsePoints = 60;  // every policy costs ten times as much under the sanitizers
#else
constexpr int kCoarsePoints = 100;
#endif

std::string CoarseScenario(const TempDir& dir, const std::string& extra = "",
                           int points = kCoarsePoints) {
  static int count = 0;
  return dir.Write(
      "coarse" + std::to_string(++count) + ".json",
      R"({"format": "thrustspace-scenario-6dof/1", "name": "coarse", "grid_points": )" +
          std::to_string(points) + R"(, "duration_s": 40, "settling": {"hold_s": 5})" + extra +
          "}");
}

TEST(Simulate6DofCommand, WritesCsvPlotsAndSummary) {
  const TempDir dir;
  const std::string out = dir.File("run");
  const CliResult r = RunIn(dir, "simulate-6dof '" + LayoutPath("spheres.json") + "' --scenario '" +
                                     CoarseScenario(dir) + "' --fail 9 --policy-cache '" +
                                     dir.File("cache") + "' --out '" + out + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(r.out);
  for (const char* key : {"verdict", "reason", "settling_time_s", "channels", "total_impulse_Ns",
                          "impulse_to_settling_Ns", "max_position_error_after_settling_m",
                          "max_attitude_error_after_settling_deg", "w_mf_switches", "policies",
                          "thrusters", "files"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["failed"], json({"9"}));
  EXPECT_EQ(summary["verdict"], "fail");  // 40 s is far too short to arrive
  EXPECT_THAT(summary["reason"].get<std::string>(), HasSubstr("never settled"));
  for (const char* c : {"x", "y", "z", "theta1", "theta2", "theta3"}) {
    EXPECT_TRUE(summary["channels"].contains(c)) << c;
  }
  EXPECT_EQ(summary["thrusters"][9]["pulses"], 0);
  EXPECT_EQ(json::parse(ReadBytes(out + "/summary.json")), summary);
  for (const char* png : {"position.png", "attitude.png", "forces.png", "firings.png", "w_mf.png",
                          "trajectory.png"}) {
    EXPECT_EQ(ReadBytes(out + "/" + png).compare(0, 8, "\x89PNG\r\n\x1a\n"), 0) << png;
  }
  // The scenario as run: the file's values with --fail applied, every field written.
  const json scenario = json::parse(ReadBytes(out + "/scenario.json"));
  EXPECT_EQ(scenario["format"], "thrustspace-scenario-6dof/1");
  EXPECT_EQ(scenario["grid_points"], kCoarsePoints);
  EXPECT_EQ(scenario["failures"]["ids"], json({"9"}));
  EXPECT_EQ(scenario["settling"]["hold_s"], 5.0);
  EXPECT_EQ(scenario["attitude"]["q1"], 0.1);
  EXPECT_EQ(summary["files"].size(), 9u);
  std::ifstream csv(out + "/simulation.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("time_s,x_m,y_m,z_m"));
  EXPECT_THAT(header, HasSubstr("theta1_deg"));
  EXPECT_THAT(header, HasSubstr("w_mf,impulse_Ns"));
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 401);  // every 0.1 s over 40 s, and t = 0
  // The policies were cached: a second run loads them and gives the same bytes.
  const std::string again = dir.File("again");
  const CliResult second = RunIn(
      dir, "simulate-6dof '" + LayoutPath("spheres.json") + "' --scenario '" + CoarseScenario(dir) +
               "' --fail 9 --policy-cache '" + dir.File("cache") + "' --out '" + again + "'");
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_THAT(second.out, HasSubstr("loaded"));
  EXPECT_EQ(ReadBytes(out + "/simulation.csv"), ReadBytes(again + "/simulation.csv"));
  EXPECT_EQ(ReadBytes(out + "/position.png"), ReadBytes(again + "/position.png"));
}

TEST(Simulate6DofCommand, BaselineSweepComparesBothControllersByDistance) {
  // Paper 2 Figs. 10 and 11 at three distances (full-resolution policies from the shared cache).
  const TempDir dir;
  const std::string out = dir.File("sweep");
  const CliResult r = RunIn(
      dir, "simulate-6dof '" + LayoutPath("spheres.json") + "' --baseline-sweep 8:12:2 " +
               "--policy-cache '" + THRUSTSPACE_TEST_POLICY_CACHE + "' --out '" + out + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(r.out);
  ASSERT_EQ(summary["distances"].size(), 3u);
  const json& nominal = summary["distances"][1];
  EXPECT_EQ(nominal["distance_m"], 10.0);
  EXPECT_EQ(nominal["initial_position_m"], json({-10.0, 10.0, 10.0}));  // the nominal start
  for (const json& p : summary["distances"]) {
    EXPECT_EQ(p["dp"]["verdict"], "pass") << p;
    EXPECT_EQ(p["lyapunov"]["verdict"], "pass") << p;
    ASSERT_TRUE(p["impulse_ratio"].is_number()) << p;
    EXPECT_GT(p["impulse_ratio"].get<double>(), 2.0) << p;  // the paper's claim holds
    EXPECT_DOUBLE_EQ(p["impulse_ratio"].get<double>(),
                     p["lyapunov"]["impulse_to_settling_Ns"].get<double>() /
                         p["dp"]["impulse_to_settling_Ns"].get<double>());
  }
  // The single runs give the same numbers as the sweep's.
  const CliResult single =
      RunIn(dir, "simulate-6dof '" + LayoutPath("spheres.json") +
                     "' --controller lyapunov --out '" + dir.File("one") + "' --json");
  ASSERT_EQ(single.exit_code, 0) << single.err;
  EXPECT_EQ(json::parse(single.out)["impulse_to_settling_Ns"],
            nominal["lyapunov"]["impulse_to_settling_Ns"]);
  EXPECT_EQ(json::parse(single.out)["controller"], "lyapunov");
  EXPECT_EQ(json::parse(single.out)["paper"]["settling_time_s"], 243.7);
  // Table 3's way: the reference models fitted to the DP run first, so both settle alike; the
  // claim still holds.
  const CliResult fitted =
      RunIn(dir, "simulate-6dof '" + LayoutPath("spheres.json") +
                     "' --controller lyapunov --fit-reference --policy-cache '" +
                     THRUSTSPACE_TEST_POLICY_CACHE + "' --out '" + dir.File("fitted") + "' --json");
  ASSERT_EQ(fitted.exit_code, 0) << fitted.err;
  const json fit = json::parse(fitted.out);
  EXPECT_EQ(fit["verdict"], "pass");
  const double dp_settling = fit["fitted_to_dp"]["dp_settling_time_s"].get<double>();
  EXPECT_NEAR(fit["settling_time_s"].get<double>(), dp_settling, 0.05 * dp_settling);
  EXPECT_GT(fit["fitted_to_dp"]["impulse_ratio"].get<double>(), 2.0);
  EXPECT_EQ(fit["fitted_to_dp"]["rms"].size(), 6u);
  // The scenario written carries the fitted gains: --scenario repeats the run.
  EXPECT_EQ(json::parse(ReadBytes(dir.File("fitted") + "/scenario.json"))["lyapunov"]["k1"],
            fit["fitted_to_dp"]["gains"]["k1"]);
  std::ifstream csv(out + "/baseline-sweep.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("distance_m,x0_m,y0_m,z0_m,dp_verdict"));
  EXPECT_THAT(header, HasSubstr("impulse_ratio"));
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 3);
  EXPECT_EQ(ReadBytes(out + "/baseline-sweep.png").compare(0, 8, "\x89PNG\r\n\x1a\n"), 0);
  // Refused: a bad range, beside --fail-all or --controller, with a failure; nothing written.
  for (const auto& [flags, message] : std::vector<std::pair<std::string, std::string>>{
           {"--baseline-sweep 5:1:1", "--baseline-sweep: expected R1:R2:STEP"},
           {"--baseline-sweep 1:500:1", "at most 101 distances"},
           {"--baseline-sweep 5:6:1 --controller dp", "no --fail-all or --controller"},
           {"--baseline-sweep 5:6:1 --fail 4", "no failed or stuck-on thrusters"},
           {"--controller lyapunov --fail 4", "controller: expected \"dp\" when"},
           {"--controller lyapunov --fail-all 1", "0 with the lyapunov controller"},
           {"--fit-reference", "--fit-reference: expected --controller lyapunov or"}}) {
    SCOPED_TRACE(flags);
    const std::string bad = dir.File("bad");
    const CliResult refused = RunIn(
        dir, "simulate-6dof '" + LayoutPath("spheres.json") + "' " + flags + " --policy-cache '" +
                 THRUSTSPACE_TEST_POLICY_CACHE + "' --out '" + bad + "'");
    EXPECT_EQ(refused.exit_code, 3) << refused.err;
    EXPECT_THAT(refused.err, HasSubstr(message));
    EXPECT_FALSE(fs::exists(bad));
  }
}

// Issue 22 item 4: from paper 2's failure start (-10, -10, -10) m with the printed W_mf = 0.93,
// 5 of the 12 single failures fly; trying 0.93, 0.8, 0.7, 0.6 in turn (paper 2 tunes W_mf per
// case) all twelve do (700-point policies from the shared cache).
TEST(Simulate6DofCommand, EverySingleFailureFliesWithPerCaseWmf) {
  const TempDir dir;
  const std::string base = "simulate-6dof '" + LayoutPath("spheres.json") + "' --scenario '" +
                           std::string(THRUSTSPACE_SCENARIOS_DIR) +
                           "/taheri2020-failure-u10.json' --fail-all 1 --policy-cache '" +
                           THRUSTSPACE_TEST_POLICY_CACHE + "' --json --out '";
  const CliResult printed = RunIn(dir, base + dir.File("printed") + "'");
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  EXPECT_EQ(json::parse(printed.out)["passed"], 6);  // the nominal run and ids 1, 3, 6, 9, 10
  const CliResult tuned = RunIn(dir, base + dir.File("tuned") + "' --w-mf-tries 0.93,0.8,0.7,0.6");
  ASSERT_EQ(tuned.exit_code, 0) << tuned.err;
  EXPECT_EQ(json::parse(tuned.out)["passed"], 13);
  std::map<std::string, double> expected = {{"0", 0.8}, {"1", 0.93}, {"2", 0.8},   {"3", 0.93},
                                            {"4", 0.8}, {"5", 0.7},  {"6", 0.93},  {"7", 0.7},
                                            {"8", 0.7}, {"9", 0.93}, {"10", 0.93}, {"11", 0.7}};
  std::istringstream jsonl(ReadBytes(dir.File("tuned") + "/fail-all.jsonl"));
  for (std::string line; std::getline(jsonl, line);) {
    const json run = json::parse(line);
    if (run["failed"].empty()) {
      EXPECT_TRUE(run["w_mf_failure"].is_null());
      continue;
    }
    const std::string id = run["failed"][0];
    EXPECT_EQ(run["verdict"], "pass") << id;
    EXPECT_EQ(run["w_mf_failure"], expected.at(id)) << id;
  }
  // One case alone says which try flew it; the scenario written keeps the list.
  const CliResult one =
      RunIn(dir, "simulate-6dof '" + LayoutPath("spheres.json") + "' --scenario '" +
                     THRUSTSPACE_SCENARIOS_DIR +
                     "/taheri2020-failure-u10.json' --fail 5 --policy-cache '" +
                     THRUSTSPACE_TEST_POLICY_CACHE + "' --w-mf-tries 0.93,0.8,0.7,0.6 --out '" +
                     dir.File("one") + "' --json");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(json::parse(one.out)["w_mf_failure"], 0.7);
  EXPECT_EQ(json::parse(one.out)["w_mf_tries"], 3);
  EXPECT_EQ(json::parse(ReadBytes(dir.File("one") + "/scenario.json"))["w_mf_failure_tries"],
            json({0.93, 0.8, 0.7, 0.6}));
  const CliResult bad =
      RunIn(dir, "simulate-6dof '" + LayoutPath("spheres.json") +
                     "' --fail 5 --w-mf-tries 0.9,x --out '" + dir.File("bad") + "'");
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_THAT(bad.err, HasSubstr("--w-mf-tries: expected a comma-separated list"));
}

TEST(Simulate6DofCommand, StrictExitsOneOnFailedVerdict) {
  const TempDir dir;
  const CliResult r =
      RunIn(dir, "simulate-6dof '" + LayoutPath("spheres.json") + "' --scenario '" +
                     CoarseScenario(dir) + "' --policy-cache '" + THRUSTSPACE_TEST_POLICY_CACHE +
                     "' --strict --out '" + dir.File("run") + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.out, HasSubstr("verdict:            fail"));
}

// --fail takes failure events here too: a stuck-on jet (it fires through the run; paper 2's
// firing window leaves the others too little to cancel it, so the run diverges).
TEST(Simulate6DofCommand, StuckOnEventFromFailFlag) {
  const TempDir dir;
  const CliResult r =
      RunIn(dir, "simulate-6dof '" + LayoutPath("spheres.json") + "' --scenario '" +
                     CoarseScenario(dir) + "' --fail 1:on --policy-cache '" +
                     THRUSTSPACE_TEST_POLICY_CACHE + "' --out '" + dir.File("run") + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary["stuck_on"], json({"1"}));
  EXPECT_EQ(summary["failed"], json::array());
  EXPECT_EQ(summary["verdict"], "fail");
  EXPECT_NEAR(summary["thrusters"][1]["on_time_s"].get<double>(),
              summary["duration_s"].get<double>(), 1e-9);
  const json scenario = json::parse(ReadBytes(dir.File("run") + "/scenario.json"));
  EXPECT_EQ(scenario["failures"]["stuck_on_ids"], json({"1"}));
}

// --fail-all K: every failure subset flown, one JSONL record each, the wrench set's static
// verdict beside it.
TEST(Simulate6DofCommand, FailAllFliesEverySingleFailure) {
  const TempDir dir;
  const std::string scenario = CoarseScenario(dir);
  const CliResult r =
      RunIn(dir, "simulate-6dof '" + LayoutPath("spheres.json") + "' --scenario '" + scenario +
                     "' --fail-all 1 --policy-cache '" + THRUSTSPACE_TEST_POLICY_CACHE +
                     "' --out '" + dir.File("run") + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary["runs"], 13);
  EXPECT_EQ(summary["space"], "wrench");
  EXPECT_EQ(summary["command"], "simulate-6dof");
  EXPECT_EQ(summary["by_failures"][1]["static_passed"], 0);
  std::istringstream jsonl(ReadBytes(dir.File("run") + "/fail-all.jsonl"));
  int lines = 0;
  for (std::string line; std::getline(jsonl, line); ++lines) {
    EXPECT_TRUE(json::parse(line).contains("final_position_error_m"));
  }
  EXPECT_EQ(lines, 13);
  EXPECT_EQ(json::parse(ReadBytes(dir.File("run") + "/scenario.json"))["format"],
            "thrustspace-scenario-6dof/1");
  // In three shards, merged: the same folder and summary byte for byte.
  std::map<std::string, std::string> whole;
  for (const auto& entry : fs::directory_iterator(dir.File("run")))
    whole[entry.path().filename().string()] = ReadBytes(entry.path().string());
  fs::remove_all(dir.File("run"));
  std::string shards;
  for (int i = 0; i < 3; ++i) {
    const std::string file = dir.File("part" + std::to_string(i));
    const CliResult part =
        RunIn(dir, "simulate-6dof '" + LayoutPath("spheres.json") + "' --scenario '" +
                       dir.File("coarse1.json") + "' --fail-all 1 --policy-cache '" +
                       THRUSTSPACE_TEST_POLICY_CACHE + "' --out '" + dir.File("run") +
                       "' --json --shard " + std::to_string(i) + "/3 --shard-out '" + file + "'");
    ASSERT_EQ(part.exit_code, 0) << part.err;
    shards += " '" + file + "'";
  }
  const CliResult merged = RunIn(dir, "merge" + shards);
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(merged.out, r.out);
  std::map<std::string, std::string> joined;
  for (const auto& entry : fs::directory_iterator(dir.File("run")))
    joined[entry.path().filename().string()] = ReadBytes(entry.path().string());
  EXPECT_EQ(joined, whole);
}

TEST(Simulate6DofCommand, BadInputIsRefusedWithoutOutput) {
  const TempDir dir;
  struct Case {
    std::string args;
    std::string message;
  };
  const std::string spheres = "'" + LayoutPath("spheres.json") + "'";
  // A valve that cannot pulse within the firing window.
  nlohmann::json slow = nlohmann::json::parse(std::ifstream(LayoutPath("spheres.json")));
  slow["thrusters"][3]["min_on_time_s"] = 5.0;
  const std::string slow_valve = "'" + dir.Write("slow.json", slow.dump()) + "'";
  const std::vector<Case> cases = {
      {slow_valve,
       "thrusters[3].min_on_time_s: expected a minimum on-time within the scenario's "
       "firing window"},
      {"'" + LayoutPath("ghobadi2020-config3.json") + "'", "SPHERES-type"},
      {spheres + " --fail 12", "12"},
      {spheres + " --scenario '" + CoarseScenario(dir, R"(, "w_mf": 0)") + "'", "w_mf"},
      {spheres + " --scenario '" + CoarseScenario(dir, R"(, "speed": 1)") + "'", "speed"},
      {spheres + " --scenario '" +
           CoarseScenario(dir, R"(, "initial_angles_deg": [170, 170, 170])") + "'",
       "initial_angles_deg"},
      {spheres + " --scenario '" + CoarseScenario(dir, "", 7) + "'",
       "grid_points: expected an even"},
      {spheres + " --scenario '" + CoarseScenario(dir, "", 3000) + "'", "400 MB"},
      {spheres + " --scenario '" +
           CoarseScenario(dir, R"(, "position": {"horizon_s": 90000})", 400) + "'",
       "shorter horizon"},
  };
  for (const Case& c : cases) {
    const std::string out = dir.File("never");
    const CliResult r =
        RunIn(dir, "simulate-6dof " + c.args + " --policy-cache '' --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 3) << c.args << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.args;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

TEST(Simulate6DofCommand, SpheresIsUnderActuatedAfterAnySingleFailure) {
  // Why this controller exists: in wrench space SPHERES positively spans with all twelve
  // thrusters but with none of the twelve single failures (redundancy level 0).
  const TempDir dir;
  const CliResult ams =
      RunIn(dir, "ams '" + LayoutPath("spheres.json") + "' --space wrench --json");
  ASSERT_EQ(ams.exit_code, 0) << ams.err;
  EXPECT_EQ(json::parse(ams.out)["origin_interior"], true);
  for (int failed = 0; failed < 12; ++failed) {
    const CliResult one =
        RunIn(dir, "ams '" + LayoutPath("spheres.json") + "' --space wrench --json --fail " +
                       std::to_string(failed));
    ASSERT_EQ(one.exit_code, 0) << one.err;
    const json a = json::parse(one.out);
    EXPECT_EQ(a["origin_interior"], false) << failed;
    EXPECT_EQ(a["inscribed_radius"], 0.0) << failed;
  }
  const CliResult level =
      RunIn(dir, "redundancy '" + LayoutPath("spheres.json") + "' --space wrench --json");
  ASSERT_EQ(level.exit_code, 0) << level.err;
  EXPECT_EQ(json::parse(level.out)["redundancy_level"], 0);
  const CliResult audit = RunIn(
      dir, "audit '" + LayoutPath("spheres.json") + "' --space wrench --max-failures 1 --json");
  ASSERT_EQ(audit.exit_code, 0) << audit.err;
  const json s = json::parse(audit.out);
  EXPECT_EQ(s["redundancy_level"], 0);
  EXPECT_EQ(s["active_states_by_failures"], json({1, 0}));
}

}  // namespace
}  // namespace thrustspace::testing
