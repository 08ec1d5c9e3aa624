// `thrustspace simulate` end to end.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/cli/cli_run.h"
#include "tests/test_support.h"

namespace thrustspace::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

TEST(SimulateCommand, WritesCsvPlotsAndSummary) {
  const TempDir dir;
  const std::string out = dir.File("run");
  const CliResult r = RunIn(
      dir, "simulate '" + LayoutPath("ghobadi2020-config3.json") + "' --out '" + out + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(r.out);  // stdout is one JSON object and nothing else
  for (const char* key : {"verdict", "settling_time_s", "final_error_deg", "propellant_kg",
                          "total_impulse_Ns", "propulsion_mass", "thrusters", "allocations"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["verdict"], "pass");
  EXPECT_EQ(summary["allocator"], "lp");
  EXPECT_EQ(summary["modulator"], "pwpf");
  EXPECT_EQ(json::parse(ReadBytes(out + "/summary.json")), summary);
  for (const char* png : {"euler.png", "rates.png", "error.png", "propellant.png", "firings.png"}) {
    const std::string bytes = ReadBytes(out + "/" + png);
    EXPECT_EQ(bytes.compare(0, 8, "\x89PNG\r\n\x1a\n"), 0) << png;
  }
  std::ifstream csv(out + "/simulation.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("time_s,q_w,q_x,q_y,q_z,yaw_deg,pitch_deg,roll_deg,p_radps"));
  EXPECT_THAT(header, HasSubstr("thrust_mean_8_N,propellant_kg"));
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 4001);
  // No temporary files left beside the outputs.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
    ++files;
  }
  EXPECT_EQ(files, 8);
}

// scenario.json is the scenario as run, flags applied: reading it back repeats the run exactly.
TEST(SimulateCommand, WrittenScenarioRepeatsTheRun) {
  const TempDir dir;
  const std::string layout = LayoutPath("ghobadi2020-config3.json");
  const CliResult first =
      RunIn(dir, "simulate '" + layout + "' --duration 30 --fail 2 --fail-at 5 --allocator qp " +
                     "--modulator pwm --out '" + dir.File("a") + "' --json");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const json scenario = json::parse(ReadBytes(dir.File("a") + "/scenario.json"));
  EXPECT_EQ(scenario["format"], "thrustspace-scenario/1");
  EXPECT_EQ(scenario["allocator"], "qp");
  EXPECT_EQ(scenario["duration_s"], 30.0);
  EXPECT_EQ(scenario["failures"]["ids"], json({"2"}));
  EXPECT_EQ(scenario["modulator"]["type"], "pwm");
  const CliResult again = RunIn(dir, "simulate '" + layout + "' --scenario '" + dir.File("a") +
                                         "/scenario.json' --out '" + dir.File("b") + "' --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  json a = json::parse(first.out), b = json::parse(again.out);
  a.erase("files");
  b.erase("files");
  EXPECT_EQ(a, b);
  EXPECT_EQ(ReadBytes(dir.File("a") + "/simulation.csv"),
            ReadBytes(dir.File("b") + "/simulation.csv"));
}

// --fail takes failure events: a stuck-on jet goes to the scenario's stuck_on_ids (and so into
// the written scenario, which repeats the run), and the summary lists it.
TEST(SimulateCommand, StuckOnEventFromFailFlag) {
  const TempDir dir;
  const std::string layout = LayoutPath("ghobadi2020-config3.json");
  const CliResult r = RunIn(dir, "simulate '" + layout + "' --duration 60 --fail 3:on,1 --out '" +
                                     dir.File("a") + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary["failed"], json({"1"}));
  EXPECT_EQ(summary["stuck_on"], json({"3"}));
  EXPECT_EQ(summary["degraded"], json::array());
  EXPECT_NEAR(summary["thrusters"][2]["on_time_s"].get<double>(), 60.0, 1e-6);
  const json scenario = json::parse(ReadBytes(dir.File("a") + "/scenario.json"));
  EXPECT_EQ(scenario["failures"]["stuck_on_ids"], json({"3"}));
  const CliResult text = RunIn(dir, "simulate '" + layout + "' --scenario '" + dir.File("a") +
                                        "/scenario.json' --out '" + dir.File("b") + "'");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr(", failed {1}, stuck on {3}"));
  EXPECT_EQ(ReadBytes(dir.File("a") + "/simulation.csv"),
            ReadBytes(dir.File("b") + "/simulation.csv"));
}

// simulate --fail-all K: one record per subset (JSONL, CSV), the figure, a summary by number of
// failures with the disagreements first; --strict exits 1 when any run fails.
TEST(SimulateCommand, FailAllFliesEverySubsetBesideItsStaticVerdict) {
  const TempDir dir;
  const std::string layout = LayoutPath("ghobadi2020-config2.json");
  const CliResult r = RunIn(dir, "simulate '" + layout + "' --fail-all 1 --duration 100 --out '" +
                                     dir.File("a") + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary["runs"], 9);
  EXPECT_EQ(summary["max_failures"], 1);
  EXPECT_EQ(summary["sphere_source"], "mission.required_torque_Nm");
  ASSERT_EQ(summary["by_failures"].size(), 2u);
  EXPECT_EQ(summary["by_failures"][1]["runs"], 8);
  std::istringstream jsonl(ReadBytes(dir.File("a") + "/fail-all.jsonl"));
  int lines = 0, passed = 0;
  for (std::string line; std::getline(jsonl, line); ++lines) {
    const json run = json::parse(line);
    passed += run["verdict"] == "pass" ? 1 : 0;
    EXPECT_EQ(run["agrees"], (run["verdict"] == run["static"]["verdict"]));
  }
  EXPECT_EQ(lines, 9);
  EXPECT_EQ(summary["passed"], passed);
  EXPECT_EQ(ReadBytes(dir.File("a") + "/fail-all.png").compare(0, 8, "\x89PNG\r\n\x1a\n"), 0);
  std::istringstream csv(ReadBytes(dir.File("a") + "/fail-all.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("failed,failures,verdict,settling_time_s"));
  // The single run of a subset is the sweep's record of it.
  const json single =
      json::parse(RunIn(dir, "simulate '" + layout + "' --fail 3 --duration 100 --json --out '" +
                                 dir.File("b") + "'")
                      .out);
  std::istringstream again(ReadBytes(dir.File("a") + "/fail-all.jsonl"));
  std::string line;
  for (int k = 0; k < 4; ++k) std::getline(again, line);  // runs: {}, {1}, {2}, {3}
  const json run = json::parse(line);
  EXPECT_EQ(run["failed"], json({"3"}));
  EXPECT_EQ(run["propellant_kg"], single["propellant_kg"]);
  EXPECT_EQ(run["verdict"], single["verdict"]);
  // --strict: 1 when any run fails (100 s is too short for none to); --fail beside it is refused.
  const int strict = RunIn(dir, "simulate '" + layout + "' --fail-all 1 --duration 100 --strict " +
                                    "--out '" + dir.File("c") + "'")
                         .exit_code;
  EXPECT_EQ(strict, passed == 9 ? 0 : 1);
  const CliResult both =
      RunIn(dir, "simulate '" + layout + "' --fail-all 1 --fail 2 --out '" + dir.File("d") + "'");
  EXPECT_EQ(both.exit_code, 3);
  EXPECT_THAT(both.err, HasSubstr("--fail-all: expected no --fail beside it"));
  EXPECT_FALSE(fs::exists(dir.File("d")));
}

// Issue 22 item 2: configuration 3's pairs {1,5} and {5,8} keep the static sphere yet diverge
// with paper 1's PD law; a commanded-rate limit of 0.1 rad/s flies all 28 pairs, the nominal case
// still passes (and settles sooner on less propellant).
TEST(SimulateCommand, RateLimitFliesEveryPairOfConfiguration3) {
  const TempDir dir;
  const std::string layout = LayoutPath("ghobadi2020-config3.json");
  const auto sweep = [&](const std::string& flags, const std::string& out) {
    const CliResult r = RunIn(dir, "simulate '" + layout + "' --fail-all 2 --duration 100 " +
                                       flags + " --out '" + dir.File(out) + "' --json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return json::parse(r.out);
  };
  const json plain = sweep("", "plain"), limited = sweep("--rate-limit 0.1", "limited");
  EXPECT_EQ(plain["runs"], 37);
  EXPECT_EQ(plain["passed"], 35);
  ASSERT_EQ(plain["disagreements"].size(), 2u);
  EXPECT_EQ(plain["disagreements"][0]["failed"], json({"1", "5"}));
  EXPECT_EQ(plain["disagreements"][1]["failed"], json({"5", "8"}));
  // The computed diagnosis of the two: the error overshoots its initial 27.8 deg.
  for (const json& d : plain["disagreements"]) {
    EXPECT_THAT(d["diagnosis"].get<std::string>(),
                HasSubstr("overshoot: the error grew from 27.8 deg to 9"));
    EXPECT_GT(d["max_rate_radps"].get<double>(), 0.2);
  }
  EXPECT_EQ(limited["passed"], 37);
  EXPECT_TRUE(limited["disagreements"].empty());
  const json scenario = json::parse(ReadBytes(dir.File("limited") + "/scenario.json"));
  EXPECT_EQ(scenario["gains"]["max_rate_radps"], 0.1);
  EXPECT_FALSE(json::parse(ReadBytes(dir.File("plain") + "/scenario.json"))["gains"].contains(
      "max_rate_radps"));
  // The nominal run both ways: passes, and the limited one settles sooner on less propellant.
  const auto nominal = [&](const std::string& flags, const std::string& out) {
    const CliResult r = RunIn(dir, "simulate '" + layout + "' --duration 100 " + flags +
                                       " --out '" + dir.File(out) + "' --json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return json::parse(r.out);
  };
  const json a = nominal("", "n1"), b = nominal("--rate-limit 0.1", "n2");
  EXPECT_EQ(a["verdict"], "pass");
  EXPECT_EQ(b["verdict"], "pass");
  EXPECT_LT(b["settling_time_s"].get<double>(), a["settling_time_s"].get<double>());
  EXPECT_LT(b["propellant_kg"].get<double>(), a["propellant_kg"].get<double>());
  EXPECT_EQ(RunIn(dir, "simulate '" + layout + "' --rate-limit 0 --out '" + dir.File("x") + "'")
                .exit_code,
            2);
}

TEST(SimulateCommand, Config2WithFailures1And8FailsAndStrictExits1) {
  const TempDir dir;
  const std::string command = "simulate '" + LayoutPath("ghobadi2020-config2.json") +
                              "' --fail 1,8 --out '" + dir.File("run") + "'";
  const CliResult r = RunIn(dir, command);
  ASSERT_EQ(r.exit_code, 0) << r.err;  // the command ran; the verdict is data
  EXPECT_THAT(r.out, HasSubstr("verdict:          fail - never settled"));
  EXPECT_THAT(r.out, HasSubstr("propulsion mass:  8 x 0.12 kg thrusters"));
  EXPECT_EQ(RunIn(dir, command + " --strict").exit_code, 1);
}

TEST(SimulateCommand, ScenarioFileAndFlagsOverride) {
  const TempDir dir;
  const std::string scenario = dir.Write("s.json", R"({"format": "thrustspace-scenario/1",
    "name": "short", "duration_s": 60, "target_euler_deg": [5, 0, 0], "allocator": "qp",
    "failures": {"ids": ["2"], "at_s": 10}})");
  const CliResult r = RunIn(
      dir, "simulate '" + LayoutPath("ghobadi2020-config1.json") + "' --scenario '" + scenario +
               "' --allocator rpi --modulator pwm --out '" + dir.File("run") + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary["scenario"], "short");
  EXPECT_EQ(summary["allocator"], "rpi");  // the flag wins
  EXPECT_EQ(summary["modulator"], "pwm");
  EXPECT_EQ(summary["duration_s"], 60.0);
  EXPECT_EQ(summary["failed"], json::array({"2"}));
  EXPECT_EQ(summary["failure_time_s"], 10.0);
  EXPECT_EQ(summary["verdict"], "pass");
}

TEST(SimulateCommand, BadInputExits3WithoutOutput) {
  const TempDir dir;
  const std::string layout = LayoutPath("ghobadi2020-config1.json");
  const std::string out = dir.File("run");
  struct Case {
    std::string arguments, message;
  };
  const std::string no_inertia =
      dir.Write("no-inertia.json",
                R"({"format": "thrustspace-layout/1", "defaults": {"max_thrust_N": 1, "isp_s": 70},
          "thrusters": [{"torque_arm_m": [1, 0, 0]}, {"torque_arm_m": [-1, 0, 0]},
                        {"torque_arm_m": [0, 1, 0]}, {"torque_arm_m": [0, -1, 0]},
                        {"torque_arm_m": [0, 0, 1]}, {"torque_arm_m": [0, 0, -1]}]})");
  const std::string bad_scenario =
      dir.Write("bad.json", R"({"format": "thrustspace-scenario/1", "modulator": {"u_off": 2}})");
  for (const Case& c :
       std::vector<Case>{{"'" + layout + "' --fail 1,99 --out '" + out + "'", "--fail"},
                         {"'" + no_inertia + "' --out '" + out + "'", "spacecraft.inertia_kgm2"},
                         {"'" + layout + "' --scenario '" + bad_scenario + "' --out '" + out + "'",
                          "bad.json: modulator.u_off: expected a level in [0, u_on)"},
                         {"'" + layout + "' --out '" + dir.File("missing/run") + "'",
                          "expected an output folder whose parent exists"}}) {
    SCOPED_TRACE(c.arguments);
    const CliResult r = RunIn(dir, "simulate " + c.arguments);
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message));
    EXPECT_FALSE(fs::exists(out));
    EXPECT_TRUE(r.out.empty());
  }
  EXPECT_EQ(RunIn(dir, "simulate '" + layout + "' --allocator magic --out '" + out + "'").exit_code,
            2);
  EXPECT_EQ(RunIn(dir, "simulate '" + layout + "'").exit_code, 2);  // --out is required
  for (const char* flag : {"--duration -5", "--duration 0", "--fail-at -1", "--modulator bang"}) {
    const CliResult r = RunIn(dir, "simulate '" + layout + "' " + flag + " --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 2) << flag;
    EXPECT_THAT(r.err, HasSubstr(std::string(flag).substr(0, std::string(flag).find(' '))));
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace thrustspace::testing
