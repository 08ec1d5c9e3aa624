// `thrustspace audit` end to end: summaries, per-subset files, batch, verify, guard rails.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "render/image.h"
#include "tests/cli/cli_run.h"
#include "tests/test_support.h"

namespace thrustspace::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream file(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(file, line);) out.push_back(line);
  return out;
}

TEST(AuditCommand, Config3SummaryKeysAndTable9) {
  const TempDir dir;
  const CliResult r = RunIn(dir, "audit '" + LayoutPath("ghobadi2020-config3.json") + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = json::parse(r.out);
  for (const char* key :
       {"thrusters", "subsets_checked", "redundancy_level", "active_states_by_failures",
        "minimal_cut_sets", "worst_inscribed_radius_by_failures", "required_thrust_N",
        "covered_states_by_failures"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s["active_states_by_failures"], json({1, 8, 28, 40, 20, 0, 0, 0, 0}));
  EXPECT_EQ(s["subsets_checked"], 256);
  EXPECT_EQ(s["sphere_source"], "mission.required_torque_Nm");
  // Paper 1 sized config 3's thrusters at 2.8 N by trial and error; the exact sizing for the
  // 0.1 N·m sphere after any two failures is just under that.
  EXPECT_GT(s["required_thrust_N"].get<double>(), 2.7);
  EXPECT_LT(s["required_thrust_N"].get<double>(), 2.8);
  EXPECT_EQ(s["worst_inscribed_radius_by_failures"][2]["failures"], 2);
}

TEST(AuditCommand, PerSubsetJsonlAndCsv) {
  const TempDir dir;
  const std::string jsonl = dir.File("subsets.jsonl");
  const std::string csv = dir.File("subsets.csv");
  const CliResult r = RunIn(dir, "audit '" + LayoutPath("ghobadi2020-config2.json") +
                                     "' --jsonl '" + jsonl + "' --csv '" + csv + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(jsonl);
  ASSERT_EQ(lines.size(), 256u);
  bool found = false;
  for (const std::string& line : lines) {
    const json record = json::parse(line);
    for (const char* key :
         {"failed", "active", "redundancy_level", "ams_volume", "inscribed_radius", "covered"}) {
      ASSERT_TRUE(record.contains(key)) << key;
    }
    if (record["failed"] == json({"1", "8"})) {
      found = true;
      EXPECT_EQ(record["active"], false);
      EXPECT_EQ(record["covered"], false);
    }
  }
  EXPECT_TRUE(found);
  const std::vector<std::string> rows = Lines(csv);
  ASSERT_EQ(rows.size(), 257u);
  EXPECT_EQ(rows[0], "failed,failures,active,redundancy_level,ams_volume,inscribed_radius,covered");
  // No temporary files are left beside the outputs.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    files += entry.path().filename().string().find(".tmp.") == std::string::npos ? 1 : 100;
  }
  EXPECT_EQ(files, 3);  // subsets.jsonl, subsets.csv, stderr.txt
}

TEST(AuditCommand, VerifyAllSubsetsAndASample) {
  const TempDir dir;
  const CliResult all =
      RunIn(dir, "audit '" + LayoutPath("ghobadi2020-config3.json") + "' --verify --json");
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_EQ(json::parse(all.out)["verified"]["checked"], 256);
  EXPECT_EQ(json::parse(all.out)["verified"]["mismatches"], 0);
  EXPECT_THAT(all.err, HasSubstr("0 mismatches"));
  const CliResult sample = RunIn(dir, "audit '" + LayoutPath("ghobadi2020-config1.json") +
                                          "' --verify --verify-sample 40 --seed 3 --json");
  ASSERT_EQ(sample.exit_code, 0) << sample.err;
  EXPECT_EQ(json::parse(sample.out)["verified"]["checked"], 40);
}

TEST(AuditCommand, BatchOfLayoutsAndFolders) {
  const TempDir dir;
  const CliResult r = RunIn(dir, "audit '" + LayoutPath("ghobadi2020-config2.json") + "' '" +
                                     LayoutPath("ghobadi2020-config3.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::vector<json> summaries;
  for (std::string line; std::getline(lines, line);) summaries.push_back(json::parse(line));
  ASSERT_EQ(summaries.size(), 2u);
  EXPECT_EQ(summaries[0]["name"], "ghobadi2020-config2");
  EXPECT_EQ(summaries[1]["redundancy_level"], 2);

  std::filesystem::copy(LayoutPath("ghobadi2020-config2.json"), dir.File("a.json"));
  std::filesystem::copy(LayoutPath("ghobadi2020-config3.json"), dir.File("b.json"));
  std::filesystem::create_directory(dir.File("family"));
  std::filesystem::rename(dir.File("a.json"), dir.File("family/a.json"));
  std::filesystem::rename(dir.File("b.json"), dir.File("family/b.json"));
  const CliResult folder = RunIn(dir, "audit '" + dir.File("family") + "' --max-failures 2");
  ASSERT_EQ(folder.exit_code, 0) << folder.err;
  EXPECT_EQ(std::count(folder.out.begin(), folder.out.end(), '\n'), 2);
}

TEST(AuditCommand, StrictExitsOneWhenTheMissionIsNotMet) {
  const TempDir dir;
  EXPECT_EQ(RunIn(dir, "audit '" + LayoutPath("ghobadi2020-config2.json") + "' --strict").exit_code,
            1);
  EXPECT_EQ(RunIn(dir, "audit '" + LayoutPath("ghobadi2020-config3.json") + "' --strict").exit_code,
            0);
}

TEST(AuditCommand, GuardRailForLargeLayouts) {
  const TempDir dir;
  std::string thrusters;
  for (int i = 0; i < 31; ++i) {
    thrusters += std::string(i ? "," : "") + "{\"torque_arm_m\": [" + std::to_string(i % 3 == 0) +
                 ", " + std::to_string(i % 3 == 1) + ", " + std::to_string(i % 3 == 2) + "]}";
  }
  const std::string layout =
      dir.Write("big.json",
                "{\"format\": \"thrustspace-layout/1\", \"defaults\": {\"max_thrust_N\": 1}, "
                "\"thrusters\": [" +
                    thrusters + "]}");
  const CliResult refused = RunIn(dir, "audit '" + layout + "'");
  EXPECT_EQ(refused.exit_code, 3);
  EXPECT_THAT(refused.err, HasSubstr("--max-failures"));
  EXPECT_THAT(refused.err, HasSubstr("reliability"));
  EXPECT_EQ(RunIn(dir, "audit '" + layout + "' --max-failures 2 --json").exit_code, 0);
}

TEST(AuditCommand, BadOutputPathExits3WithoutWork) {
  const TempDir dir;
  const CliResult r = RunIn(dir, "audit '" + LayoutPath("ghobadi2020-config2.json") +
                                     "' --jsonl /nonexistent/folder/out.jsonl");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("/nonexistent/folder/out.jsonl"));
  EXPECT_TRUE(r.out.empty());
}

TEST(AuditCommand, BatchRefusesPerSubsetFiles) {
  const TempDir dir;
  const CliResult r =
      RunIn(dir, "audit '" + LayoutPath("ghobadi2020-config2.json") + "' '" +
                     LayoutPath("ghobadi2020-config3.json") + "' --jsonl '" + dir.File("x") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.File("x")));
}

TEST(AuditCommand, InterruptLeavesNoHalfWrittenFile) {
  const TempDir dir;
  // 22 generic thrusters: 4 M subsets, long enough to be interrupted once it has started.
  std::string thrusters;
  for (int i = 0; i < 22; ++i) {
    const double a = 0.7 * i + 0.1, b = 1.3 * i * i + 0.2;
    thrusters += std::string(i ? "," : "") + "{\"torque_arm_m\": [" + std::to_string(std::cos(a)) +
                 ", " + std::to_string(std::sin(a) * std::cos(b)) + ", " +
                 std::to_string(std::sin(a) * std::sin(b)) + "]}";
  }
  const std::string layout =
      dir.Write("long.json",
                "{\"format\": \"thrustspace-layout/1\", \"defaults\": {\"max_thrust_N\": 1}, "
                "\"thrusters\": [" +
                    thrusters + "]}");
  const std::string out = dir.File("out.jsonl");
  // The sign that the handler is in place is the temporary output file, created after it (a
  // background job of a non-interactive sh starts with SIGINT ignored until the audit installs its
  // handler): wait for that file, however slow the machine, then interrupt. The loop ends when the
  // file appears or the audit has exited.
  const std::string script = "'" + std::string(THRUSTSPACE_CLI) + "' audit '" + layout +
                             "' --jsonl '" + out + "' 2>'" + dir.File("err") +
                             "' & pid=$!; while kill -0 $pid 2>/dev/null && "
                             "[ -z \"$(ls -a '" +
                             dir.path().string() +
                             "' | grep -F .tmp.)\" ]; do sleep 0.01; done; "
                             "kill -INT $pid; wait $pid; echo $?";
  FILE* pipe = ::popen(script.c_str(), "r");  // popen runs the script with sh
  ASSERT_NE(pipe, nullptr);
  char buffer[64] = {};
  const std::size_t n = std::fread(buffer, 1, sizeof buffer - 1, pipe);
  ::pclose(pipe);
  EXPECT_EQ(std::string(buffer, n), "130\n");
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos);
  }
}

// audit --pure (issue 18 item 4): the pure sets after every failure subset, both exact methods
// compared with --verify, per-subset records in --jsonl.
TEST(AuditCommand, PureTorqueAfterFailures) {
  const TempDir dir;
  const std::string jsonl = dir.File("pure.jsonl");
  const CliResult r = RunIn(dir, "audit '" + LayoutPath("spheres.json") +
                                     "' --pure torque --max-failures 2 --tolerate 1 --sphere 0.01 "
                                     "--verify --json --jsonl '" +
                                     jsonl + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json a = json::parse(r.out);
  EXPECT_EQ(a["pure"], "torque");
  ASSERT_EQ(a["by_failures"].size(), 3u);
  EXPECT_EQ(a["by_failures"][1]["subsets"], 12);
  EXPECT_EQ(a["by_failures"][2]["subsets"], 66);
  EXPECT_EQ(a["sphere_covered"], false);  // one lost jet leaves 0 on the boundary
  EXPECT_EQ(a["required_thrust_N"], nullptr);
  EXPECT_EQ(a["verified_subsets"], 73);  // the 6 pairs of one class leave W flat
  int lines = 0;
  std::ifstream in(jsonl);
  for (std::string line; std::getline(in, line); ++lines) {
    EXPECT_TRUE(json::parse(line).contains("status"));
  }
  EXPECT_EQ(lines, 79);
  // The example bus has no pure torque about z: every subset's slice is flat; --strict says so.
  const CliResult bus = RunIn(dir, "audit '" + LayoutPath("example-bus-geometric.json") +
                                       "' --pure torque --max-failures 1 --strict");
  EXPECT_EQ(bus.exit_code, 1);
  EXPECT_THAT(bus.out, HasSubstr("NOT covered; no thrust covers it"));
  const CliResult bad =
      RunIn(dir, "audit '" + LayoutPath("spheres.json") + "' --pure torque --space force");
  EXPECT_EQ(bad.exit_code, 3);
}

// The active-states chart draws every number of failures the audit visited (it stopped at the
// first two bins without active states: configuration 1 lost 14 to 18 failures): the "subsets"
// bars (first palette colour) counted along the row above the frame's bottom.
TEST(AuditCommand, ActiveStatesChartDrawsEveryBin) {
  const TempDir dir;
  for (const auto& [file, bins] :
       {std::pair{"ghobadi2020-config1.json", 19}, std::pair{"ghobadi2020-config3.json", 9},
        std::pair{"spheres.json", 13}, std::pair{"shuttle-rcs-like.json", 3}}) {
    SCOPED_TRACE(file);
    const std::string png = dir.File(std::string(file) + ".png");
    // The Shuttle-like layout's audit counts events: at most 2 here, so bins 0, 1, 2.
    const std::string bound =
        std::string(file) == "shuttle-rcs-like.json" ? " --max-failures 2" : "";
    ASSERT_EQ(RunIn(dir, "audit '" + LayoutPath(file) + "' --plot '" + png + "'" + bound).exit_code,
              0);
    const render::Image image = render::image_from_png(ReadBytes(png));
    const int y = image.height - 64 - 1;
    int runs = 0;
    bool inside = false;
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)];
      const bool bar = p[0] < 8 && std::abs(p[1] - 114) < 8 && std::abs(p[2] - 178) < 8;
      runs += bar && !inside;
      inside = bar;
    }
    EXPECT_EQ(runs, bins);
  }
}

// The 44-jet Shuttle-like layout: every combination of at most two events (jets off and stuck on,
// manifolds, pods), the fault-tolerance verdict and its counterexample, records naming events.
TEST(AuditCommand, EventAuditOfTheShuttleLikeLayout) {
  const TempDir dir;
  const std::string jsonl = dir.File("events.jsonl");
  const CliResult r = RunIn(dir, "audit '" + LayoutPath("shuttle-rcs-like.json") +
                                     "' --max-failures 2 --json --jsonl '" + jsonl + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = json::parse(r.out);
  EXPECT_EQ(s["counting"], "events");
  EXPECT_EQ(s["events"].size(), 100u);
  // 100 events; pairs leave out the 38 pairs of one jet's two modes: C(100, 2) - 38.
  EXPECT_EQ(s["subsets_by_failures"], json({1, 100, 4950 - 38}));
  EXPECT_EQ(s["fault_tolerance"]["level"], 1);
  EXPECT_EQ(s["fault_tolerance"]["checked_up_to"], 2);
  EXPECT_EQ(s["fault_tolerance"]["criterion"], "sphere");
  EXPECT_EQ(s["fault_tolerance"]["required"], 2);
  EXPECT_EQ(s["fault_tolerance"]["met"], false);
  EXPECT_EQ(s["fault_tolerance"]["counterexample"], json({"group:forward", "group:left"}));
  const std::vector<std::string> lines = Lines(jsonl);
  ASSERT_EQ(lines.size(), 5013u);
  int stuck = 0, isolated = 0;
  for (const std::string& line : lines) {
    const json rec = json::parse(line);
    for (const auto& e : rec["failed"]) stuck += e.get<std::string>().ends_with(":on") ? 1 : 0;
    isolated += rec["isolated"].empty() ? 0 : 1;
  }
  EXPECT_GT(stuck, 3000);
  EXPECT_GT(isolated, 100);
  EXPECT_EQ(
      RunIn(dir, "audit '" + LayoutPath("shuttle-rcs-like.json") + "' --max-failures 2 --strict")
          .exit_code,
      1);
  const CliResult text =
      RunIn(dir, "audit '" + LayoutPath("shuttle-rcs-like.json") + "' --max-failures 1");
  EXPECT_THAT(text.out, HasSubstr("fault tolerance at least 1"));
  EXPECT_THAT(text.out, HasSubstr("mission asks fault tolerance 2: NOT met"));
}

// A stuck-on jet that its partner only just cancels: catastrophic without a valve, tolerated with
// one (the manifold's loss), through the layout file and --strict.
TEST(AuditCommand, IsolatingValveMeetsTheFaultTolerance) {
  for (bool isolates : {false, true}) {
    const TempDir dir;
    const std::string layout =
        dir.Write("valve.json",
                  std::string(R"({"format": "thrustspace-layout/1", "defaults": {"max_thrust_N": 1},
      "mission": {"required_torque_Nm": 0.25, "fault_tolerance": 1},
      "thrusters": [
        {"id": "A", "torque_arm_m": [1, 0, 0], "failure_modes": ["off", "on"]},
        {"id": "B", "torque_arm_m": [1, 0, 0]},
        {"id": "C", "torque_arm_m": [-0.5, 0, 0]}, {"id": "D", "torque_arm_m": [-0.5, 0, 0]},
        {"id": "E", "torque_arm_m": [0, 1, 0]}, {"id": "F", "torque_arm_m": [0, 1, 0]},
        {"id": "G", "torque_arm_m": [0, -1, 0]}, {"id": "H", "torque_arm_m": [0, -1, 0]},
        {"id": "I", "torque_arm_m": [0, 0, 1]}, {"id": "J", "torque_arm_m": [0, 0, 1]},
        {"id": "K", "torque_arm_m": [0, 0, -1]}, {"id": "L", "torque_arm_m": [0, 0, -1]}],
      "failure_groups": [{"id": "M1", "kind": "manifold", "thrusters": ["A", "E"],
                          "isolates": )") +
                      (isolates ? "true" : "false") + "}]}");
    const CliResult r = RunIn(dir, "audit '" + layout + "' --max-failures 1 --json --strict");
    EXPECT_EQ(r.exit_code, isolates ? 0 : 1) << r.err;
    const json s = json::parse(r.out);
    EXPECT_EQ(s["fault_tolerance"]["level"], isolates ? 1 : 0);
    EXPECT_EQ(s["fault_tolerance"]["counterexample"], isolates ? json(nullptr) : json({"A:on"}));
    // ams shows the stuck-on set: zero torque on its boundary.
    const CliResult ams = RunIn(dir, "ams '" + layout + "' --fail A:on --json");
    ASSERT_EQ(ams.exit_code, 0) << ams.err;
    const json set = json::parse(ams.out);
    EXPECT_EQ(set["stuck_on"], json({"A"}));
    EXPECT_EQ(set["origin_interior"], false);
    EXPECT_EQ(set["inscribed_radius"], 0.0);
    const json isolated =
        json::parse(RunIn(dir, "ams '" + layout + "' --fail group:M1 --json").out);
    EXPECT_EQ(isolated["failed"], json({"A", "E"}));
    EXPECT_EQ(isolated["inscribed_radius"], 1.0);
  }
}

// An inhibit mode through --mode: the docking mode's jets are gone in audit and ams alike, and
// its own sphere applies.
TEST(AuditCommand, ModeRemovesItsInhibitedJets) {
  const TempDir dir;
  const std::string path = LayoutPath("shuttle-rcs-like.json");
  const json mode =
      json::parse(RunIn(dir, "audit '" + path + "' --mode docking --max-failures 1 --json").out);
  EXPECT_EQ(mode["thrusters"], 40);
  EXPECT_EQ(mode["sphere_radius"], 5000.0);
  EXPECT_EQ(mode["fault_tolerance"]["level"], 0);
  EXPECT_EQ(mode["fault_tolerance"]["counterexample"], json({"group:left"}));
  const json ams = json::parse(RunIn(dir, "ams '" + path + "' --mode docking --json").out);
  const json nominal = json::parse(RunIn(dir, "ams '" + path + "' --json").out);
  EXPECT_LT(ams["inscribed_radius"].get<double>(), nominal["inscribed_radius"].get<double>());
  // The mode's set equals failing its jets.
  const json failed =
      json::parse(RunIn(dir, "ams '" + path + "' --fail FU1,FU2,FU3,FU4 --json").out);
  EXPECT_EQ(ams["volume"], failed["volume"]);
  EXPECT_EQ(ams["inscribed_radius"], failed["inscribed_radius"]);
}

// The subset audit gives the verdict too: configuration 3 keeps the 0.1 N·m sphere after any two
// failures, not after three.
TEST(AuditCommand, SubsetAuditGivesTheFaultTolerance) {
  const TempDir dir;
  const json s =
      json::parse(RunIn(dir, "audit '" + LayoutPath("ghobadi2020-config3.json") + "' --json").out);
  EXPECT_EQ(s["fault_tolerance"]["level"], 2);
  EXPECT_EQ(s["fault_tolerance"]["checked_up_to"], 8);
  EXPECT_EQ(s["fault_tolerance"]["counterexample"].size(), 3u);
}

}  // namespace
}  // namespace thrustspace::testing
