// `thrustspace render` and `thrustspace render-layout` end to end.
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

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// Width and height from a PNG's IHDR chunk.
std::pair<int, int> PngSize(const std::string& png) {
  const auto word = [&](std::size_t at) {
    int v = 0;
    for (int k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(png[at + k]);
    return v;
  };
  return png.size() > 24 ? std::pair{word(16), word(20)} : std::pair{0, 0};
}

#ifndef THRUSTSPACE_HAS_OSMESA
#define SKIP_WITHOUT_OSMESA() GTEST_SKIP() << "built without OSMesa: 3-D figures are off"
#else
#define SKIP_WITHOUT_OSMESA() (void)0
#endif

TEST(RenderCommand, WritesTheFigureDeterministically) {
  SKIP_WITHOUT_OSMESA();
  const TempDir dir;
  const std::string layout = LayoutPath("ghobadi2020-config2.json");
  const std::string a = dir.File("a.png"), b = dir.File("b.png");
  for (const std::string& out : {a, b}) {
    const CliResult r = RunIn(dir, "render '" + layout +
                                       "' --fail 1,8 --allocator lp --sphere 0.1 "
                                       "--view 30,20 --size 640x480 --out '" +
                                       out + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(PngSize(ReadBytes(a)), (std::pair{640, 480}));
  EXPECT_EQ(ReadBytes(a), ReadBytes(b));  // same command, same bytes
  const CliResult nominal = RunIn(dir, "render '" + LayoutPath("ghobadi2020-config3.json") +
                                           "' --allocator pinv --out '" + dir.File("c.png") + "'");
  ASSERT_EQ(nominal.exit_code, 0) << nominal.err;
  EXPECT_EQ(PngSize(ReadBytes(dir.File("c.png"))), (std::pair{1024, 1024}));
  for (const char* view : {"x", "-y", "z"}) {
    const CliResult r = RunIn(dir, "render '" + layout + "' --view " + view +
                                       " --size 200x200 --out '" + dir.File("v.png") + "'");
    EXPECT_EQ(r.exit_code, 0) << view << "\n" << r.err;  // the whole stderr: a sanitizer's report
  }
}

TEST(RenderCommand, LayoutFigureForGeometricSceneAndMatrixLayouts) {
  SKIP_WITHOUT_OSMESA();
  const TempDir dir;
  for (const char* name :
       {"example-bus.json", "example-bus.gltf", "spheres.json", "ghobadi2020-config1.json"}) {
    SCOPED_TRACE(name);
    const std::string out = dir.File(std::string(name) + ".png");
    const CliResult r =
        RunIn(dir, "render-layout '" + LayoutPath(name) + "' --size 400x300 --out '" + out + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(PngSize(ReadBytes(out)), (std::pair{400, 300}));
  }
}

// Like every command, both take --json: a summary of the figure written, and nothing else on
// stdout.
TEST(RenderCommand, JsonSummariesOfWhatWasWritten) {
  SKIP_WITHOUT_OSMESA();
  const TempDir dir;
  const CliResult r =
      RunIn(dir, "render '" + LayoutPath("ghobadi2020-config2.json") +
                     "' --fail 1,8 --size 320x240 --json --out '" + dir.File("a.png") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json a = nlohmann::json::parse(r.out);
  EXPECT_EQ(a["command"], "render");
  EXPECT_EQ(a["file"], dir.File("a.png"));
  EXPECT_EQ(a["bytes"], ReadBytes(dir.File("a.png")).size());
  EXPECT_EQ(a["width_px"], 320);
  EXPECT_EQ(a["height_px"], 240);
  EXPECT_EQ(a["failed"], nlohmann::json::parse(R"(["1", "8"])"));
  EXPECT_EQ(a["sphere_radius"], 0.1);  // mission.required_torque_Nm
  EXPECT_EQ(a["space"], "torque");
  const CliResult l = RunIn(dir, "render-layout '" + LayoutPath("spheres.json") +
                                     "' --size 200x200 --json --out '" + dir.File("l.png") + "'");
  ASSERT_EQ(l.exit_code, 0) << l.err;
  const nlohmann::json b = nlohmann::json::parse(l.out);
  EXPECT_EQ(b["command"], "render-layout");
  EXPECT_EQ(b["thrusters"], 12);
  EXPECT_EQ(b["bytes"], ReadBytes(dir.File("l.png")).size());
}

// render --pure: the exact pure sets drawn (a parallelepiped for SPHERES, the example bus's
// polygon), the sphere coloured by coverage; the figures differ with a failure.
TEST(RenderCommand, PureTorqueFigures) {
  SKIP_WITHOUT_OSMESA();
  const TempDir dir;
  const auto run = [&](const std::string& layout, const std::string& extra,
                       const std::string& file) {
    const CliResult r = RunIn(dir, "render '" + LayoutPath(layout) + "' --pure torque " + extra +
                                       " --size 320x320 --json --out '" + dir.File(file) + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  };
  const nlohmann::json a = run("spheres.json", "--sphere 0.02", "a.png");
  EXPECT_EQ(a["pure"], "torque");
  EXPECT_EQ(a["sphere_radius"], 0.02);
  const nlohmann::json b = run("spheres.json", "--fail 1", "b.png");
  EXPECT_EQ(b["failed"], nlohmann::json::parse(R"(["1"])"));
  EXPECT_NE(ReadBytes(dir.File("a.png")), ReadBytes(dir.File("b.png")));
  // A stuck-on jet: the slice of the shifted wrench set, named in the summary; the coupling
  // figure too.
  const nlohmann::json stuck = run("spheres.json", "--fail 1:on", "s.png");
  EXPECT_EQ(stuck["stuck_on"], nlohmann::json::parse(R"(["1"])"));
  EXPECT_EQ(stuck["failed"], nlohmann::json::array());
  EXPECT_NE(ReadBytes(dir.File("s.png")), ReadBytes(dir.File("b.png")));
  const CliResult coupling =
      RunIn(dir, "render '" + LayoutPath("spheres.json") +
                     "' --coupling torque --sphere 0.01 --fail 1:on --size 320x320 --json --out '" +
                     dir.File("k.png") + "'");
  ASSERT_EQ(coupling.exit_code, 0) << coupling.err;
  EXPECT_EQ(nlohmann::json::parse(coupling.out)["stuck_on"], nlohmann::json::parse(R"(["1"])"));
  const nlohmann::json c = run("example-bus-geometric.json", "", "c.png");
  EXPECT_EQ(c["sphere_radius"], 0.2);  // mission.required_torque_Nm
  EXPECT_EQ(PngSize(ReadBytes(dir.File("c.png"))), (std::pair{320, 320}));
  const CliResult bad =
      RunIn(dir, "render '" + LayoutPath("spheres.json") +
                     "' --pure torque --allocator lp --out '" + dir.File("d.png") + "'");
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_FALSE(std::filesystem::exists(dir.File("d.png")));
}

// render --export writes the set it shades: the same bytes as `ams --export` of that set.
TEST(RenderCommand, ExportsTheShadedSet) {
  SKIP_WITHOUT_OSMESA();
  const TempDir dir;
  const std::string config2 = "'" + LayoutPath("ghobadi2020-config2.json") + "'";
  const CliResult r = RunIn(dir, "render " + config2 + " --fail 1,8 --size 64x64 --json --out '" +
                                     dir.File("r.png") + "' --export '" + dir.File("r.obj") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["exported"][0], dir.File("r.obj"));
  ASSERT_EQ(
      RunIn(dir, "ams " + config2 + " --fail 1,8 --export '" + dir.File("a.obj") + "'").exit_code,
      0);
  EXPECT_FALSE(ReadBytes(dir.File("r.obj")).empty());
  EXPECT_EQ(ReadBytes(dir.File("r.obj")), ReadBytes(dir.File("a.obj")));
  const CliResult pure =
      RunIn(dir, "render '" + LayoutPath("spheres.json") + "' --pure force --size 64x64 --out '" +
                     dir.File("p.png") + "' --export '" + dir.File("p.glb") + "'");
  EXPECT_EQ(pure.exit_code, 0) << pure.err;
  EXPECT_EQ(ReadBytes(dir.File("p.glb")).substr(0, 4), "glTF");
  const CliResult coupling =
      RunIn(dir, "render '" + LayoutPath("spheres.json") + "' --coupling torque --out '" +
                     dir.File("c.png") + "' --export '" + dir.File("c.glb") + "'");
  EXPECT_EQ(coupling.exit_code, 3);
  EXPECT_FALSE(fs::exists(dir.File("c.png")));
  EXPECT_FALSE(fs::exists(dir.File("c.glb")));
}

TEST(RenderCommand, BadFlagsExitWithoutOutput) {
  const TempDir dir;
  const std::string layout = LayoutPath("ghobadi2020-config3.json");
  const std::string out = dir.File("x.png");
  struct Case {
    std::string arguments, message;
    int code;
  };
  for (const Case& c : std::vector<Case>{
           {"render '" + layout + "' --size 10x10", "--size: expected WIDTHxHEIGHT", 3},
           {"render '" + layout + "' --size big", "--size: expected WIDTHxHEIGHT", 3},
           {"render '" + layout + "' --view top", "--view: expected a view: iso, x, y, z", 3},
           {"render '" + layout + "' --fail 9", "--fail", 3},
           {"render '" + layout + "' --space wrench", "--space", 2},
           {"render '" + layout + "' --allocator magic", "--allocator", 2},
           {"render '" + layout + "' --space force", "force", 3},  // matrix form: no force space
           {"render-layout '" + layout + "' --view 10,100", "--view", 3}}) {
    SCOPED_TRACE(c.arguments);
    const CliResult r = RunIn(dir, c.arguments + " --out '" + out + "'");
    EXPECT_EQ(r.exit_code, c.code) << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message));
    EXPECT_FALSE(fs::exists(out));
  }
  const CliResult missing =
      RunIn(dir, "render '" + layout + "' --out '" + dir.File("no/x.png") + "'");
#ifdef THRUSTSPACE_HAS_OSMESA
  EXPECT_EQ(missing.exit_code, 3) << missing.err;  // the whole stderr: a sanitizer's report too
  EXPECT_THAT(missing.err, HasSubstr("expected an output path in an existing folder"));
#else
  EXPECT_NE(missing.exit_code, 0);
#endif
}

}  // namespace
}  // namespace thrustspace::testing
