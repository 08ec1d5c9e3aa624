#include "render/scene3d.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "geom/attainable_set.h"
#include "geom/layout_json.h"
#include "render/figures.h"
#include "render/image.h"
#include "tests/test_support.h"

namespace thrustspace::render {
namespace {

using ::testing::HasSubstr;
using thrustspace::testing::LayoutPath;
using thrustspace::testing::ReadBytes;
namespace fs = std::filesystem;

// Golden images: at most this mean channel difference and this share of clearly different pixels
// (antialiasing and font hinting may move a few edge pixels between Mesa versions).
constexpr double kGoldenMeanAbs = 1.5;         // [0, 255]
constexpr double kGoldenFractionOver = 0.004;  // of pixels

// Compares with tests/data/golden/NAME; on failure saves the actual image next to the test binary.
// THRUSTSPACE_UPDATE_GOLDEN=1 rewrites the golden instead.
void ExpectGolden(const std::string& png, const std::string& name) {
  const std::string golden = std::string(THRUSTSPACE_GOLDEN_DIR) + "/" + name;
  if (std::getenv("THRUSTSPACE_UPDATE_GOLDEN")) {
    std::ofstream(golden, std::ios::binary) << png;
    GTEST_SKIP() << "golden image rewritten: " << golden;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden;
  const ImageDifference d =
      image_difference(image_from_png(png), image_from_png(ReadBytes(golden)));
  const bool ok =
      d.same_size && d.mean_abs <= kGoldenMeanAbs && d.fraction_over <= kGoldenFractionOver;
  if (!ok) {
    const std::string actual = (fs::current_path() / ("actual-" + name)).string();
    std::ofstream(actual, std::ios::binary) << png;
    ADD_FAILURE() << name << ": mean |diff| " << d.mean_abs << ", pixels over threshold "
                  << d.fraction_over << " (max " << d.max_abs << "); actual image saved as "
                  << actual;
  }
}

#define REQUIRE_RENDERER(renderer)                                \
  const std::unique_ptr<Renderer3d> renderer = make_renderer3d(); \
  if (!renderer) GTEST_SKIP() << renderer3d_unavailable_reason()

Scene3d Config2FailedScene() {
  const geom::Layout layout = geom::load_layout(LayoutPath("ghobadi2020-config2.json"));
  geom::AttainableSetOptions options;
  options.failed = {0, 7};
  options.sphere_radius = 0.1;
  static const geom::AttainableSet failed = geom::attainable_set(layout, options);
  options.failed.clear();
  static const geom::AttainableSet nominal = geom::attainable_set(layout, options);
  AmsFigure figure;
  figure.title = "config 2 minus {1,8}";
  figure.ams = &failed;
  figure.nominal = &nominal;
  figure.sphere_radius = 0.1;
  return ams_scene(figure);
}

TEST(Scene3d, Views) {
  EXPECT_EQ(view_named("iso").azimuth_deg, 35.0);
  EXPECT_EQ(view_named("z").elevation_deg, 90.0);
  EXPECT_EQ(view_named("-y").azimuth_deg, -90.0);
  const View3d v = view_named("120,-30");
  EXPECT_EQ(v.azimuth_deg, 120.0);
  EXPECT_EQ(v.elevation_deg, -30.0);
  for (const char* bad : {"top", "1,2,3", "10,95", "10,", ""}) {
    EXPECT_THAT([&] { view_named(bad); },
                ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("iso, x, y, z")))
        << bad;
  }
}

TEST(Scene3d, SphereAndArrowMeshes) {
  for (int level : {0, 1, 3, 5}) {
    const Mesh3d s = unit_sphere(level);
    const long faces = 20L << (2 * level);
    EXPECT_EQ(s.triangles.rows(), faces);
    EXPECT_EQ(s.vertices.rows(), faces / 2 + 2);  // Euler: V = F/2 + 2
    EXPECT_NEAR((s.vertices.rowwise().norm().array() - 1.0).abs().maxCoeff(), 0.0, 1e-15);
  }
  const Mesh3d a = arrow(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 2), 0.05, Colour{});
  EXPECT_NEAR(a.vertices.col(2).maxCoeff(), 2.0, 1e-15);
  EXPECT_THROW(arrow(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.05, Colour{}),
               std::invalid_argument);
}

TEST(Scene3d, AmsSceneColoursTheSphereByCoverage) {
  const Scene3d scene = Config2FailedScene();
  // The sphere (first mesh) is half inside: the origin lies on a facet of the failed set.
  const Mesh3d& sphere = scene.meshes.front();
  int inside = 0;
  for (const Colour& c : sphere.vertex_colours) inside += c.g == kSphereInsideColour.g;
  const double share = static_cast<double>(inside) / sphere.vertex_colours.size();
  EXPECT_GT(share, 0.4);
  EXPECT_LT(share, 0.6);
  EXPECT_THAT(scene.legend.front().text, HasSubstr("NOT covered"));
}

// A 3-D figure's long title stays inside the canvas at small sizes (it ran past both edges of
// ams-worst-double-failure.png, worse at 600x600): no dark pixel in the outer columns of the
// title band, and the title drawn.
TEST(Scene3d, LongTitlesStayInsideTheCanvas) {
  REQUIRE_RENDERER(renderer);
  Scene3d scene = Config2FailedScene();
  scene.title =
      "The worst double failure {1,8} of ghobadi2020-config2 (smallest inscribed radius): its "
      "set shaded, the nominal one as a wireframe, volume 1.234, inscribed radius 0 N·m";
  for (const auto& [w, h] : {std::pair{600, 600}, std::pair{400, 300}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    const Image image = image_from_png(renderer->png(scene, view_named("iso"), w, h));
    int dark = 0, dark_edge = 0;
    for (int y = 0; y < 44; ++y) {
      for (int x = 0; x < image.width; ++x) {
        const uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)];
        if (p[0] > 120 || p[1] > 120 || p[2] > 120) continue;
        ++dark;
        dark_edge += x < 4 || x >= image.width - 4;
      }
    }
    EXPECT_GT(dark, 100);
    EXPECT_EQ(dark_edge, 0);
  }
}

TEST(Scene3d, AmsFigureMatchesGoldenAndIsDeterministic) {
  REQUIRE_RENDERER(renderer);
  const Scene3d scene = Config2FailedScene();
  const std::string a = renderer->png(scene, view_named("iso"), 320, 320);
  EXPECT_EQ(a, renderer->png(scene, view_named("iso"), 320, 320));  // same bytes
  const Image image = image_from_png(a);
  EXPECT_EQ(image.width, 320);
  EXPECT_EQ(image.height, 320);
  ExpectGolden(a, "ams-config2-fail-1-8.png");
}

TEST(Scene3d, GoldenToleranceSeesARealChange) {
  REQUIRE_RENDERER(renderer);
  const Scene3d scene = Config2FailedScene();
  Scene3d moved = scene;
  moved.meshes.front().vertices *= 1.5;  // a larger sphere
  const ImageDifference d =
      image_difference(image_from_png(renderer->png(scene, View3d{}, 480, 480)),
                       image_from_png(renderer->png(moved, View3d{}, 480, 480)));
  EXPECT_TRUE(d.same_size);
  EXPECT_GT(d.fraction_over, 5 * kGoldenFractionOver);  // well outside the golden tolerance
}

// Configuration 1's 18 thrusters have 6 distinct torque columns (three thrusters each): one arrow
// per column, with the three ids stacked on one label, so every id is printed once and none over
// another (it drew 6 arrows with 18 overprinted labels).
TEST(Scene3d, MatrixLayoutStacksTheIdsOfIdenticalColumns) {
  const geom::Layout layout = geom::load_layout(LayoutPath("ghobadi2020-config1.json"));
  const Scene3d scene = layout_scene(layout, "config 1");
  EXPECT_EQ(scene.labels.size(), 6u);
  std::multiset<std::string> ids;
  for (const Label3d& label : scene.labels) {
    std::stringstream parts(label.text);
    for (std::string id; std::getline(parts, id, ',');) ids.insert(id);
  }
  EXPECT_EQ(ids.size(), 18u);
  for (const geom::Thruster& t : layout.thrusters) EXPECT_EQ(ids.count(t.id), 1u) << t.id;
}

TEST(Scene3d, LayoutFigureMatchesGolden) {
  REQUIRE_RENDERER(renderer);
  const geom::Layout layout = geom::load_layout(LayoutPath("example-bus.json"));
  ExpectGolden(renderer->png(layout_scene(layout, "example bus"), view_named("iso"), 320, 320),
               "layout-example-bus.png");
}

TEST(Scene3d, RendererRefusesBadInput) {
  REQUIRE_RENDERER(renderer);
  EXPECT_THROW(renderer->png(Scene3d{}, View3d{}, 8, 8), std::invalid_argument);
  Scene3d bad;
  Mesh3d mesh = unit_sphere(0);
  mesh.triangles(0, 0) = 99;
  bad.meshes.push_back(mesh);
  EXPECT_THAT([&] { renderer->png(bad, View3d{}, 64, 64); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("out of range")));
  // An empty scene still gives an image (axes around the origin).
  EXPECT_EQ(image_from_png(renderer->png(Scene3d{}, View3d{}, 64, 48)).height, 48);
}

// Issue 19 item 3, 3-D figures at other sizes and views. A big opaque red box with a two-item
// legend (green and blue swatches).
Scene3d RedBoxScene() {
  Scene3d scene;
  scene.title = "a red box";
  Mesh3d box;
  box.vertices.resize(8, 3);
  for (int k = 0; k < 8; ++k)
    box.vertices.row(k) << (k & 1 ? 1 : -1), (k & 2 ? 1 : -1), (k & 4 ? 1 : -1);
  box.triangles.resize(12, 3);
  box.triangles << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2,
      2, 4, 6, 1, 3, 5, 3, 7, 5;
  box.colour = {1.0, 0.0, 0.0, 1.0};
  scene.meshes.push_back(box);
  scene.legend.push_back({"the box, with a long legend entry naming it", {0.0, 1.0, 0.0, 1.0}});
  scene.legend.push_back({"a second entry", {0.0, 0.0, 1.0, 1.0}});
  scene.axes.names = {"Mx", "My", "Mz"};
  return scene;
}

bool Reddish(const uint8_t* p) { return p[0] > 120 && p[1] < 60 && p[2] < 60; }
bool Greenish(const uint8_t* p) { return p[1] > 150 && p[0] < 90 && p[2] < 90; }

// The legend never covers the data: every pixel of the (red) scene lies below the legend's
// swatches, at every size and view. It drew the legend over the frame's top left corner.
TEST(Scene3d, LegendNeverCoversTheScene) {
  REQUIRE_RENDERER(renderer);
  for (const auto& [w, h] :
       {std::pair{600, 400}, std::pair{320, 320}, std::pair{1024, 1024}, std::pair{400, 600}}) {
    for (const char* view : {"iso", "x", "-z", "30,60"}) {
      SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " " + view);
      const Image image = image_from_png(renderer->png(RedBoxScene(), view_named(view), w, h));
      int legend_bottom = -1, scene_top = image.height;
      for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
          const uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)];
          if (Greenish(p)) legend_bottom = std::max(legend_bottom, y);
          if (Reddish(p)) scene_top = std::min(scene_top, y);
        }
      }
      ASSERT_GE(legend_bottom, 0) << "no legend swatch drawn";
      ASSERT_LT(scene_top, image.height) << "no scene drawn";
      EXPECT_GT(scene_top, legend_bottom + 6);
    }
  }
}

// Every text stays whole inside the canvas: the outermost rows and columns are background (a tick
// label or an axis name cut at the edge leaves dark pixels there; "x [m]" did at 600 x 400).
TEST(Scene3d, TextStaysInsideTheCanvas) {
  REQUIRE_RENDERER(renderer);
  Scene3d scene = RedBoxScene();
  scene.axes.unit = "a rather long unit";
  for (const auto& [w, h] : {std::pair{600, 400}, std::pair{240, 240}, std::pair{400, 700}}) {
    for (const char* view : {"iso", "x", "y", "z", "-z", "-x", "10,80"}) {
      SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " " + view);
      const Image image = image_from_png(renderer->png(scene, view_named(view), w, h));
      int dark = 0;
      for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
          if (x > 1 && x < image.width - 2 && y > 1 && y < image.height - 2) continue;
          const uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)];
          if (p[0] < 200 || p[1] < 200 || p[2] < 200) ++dark;
        }
      }
      EXPECT_EQ(dark, 0);
    }
  }
}

// An axis seen end on is not drawn: its ticks and name would pile up on one point (the "-0.05",
// "0.00", "0.05" of render-layout spheres.json --view -z printed over each other). Renaming the x
// axis changes nothing looking along x, and changes the iso view (the check can fail).
TEST(Scene3d, EndOnAxisDrawsNoPiledLabels) {
  REQUIRE_RENDERER(renderer);
  const Scene3d scene = RedBoxScene();
  Scene3d renamed = scene;
  renamed.axes.names[0] = "XXXXXXXXXXXX";
  for (const char* view : {"x", "-x"}) {
    SCOPED_TRACE(view);
    EXPECT_EQ(renderer->png(scene, view_named(view), 600, 400),
              renderer->png(renamed, view_named(view), 600, 400));
  }
  renamed = scene;
  renamed.axes.names[2] = "ZZZZZZZZZZZZ";
  EXPECT_EQ(renderer->png(scene, view_named("-z"), 600, 400),
            renderer->png(renamed, view_named("-z"), 600, 400));
  EXPECT_NE(renderer->png(scene, view_named("iso"), 600, 400),
            renderer->png(renamed, view_named("iso"), 600, 400));
}

}  // namespace
}  // namespace thrustspace::render
