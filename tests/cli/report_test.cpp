// `thrustspace report`, the main job, end to end; its HTML checked in headless Chromium.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "render/image.h"
#include "tests/cli/cli_run.h"
#include "tests/cli/folder_snapshot.h"
#include "tests/test_support.h"

namespace thrustspace::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string Report(const TempDir& dir, const std::string& layout, const std::string& name) {
  const std::string out = dir.File(name);
  const CliResult r =
      RunIn(dir, "report '" + LayoutPath(layout) + "' --out '" + out + "' --json --progress" +
                     " --policy-cache '" + THRUSTSPACE_TEST_POLICY_CACHE + "'");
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
  std::vector<std::string> expected = {"active-states.png",      "reliability.png",
                                       "allocators.png",         "simulation-euler.png",
                                       "simulation-rates.png",   "simulation-propellant.png",
                                       "simulation-firings.png", "fail-all.png"};
  // Issue 22: the closed loop under every subset of at most two failures (the mission's level),
  // where {1,5} and {5,8} fail although the static set keeps the sphere.
  const json& sweep = report["closed_loop_failures"];
  EXPECT_EQ(sweep["max_failures"], 2);
  EXPECT_EQ(sweep["runs"], 37);
  EXPECT_EQ(sweep["passed"], 35);
  ASSERT_EQ(sweep["disagreements"].size(), 2u);
  EXPECT_EQ(sweep["disagreements"][0]["failed"], json::parse(R"(["1", "5"])"));
  EXPECT_EQ(sweep["disagreements"][1]["failed"], json::parse(R"(["5", "8"])"));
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
  // said "(or --duration)"; TextNamesOnlyFlagsThatExist checks every flag the text names).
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
// Headless Chromium on a page: its DOM after load (and the page's scripts ran), or a screenshot.
// WebGL runs on SwiftShader, Chromium's software GL. The browser's own log is in `log`.
struct Browser {
  const TempDir& dir;
  std::string log;

  std::string Run(const std::string& html, const std::string& action, int width, int height) {
    const std::string log_file = dir.File("chromium.txt");
    const std::string command =
        std::string("'") + THRUSTSPACE_CHROMIUM +
        "' --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader "
        "--hide-scrollbars --enable-logging=stderr --v=0 --window-size=" +
        std::to_string(width) + "," + std::to_string(height) + " " + action + " 'file://" + html +
        "' 2> '" + log_file + "'";
    FILE* pipe = ::popen(command.c_str(), "r");
    std::string out;
    char buffer[4096];
    std::size_t n;
    while (pipe && (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
    if (pipe) ::pclose(pipe);
    log = ReadBytes(log_file);
    return out;
  }
  std::string Dom(const std::string& html) { return Run(html, "--dump-dom", 1200, 900); }
};

// The value of the first attribute `name` in `dom` after position `from`.
std::string Attribute(const std::string& dom, const std::string& name, std::size_t from = 0) {
  const std::string key = name + "=\"";
  const std::size_t at = dom.find(key, from);
  return at == std::string::npos
             ? ""
             : dom.substr(at + key.size(), dom.find('"', at + key.size()) - at - key.size());
}

// Messages that the page wrote to the console (errors, warnings, logs); the GL driver's
// performance notes about reading pixels back are not the page's.
std::vector<std::string> ConsoleMessages(const std::string& log) {
  std::vector<std::string> out;
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("CONSOLE") != std::string::npos &&
        line.find("GL Driver Message") == std::string::npos) {
      out.push_back(line);
    }
  }
  return out;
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
  Browser browser{dir, ""};
  EXPECT_EQ(Attribute(browser.Dom(out + "/report.html"), "data-images-loaded"), all + "/" + all);
  // The check can fail: a missing figure is seen as not loaded.
  fs::remove(out + "/allocators.png");
  EXPECT_EQ(Attribute(browser.Dom(out + "/report.html"), "data-images-loaded"),
            std::to_string(report["figures"].size() - 1) + "/" + all);
#endif
}

// Issue 19 item 1: each 3-D figure of the report is also an interactive three.js view of the same
// scene. In headless Chromium the page loads without console messages, every viewer draws, and
// its canvas (found by the rectangle the page reports, read back from a screenshot of the whole
// page) holds a drawing, not a blank; a missing geometry file is said in its viewer.
TEST(ReportCommand, InteractiveViewersDrawInHeadlessChromium) {
#ifndef THRUSTSPACE_CHROMIUM
  GTEST_SKIP() << "no chromium on this machine (Debian package `chromium`)";
#else
  for (const char* layout : {"ghobadi2020-config3.json", "spheres.json"}) {
    SCOPED_TRACE(layout);
    const TempDir dir;
    const std::string out = Report(dir, layout, "r");
    const json report = json::parse(ReadBytes(out + "/report.json"));
    ASSERT_TRUE(report["viewers"].contains("scenes")) << report["viewers"].dump();
    const std::size_t viewers = report["viewers"]["scenes"].size();
    EXPECT_GE(viewers, 4u);  // layout, AMS, worst double failure, pinv (and the pure sets)
    const std::string all = std::to_string(viewers);
    Browser browser{dir, ""};
    const std::string dom = browser.Dom(out + "/report.html");
    EXPECT_EQ(Attribute(dom, "data-viewers"), all + "/" + all);
    EXPECT_EQ(Attribute(dom, "data-viewer-errors"), "");
    EXPECT_THAT(ConsoleMessages(browser.log), ::testing::IsEmpty());

    // The screenshot: the page as tall as it is, each viewer's canvas where the page says it is.
    const int height = std::stoi("0" + Attribute(dom, "data-page-height"));
    ASSERT_GT(height, 900);
    browser.Run(out + "/report.html", "--screenshot='" + dir.File("page.png") + "'", 1200, height);
    const render::Image page = render::image_from_png(ReadBytes(dir.File("page.png")));
    ASSERT_EQ(page.width, 1200);
    fs::create_directories(THRUSTSPACE_SCREENSHOT_DIR);
    fs::copy_file(dir.File("page.png"),
                  std::string(THRUSTSPACE_SCREENSHOT_DIR) + "/report-" +
                      std::string(layout).substr(0, std::string(layout).size() - 5) + ".png",
                  fs::copy_options::overwrite_existing);
    std::size_t checked = 0;
    for (std::size_t at = dom.find("data-rect="); at != std::string::npos;
         at = dom.find("data-rect=", at + 1)) {
      int x = 0, y = 0, w = 0, h = 0;
      ASSERT_EQ(std::sscanf(Attribute(dom, "data-rect", at).c_str(), "%d,%d,%d,%d", &x, &y, &w, &h),
                4);
      ASSERT_LE(x + w, page.width);
      ASSERT_LE(y + h, page.height);
      std::size_t drawn = 0;
      std::set<int> colours;
      for (int row = y + 2; row < y + h - 2; ++row) {
        for (int col = x + 2; col < x + w - 2; ++col) {
          const uint8_t* p = &page.rgb[3 * (static_cast<std::size_t>(row) * page.width + col)];
          if (p[0] < 235 || p[1] < 235 || p[2] < 235) ++drawn;
          colours.insert((p[0] >> 4) << 8 | (p[1] >> 4) << 4 | (p[2] >> 4));
        }
      }
      EXPECT_GT(drawn, static_cast<std::size_t>(w * h / 100)) << "viewer at " << x << "," << y;
      EXPECT_GE(colours.size(), 4u) << "viewer at " << x << "," << y;
      ++checked;
    }
    EXPECT_EQ(checked, viewers);

    // A missing geometry file is said in its viewer; the others still draw.
    fs::remove(out + "/ams.scene.js");
    const std::string missing = browser.Dom(out + "/report.html");
    EXPECT_EQ(Attribute(missing, "data-viewers"), std::to_string(viewers - 1) + "/" + all);
    EXPECT_THAT(missing, HasSubstr("Geometry file ams.scene.js is missing"));
    EXPECT_THAT(missing, HasSubstr("data-state=\"missing\""));
  }
#endif
}

// Issue 19 item 4: the report covers the layout it is given. SPHERES gets paper 2's 6-DOF run
// (policies from the cache) and the 6-D wrench set, the same numbers `ams --space wrench` gives.
TEST(ReportCommand, SpheresReportHasTheSixDofRunAndTheWrenchSet) {
  const TempDir dir;
  const std::string out = Report(dir, "spheres.json", "r");
  const json report = json::parse(ReadBytes(out + "/report.json"));
  ASSERT_TRUE(report.contains("six_dof"));
  EXPECT_TRUE(fs::exists(out + "/six-dof.csv"));
  EXPECT_TRUE(fs::exists(out + "/six-dof-trajectory.png"));
  ASSERT_TRUE(report.contains("wrench"));
  const CliResult ams =
      RunIn(dir, "ams '" + LayoutPath("spheres.json") + "' --space wrench --json");
  ASSERT_EQ(ams.exit_code, 0);
  const json wrench = json::parse(ams.out);
  EXPECT_EQ(report["wrench"]["vertex_count"], wrench["vertex_count"]);
  EXPECT_EQ(report["wrench"]["facets"], wrench["facet_count"]);
  EXPECT_EQ(report["wrench"]["volume"], wrench["volume"]);
  EXPECT_EQ(report["wrench"]["inscribed_radius"], wrench["inscribed_radius"]);
  bool six_dof_verdict = false;
  for (const json& v : report["summary"]) six_dof_verdict |= v["verdict"] == "Closed loop (6-DOF)";
  EXPECT_TRUE(six_dof_verdict);
  const std::string md = ReadBytes(out + "/report.md");
  EXPECT_THAT(md, HasSubstr("## 6-DOF run (paper 2)"));
  EXPECT_THAT(md, HasSubstr("## Wrench space (6-D)"));
}

// Every flag the report's text names (skipped sections, the commands beside the figures) is one
// that `report` or the named command accepts: no "(or --duration)" for a flag report lacks.
TEST(ReportCommand, TextNamesOnlyFlagsThatExist) {
  const TempDir dir;
  const CliResult help = RunIn(dir, "report --help");
  for (const char* layout : {"spheres.json", "ghobadi2020-config3.json", "example-bus.json"}) {
    SCOPED_TRACE(layout);
    const std::string md = ReadBytes(Report(dir, layout, layout) + "/report.md");
    std::istringstream lines(md);
    for (std::string line; std::getline(lines, line);) {
      if (line.find("thrustspace ") != std::string::npos) continue;  // a command: checked below
      for (std::size_t at = line.find("--"); at != std::string::npos;
           at = line.find("--", at + 2)) {
        std::size_t end = at + 2;
        while (end < line.size() &&
               (std::isalnum(static_cast<unsigned char>(line[end])) || line[end] == '-')) {
          ++end;
        }
        if (end == at + 2 || !std::isalpha(static_cast<unsigned char>(line[at + 2]))) continue;
        EXPECT_THAT(help.out, HasSubstr(line.substr(at, end - at))) << line;
      }
    }
  }
}

// Runs each figure's "Alone:" command of `md` (the report in `out`) and expects the same bytes;
// returns how many it ran.
int ReproduceFigures(const TempDir& dir, const std::string& out, const std::string& md) {
  std::istringstream lines(md);
  int reproduced = 0;
  for (std::string line; std::getline(lines, line);) {
    const std::string prefix = "`thrustspace ";
    if (line.rfind(prefix, 0) != 0) continue;
    std::string command = line.substr(prefix.size(), line.size() - prefix.size() - 1);
    const std::size_t at = command.rfind(" --out ");
    EXPECT_NE(at, std::string::npos) << command;
    if (at == std::string::npos) continue;
    const std::string file = command.substr(at + 7);
    command = command.substr(0, at) + " --out '" + dir.File("alone-" + file) + "'";
    SCOPED_TRACE(command);
    EXPECT_EQ(RunIn(dir, command).exit_code, 0);
    EXPECT_EQ(ReadBytes(dir.File("alone-" + file)), ReadBytes(out + "/" + file));
    ++reproduced;
  }
  return reproduced;
}

// --fail with a stuck-on jet: the audit is of the other jets' failures with it firing (the exact
// path), reliability says why it is not assessed, the simulation flies it stuck, and each figure's
// own command (with the stuck event) draws the same bytes.
TEST(ReportCommand, StuckOnJetForTheWholeReport) {
#ifndef THRUSTSPACE_HAS_OSMESA
  GTEST_SKIP() << "built without OSMesa: 3-D figures are off";
#else
  const TempDir dir;
  const std::string out = dir.File("r");
  const CliResult r = RunIn(dir, "report '" + LayoutPath("ghobadi2020-config3.json") + "' --out '" +
                                     out + "' --fail 3:on --size 200x200");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json report = json::parse(ReadBytes(out + "/report.json"));
  EXPECT_EQ(report["options"]["stuck_on"], json::array({"3"}));
  EXPECT_EQ(report["options"]["failed"], json::array());
  // Thruster 4 is the one that cancels 3's torque best: losing it breaks the layout at once.
  EXPECT_EQ(report["audit"]["redundancy_level"], 0);
  EXPECT_EQ(report["audit"]["minimal_cut_sets"][0], json::array({"4"}));
  EXPECT_TRUE(report["reliability"].contains("skipped"));
  EXPECT_EQ(report["simulation"]["stuck_on"], json::array({"3"}));
  EXPECT_EQ(report["simulation"]["verdict"], "pass");
  const std::string md = ReadBytes(out + "/report.md");
  EXPECT_THAT(md, HasSubstr("stuck on {3}"));
  EXPECT_THAT(md, HasSubstr("--fail 3:on,1,4 --size 200x200 --out ams-worst-double-failure.png"));
  EXPECT_EQ(ReproduceFigures(dir, out, md), 4);  // layout, AMS, worst double failure, pinv
#endif
}

// The shared options: --fail and --sphere apply to the whole report, and each 3-D figure's
// "Alone:" command draws the same PNG, byte for byte.
TEST(ReportCommand, SharedOptionsAndEachFiguresOwnCommand) {
#ifndef THRUSTSPACE_HAS_OSMESA
  GTEST_SKIP() << "built without OSMesa: 3-D figures are off";
#else
  const TempDir dir;
  const std::string out = dir.File("r");
  const CliResult r = RunIn(dir, "report '" + LayoutPath("ghobadi2020-config3.json") + "' --out '" +
                                     out + "' --fail 2 --sphere 0.05 --size 200x200");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json report = json::parse(ReadBytes(out + "/report.json"));
  EXPECT_EQ(report["options"]["failed"], json::array({"2"}));
  EXPECT_EQ(report["options"]["sphere_radius"], 0.05);
  EXPECT_EQ(report["audit"]["worst_double_failure"], json::array({"1", "3"}));
  const std::string md = ReadBytes(out + "/report.md");
  EXPECT_EQ(ReproduceFigures(dir, out, md), 4);  // layout, AMS, worst double failure, pinv
  EXPECT_THAT(md, HasSubstr("--fail 2,1,3 --sphere 0.05 --size 200x200 --out ams-worst-double"));
  // A bad --fail or --scenario is an error before anything is written.
  const CliResult bad = RunIn(dir, "report '" + LayoutPath("ghobadi2020-config3.json") +
                                       "' --out '" + dir.File("bad") + "' --fail 9");
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_THAT(bad.err, HasSubstr("--fail"));
  const CliResult scenario = RunIn(
      dir, "report '" + LayoutPath("ghobadi2020-config3.json") + "' --out '" + dir.File("bad") +
               "' --scenario '" +
               dir.Write("s.json", R"({"format": "thrustspace-scenario/1", "duration_s": -1})") +
               "'");
  EXPECT_EQ(scenario.exit_code, 3);
  EXPECT_THAT(scenario.err, HasSubstr("duration_s"));
  EXPECT_FALSE(fs::exists(dir.File("bad")));
#endif
}

// Issue 19 item 5: the summary at the top, one row per verdict, coloured by the outcome and linked
// to the section that shows it.
TEST(ReportCommand, SummaryOfVerdictsLinksToTheirSections) {
  const TempDir dir;
  const std::string out = dir.File("r");
  ASSERT_EQ(RunIn(dir, "report '" + LayoutPath("ghobadi2020-config3.json") + "' --out '" + out +
                           "' --fail 2 --sphere 0.05")
                .exit_code,
            0);
  const json report = json::parse(ReadBytes(out + "/report.json"));
  std::vector<std::string> names;
  for (const json& v : report["summary"]) names.push_back(v["verdict"]);
  EXPECT_EQ(names, (std::vector<std::string>{"Redundancy", "Coverage", "Fault tolerance",
                                             "Reliability", "Closed loop (attitude)"}));
  // Config 3 minus thruster 2: level 1 against the mission's 2, the 0.05 sphere covered, not
  // after two more failures ({1,3} leaves 0), R below the 0.995 target, the manoeuvre flies.
  std::vector<json> met;
  for (const json& v : report["summary"]) met.push_back(v["met"]);
  EXPECT_EQ(met, (std::vector<json>{false, true, false, false, true}));
  const std::string html = ReadBytes(out + "/report.html");
  EXPECT_LT(html.find("class=\"summary\""), html.find("<h2"));
  EXPECT_EQ(Count(html, "<tr class=\"not-met\">"), 3);
  for (std::size_t at = html.find("<a href=\"#"); at != std::string::npos;
       at = html.find("<a href=\"#", at + 1)) {
    const std::string anchor = html.substr(at + 10, html.find('"', at + 10) - at - 10);
    EXPECT_THAT(html, HasSubstr("<h2 id=\"" + anchor + "\">")) << anchor;
  }
  EXPECT_THAT(html, HasSubstr("name=\"viewport\""));  // readable on a phone
}

// Issue 20: a layout with failure events and an inhibit mode gets a section per mode with its
// fault-tolerance table, and the worst stuck-on jet drawn; the 6-D sections say why they skip.
TEST(ReportCommand, ShuttleLikeReportHasAFaultToleranceTablePerMode) {
  const TempDir dir;
  const std::string out = Report(dir, "shuttle-rcs-like.json", "r");
  const json report = json::parse(ReadBytes(out + "/report.json"));
  const json& events = report["failure_events"];
  EXPECT_EQ(events["max_failures"], 3);
  ASSERT_EQ(events["modes"].size(), 2u);
  EXPECT_EQ(events["modes"][0]["mode"], nullptr);
  EXPECT_EQ(events["modes"][0]["fault_tolerance"]["level"], 1);
  EXPECT_EQ(events["modes"][0]["fault_tolerance"]["counterexample"],
            json({"group:forward", "group:left"}));
  EXPECT_EQ(events["modes"][1]["mode"], "docking");
  EXPECT_EQ(events["modes"][1]["sphere_radius"], 5000.0);
  EXPECT_EQ(events["modes"][1]["fault_tolerance"]["level"], 0);
  EXPECT_EQ(events["modes"][0]["by_failures"].size(), 4u);
  const std::string md = ReadBytes(out + "/report.md");
  EXPECT_THAT(md, HasSubstr("## Failure events: jets off and stuck on, groups"));
  EXPECT_THAT(md, HasSubstr("## Mode docking: failure events with its jets inhibited"));
  EXPECT_THAT(md, HasSubstr("| events | combinations | covered | worst inscribed radius [N·m] |"));
  EXPECT_THAT(md, HasSubstr("| Fault tolerance over events | NOT met |"));
  EXPECT_THAT(md, HasSubstr("| Fault tolerance, mode docking | NOT met |"));
  EXPECT_EQ(Count(md, "Skipped in the report:"), 2) << "the wrench and pure sections, 44 jets";
#ifdef THRUSTSPACE_HAS_OSMESA
  EXPECT_TRUE(fs::exists(out + "/ams-worst-stuck-on.png"));
  EXPECT_TRUE(events["worst_stuck_on"].get<std::string>().ends_with(":on"));
  EXPECT_THAT(md, HasSubstr("--fail " + events["worst_stuck_on"].get<std::string>()));
#endif
}

// Every file under `folder` (relative path -> bytes).
std::map<std::string, std::string> TreeSnapshot(const std::string& folder) {
  std::map<std::string, std::string> out;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    out[std::filesystem::relative(entry.path(), folder).string()] =
        ReadBytes(entry.path().string());
  }
  return out;
}

// report FOLDER --out DIR: a batch of reports (DIR/NAME per layout, index.json, index.md); its two
// shards merged in either order write the same folder and stdout byte for byte; a shard of
// another batch (another figure size) is refused; resumed from a checkpoint and under MPI
// (-np 2), the same folder.
TEST(ReportCommand, BatchOfLayoutsShardsMergesAndResumesByteForByte) {
  const TempDir dir;
  std::filesystem::create_directories(dir.File("layouts"));
  const std::vector<const char*> names = {"ghobadi2020-config2.json", "ghobadi2020-config3.json"};
  for (const char* name : names) {
    std::filesystem::copy_file(LayoutPath(name), dir.File(std::string("layouts/") + name));
  }
  const std::string out = dir.File("reports");
  const std::string command =
      "report '" + dir.File("layouts") + "' --out '" + out + "' --size 96x96 --json";
  const CliResult whole = RunIn(dir, command);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const std::map<std::string, std::string> expected = TreeSnapshot(out);
  ASSERT_TRUE(expected.count("index.json"));
  ASSERT_TRUE(expected.count("ghobadi2020-config2/report.html"));
  const nlohmann::json index = nlohmann::json::parse(expected.at("index.json"));
  EXPECT_EQ(index["reports"].size(), names.size());
  EXPECT_EQ(index["reports"][0]["report"], "ghobadi2020-config2/report.html");
  const std::string shard0 = dir.File("r0.shard"), shard1 = dir.File("r1.shard");
  std::filesystem::remove_all(out);
  for (const std::string& file : {shard1, shard0}) {
    const CliResult part = RunIn(dir, command + " --shard " + (file == shard0 ? "0" : "1") +
                                          "/2 --shard-out '" + file + "'");
    ASSERT_EQ(part.exit_code, 0) << part.err;
    EXPECT_EQ(nlohmann::json::parse(part.out)["file"], file);  // --json: stdout is JSON
    EXPECT_FALSE(std::filesystem::exists(out));                // a shard writes its file only
  }
  for (const std::string& shards :
       {"'" + shard0 + "' '" + shard1 + "'", "'" + shard1 + "' '" + shard0 + "'"}) {
    std::filesystem::remove_all(out);
    const CliResult merged = RunIn(dir, "merge " + shards);
    ASSERT_EQ(merged.exit_code, 0) << merged.err;
    EXPECT_EQ(merged.out, whole.out);
    EXPECT_EQ(TreeSnapshot(out), expected);
  }
  // A shard of another batch (its header's figure size changed) is refused.
  std::string other = ReadBytes(shard1);
  other.replace(other.find("96x96"), 5, "64x64");
  const std::string foreign_file = dir.Write("other.shard", other);
  const CliResult foreign = RunIn(dir, "merge '" + shard0 + "' '" + foreign_file + "'");
  EXPECT_EQ(foreign.exit_code, 3);
  EXPECT_THAT(foreign.err, HasSubstr("expected the same options"));
  // --checkpoint: stopped after the first layout (the test aid stands for a kill), nothing in
  // --out; resumed, the same folder.
  std::filesystem::remove_all(out);
  const std::string checkpoint = dir.File("reports.checkpoint");
  const std::string with = command + " --checkpoint '" + checkpoint + "'";
  const CliResult cut = RunIn(dir, with, "THRUSTSPACE_STOP_AFTER_PIECES=1");
  EXPECT_EQ(cut.exit_code, 130) << cut.err;
  EXPECT_THAT(cut.err, HasSubstr("1 of 2 layouts saved"));
  EXPECT_FALSE(std::filesystem::exists(out));
  const CliResult resumed = RunIn(dir, with);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr("1 of 2 layouts done"));
  EXPECT_EQ(resumed.out, whole.out);
  EXPECT_EQ(TreeSnapshot(out), expected);
  EXPECT_FALSE(std::filesystem::exists(checkpoint));
#ifdef THRUSTSPACE_MPIEXEC
  std::filesystem::remove_all(out);
  const std::string mpi = "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '" +
                          std::string(THRUSTSPACE_MPIEXEC) + "' --oversubscribe -np 2 '" +
                          THRUSTSPACE_CLI + "' " + command + " --mpi > '" + dir.File("mpi.out") +
                          "' 2> '" + dir.File("mpi.err") + "'";
  ASSERT_EQ(std::system(mpi.c_str()), 0) << ReadBytes(dir.File("mpi.err"));
  EXPECT_EQ(ReadBytes(dir.File("mpi.out")), whole.out);
  EXPECT_EQ(TreeSnapshot(out), expected);
#endif
}

}  // namespace
}  // namespace thrustspace::testing
