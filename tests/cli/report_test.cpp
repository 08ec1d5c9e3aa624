// `thrustspace report`, the main job, end to end; its HTML checked in headless Chromium.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/cli/cli_run.h"
#include "tests/cli/folder_snapshot.h"
#include "tests/test_support.h"

namespace thrustspace::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string Report(const TempDir& dir, const std::string& layout, const std::string& name) {
  const std::string out = dir.File(name);
  const CliResult r =
      RunIn(dir, "report '" + LayoutPath(layout) + "' --out '" + out + "' --json --progress");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["report"], out + "/report.html");
  EXPECT_THAT(r.err, HasSubstr("report: audit"));  // progress on stderr when asked
  return out;
}

// Progress reaches stderr only on a terminal or with --progress: a captured log stays clean.
TEST(ReportCommand, NoProgressInACapturedLogUnlessAsked) {
  const TempDir dir;
  const std::string layout = LayoutPath("ghobadi2020-config3.json");
  const CliResult quiet = RunIn(dir, "report '" + layout + "' --out '" + dir.File("a") + "'");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  const CliResult silenced =
      RunIn(dir, "--progress report '" + layout + "' --out '" + dir.File("b") + "' --quiet");
  EXPECT_EQ(silenced.exit_code, 2) << "--progress and --quiet exclude each other";
  const CliResult asked =
      RunIn(dir, "--progress report '" + layout + "' --out '" + dir.File("c") + "'");
  ASSERT_EQ(asked.exit_code, 0) << asked.err;
  EXPECT_THAT(asked.err, HasSubstr("report: layout\n"));
}

TEST(ReportCommand, Config3HasEverySectionAndFigure) {
  const TempDir dir;
  const std::string out = Report(dir, "ghobadi2020-config3.json", "r");
  const json report = json::parse(ReadBytes(out + "/report.json"));
  EXPECT_EQ(report["format"], "thrustspace-report/1");
  EXPECT_EQ(report["audit"]["redundancy_level"], 2);
  EXPECT_EQ(report["audit"]["active_states_by_failures"],
            json::parse("[1, 8, 28, 40, 20, 0, 0, 0, 0]"));
  EXPECT_NEAR(report["reliability"]["layout_reliability"].get<double>(), 0.999105, 5e-7);
  EXPECT_EQ(report["simulation"]["verdict"], "pass");
  EXPECT_EQ(report["allocators"].size(), 6u);
  std::vector<std::string> expected = {"active-states.png",     "reliability.png",
                                       "allocators.png",        "simulation-euler.png",
                                       "simulation-rates.png",  "simulation-propellant.png",
                                       "simulation-firings.png"};
#ifdef THRUSTSPACE_HAS_OSMESA
  for (const char* f : {"layout.png", "ams.png", "ams-worst-double-failure.png", "ams-pinv.png"}) {
    expected.push_back(f);
  }
  EXPECT_EQ(report["audit"]["worst_double_failure"], json::parse(R"(["2", "3"])"));
#endif
  const std::string html = ReadBytes(out + "/report.html");
  const std::string md = ReadBytes(out + "/report.md");
  for (const std::string& f : expected) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
    EXPECT_NE(std::find(report["figures"].begin(), report["figures"].end(), f),
              report["figures"].end())
        << f;
    EXPECT_THAT(html, HasSubstr("src=\"" + f + "\""));
    EXPECT_THAT(md, HasSubstr("](" + f + ")"));
  }
  for (const auto& f : report["figures"])
    EXPECT_TRUE(fs::exists(out + "/" + f.get<std::string>())) << f;
  EXPECT_THAT(md, HasSubstr("Redundancy level 2 (mission asks 2: met)"));
}

TEST(ReportCommand, SameInputSameBytes) {
  const TempDir dir;
  const std::string a = Report(dir, "ghobadi2020-config2.json", "a");
  const std::string b = Report(dir, "ghobadi2020-config2.json", "b");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(a)) {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(ReadBytes(entry.path().string()), ReadBytes(b + "/" + name)) << name;
    ++files;
  }
  EXPECT_GT(files, 8);
}

TEST(ReportCommand, LayoutsWithoutInertiaOrRatesStillReport) {
  const TempDir dir;
  const std::string layout =
      dir.Write("bare.json",
                R"({"format": "thrustspace-layout/1", "defaults": {"max_thrust_N": 1},
          "thrusters": [{"torque_arm_m": [1, 0, 0]}, {"torque_arm_m": [-1, 0, 0]},
                        {"torque_arm_m": [0, 1, 0]}, {"torque_arm_m": [0, -1, 0]},
                        {"torque_arm_m": [0, 0, 1]}, {"torque_arm_m": [0, 0, -1]}]})");
  const CliResult r = RunIn(dir, "report '" + layout + "' --out '" + dir.File("r") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json report = json::parse(ReadBytes(dir.File("r/report.json")));
  EXPECT_THAT(report["simulation"]["skipped"].get<std::string>(), HasSubstr("inertia"));
  EXPECT_THAT(report["reliability"]["skipped"].get<std::string>(), HasSubstr("mission.duration_s"));
  EXPECT_EQ(report["audit"]["redundancy_level"], 0);
  // A skipped section names what to add to the layout, never a flag report does not take (it
  // said "(or --duration)").
  std::string md = ReadBytes(dir.File("r/report.md"));
  for (std::size_t at = md.find("---"); at != std::string::npos; at = md.find("---")) {
    md.erase(at, 3);  // the tables' Markdown rules
  }
  EXPECT_EQ(md.find("--"), std::string::npos) << md;
  EXPECT_THAT(report.dump(), ::testing::Not(HasSubstr("(or --")));
}

// --strict: a verdict of the report not met (here the mission's redundancy level 1 of a layout
// with level 0) exits 1, after the whole report is written; met or not asked, 0.
TEST(ReportCommand, StrictExitsOneAfterWritingWhenAVerdictIsNotMet) {
  const TempDir dir;
  const std::string layout =
      dir.Write("six.json",
                R"({"format": "thrustspace-layout/1", "defaults": {"max_thrust_N": 1},
          "mission": {"redundancy_level": 1},
          "thrusters": [{"torque_arm_m": [1, 0, 0]}, {"torque_arm_m": [-1, 0, 0]},
                        {"torque_arm_m": [0, 1, 0]}, {"torque_arm_m": [0, -1, 0]},
                        {"torque_arm_m": [0, 0, 1]}, {"torque_arm_m": [0, 0, -1]}]})");
  CliResult r = RunIn(dir, "report '" + layout + "' --out '" + dir.File("lax") + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = RunIn(dir, "report '" + layout + "' --strict --out '" + dir.File("strict") + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(fs::exists(dir.File("strict/report.html")));
  EXPECT_THAT(ReadBytes(dir.File("strict/report.md")), HasSubstr("NOT met"));
}

// Issue 25: a failed re-run into an existing report folder (an injected write or rename fault, a
// signal in the middle) leaves the previous report exactly as it was.
TEST(ReportCommand, PreviousReportSurvivesInjectedFaults) {
  const TempDir dir;
  const std::string config3 = "'" + LayoutPath("ghobadi2020-config3.json") + "'";
  const std::string target = dir.File("r");
  ASSERT_EQ(RunIn(dir, "report " + config3 + " --out '" + target + "'").exit_code, 0);
  const std::map<std::string, std::string> before = Snapshot(target);
  const int files = static_cast<int>(before.size());
  ASSERT_GE(files, 10);
  for (const std::string& fault :
       {std::string("write:1"), "write:" + std::to_string(files), std::string("rename:1"),
        "signal:" + std::to_string(files / 2)}) {
    SCOPED_TRACE(fault);
    const CliResult r = RunIn(dir, "report " + config3 + " --out '" + target + "'",
                              "THRUSTSPACE_INJECT_FAULT=" + fault);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(Snapshot(target), before) << "report.html would point at missing figures";
    EXPECT_TRUE(Temporaries(dir.path().string()).empty());
  }
}

TEST(ReportCommand, BadOutputFolderLeavesNothing) {
  const TempDir dir;
  const CliResult r = RunIn(dir, "report '" + LayoutPath("ghobadi2020-config3.json") + "' --out '" +
                                     dir.File("missing/r") + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("--out: expected an output folder whose parent exists"));
  EXPECT_FALSE(fs::exists(dir.File("missing")));
  // --samples has one range for every command (cli/shared_options.h): a usage error, exit 2.
  const CliResult few = RunIn(dir, "report '" + LayoutPath("ghobadi2020-config3.json") +
                                       "' --out '" + dir.File("r") + "' --samples 3");
  EXPECT_EQ(few.exit_code, 2);
  EXPECT_THAT(few.err, HasSubstr("--samples"));
  EXPECT_FALSE(fs::exists(dir.File("r")));
}

#ifdef THRUSTSPACE_CHROMIUM
// Loads report.html in headless Chromium: the page's own check reports how many images decoded.
std::string ImagesLoaded(const TempDir& dir, const std::string& html) {
  const std::string command = std::string("'") + THRUSTSPACE_CHROMIUM +
                              "' --headless --no-sandbox --disable-gpu --dump-dom 'file://" + html +
                              "' 2> '" + dir.File("chromium.txt") + "'";
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string dom;
  char buffer[4096];
  std::size_t n;
  while (pipe && (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) dom.append(buffer, n);
  if (pipe) ::pclose(pipe);
  const std::string key = "data-images-loaded=\"";
  const std::size_t at = dom.find(key);
  return at == std::string::npos
             ? ""
             : dom.substr(at + key.size(), dom.find('"', at + key.size()) - at - key.size());
}
#endif

TEST(ReportCommand, EveryImageLoadsInHeadlessChromium) {
#ifndef THRUSTSPACE_CHROMIUM
  GTEST_SKIP() << "no chromium on this machine (Debian package `chromium`)";
#else
  const TempDir dir;
  const std::string out = Report(dir, "ghobadi2020-config3.json", "r");
  const json report = json::parse(ReadBytes(out + "/report.json"));
  const std::string all = std::to_string(report["figures"].size());
  EXPECT_EQ(ImagesLoaded(dir, out + "/report.html"), all + "/" + all);
  // The check can fail: a missing figure is seen as not loaded.
  fs::remove(out + "/allocators.png");
  EXPECT_EQ(ImagesLoaded(dir, out + "/report.html"),
            std::to_string(report["figures"].size() - 1) + "/" + all);
#endif
}

}  // namespace
}  // namespace thrustspace::testing
