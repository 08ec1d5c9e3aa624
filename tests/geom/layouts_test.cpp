// The reference layouts: every file in layouts/ loads, and every one is listed for the CLI run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "geom/effectiveness.h"
#include "geom/layout_json.h"
#include "geom/redundancy.h"
#include "tests/test_support.h"

namespace thrustspace::geom {
namespace {

TEST(ReferenceLayouts, EveryFileInTheFolderIsListedForTheCliRun) {
  std::vector<std::string> on_disk;
  for (const auto& entry : std::filesystem::directory_iterator(THRUSTSPACE_LAYOUTS_DIR)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name != "README.md") on_disk.push_back(name);
  }
  std::sort(on_disk.begin(), on_disk.end());
  std::vector<std::string> listed = thrustspace::testing::ListedLayouts();
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(on_disk, listed)
      << "add new layouts to THRUSTSPACE_LAYOUT_FILES in tests/CMakeLists.txt";
}

TEST(ReferenceLayouts, EveryListedFileLoadsWithADescription) {
  for (const std::string& name : thrustspace::testing::ListedLayouts()) {
    SCOPED_TRACE(name);
    const Layout layout = load_layout(thrustspace::testing::LayoutPath(name));
    EXPECT_GT(layout.size(), 0);
    EXPECT_TRUE(layout.warnings.empty());
    if (name.ends_with(".json")) {
      EXPECT_FALSE(layout.description.empty());
    }
  }
}

TEST(ReferenceLayouts, PaperConfigurationsCarryThePaperValues) {
  struct Expect {
    const char* file;
    int thrusters;
    double max_thrust_N;
  };
  for (const Expect& e :
       {Expect{"ghobadi2020-config1.json", 18, 0.7}, Expect{"ghobadi2020-config2.json", 8, 0.5},
        Expect{"ghobadi2020-config3.json", 8, 2.8}}) {
    SCOPED_TRACE(e.file);
    const Layout layout = load_layout(thrustspace::testing::LayoutPath(e.file));
    ASSERT_EQ(layout.size(), e.thrusters);
    for (const Thruster& t : layout.thrusters) {
      EXPECT_EQ(t.max_thrust_N, e.max_thrust_N);
      EXPECT_EQ(t.min_thrust_N, 0.0);
      EXPECT_EQ(*t.isp_s, 72.0);
      EXPECT_EQ(*t.failure_rate_per_s, 1e-4);
    }
    EXPECT_EQ(*layout.mission.duration_s, 400.0);
    EXPECT_EQ(*layout.mission.required_torque_Nm, 0.1);
    EXPECT_EQ(*layout.mission.target_reliability, 0.995);
    EXPECT_EQ(*layout.mission.redundancy_level, 2);
    EXPECT_EQ(*layout.spacecraft.mass_kg, 150.0);
    EXPECT_EQ(*layout.spacecraft.inertia_kgm2,
              Eigen::Vector3d(9, 13, 13).asDiagonal().toDenseMatrix());
  }
}

// The worked examples of layouts/README.md are real layouts: every complete ```json block loads and
// says what the text claims of it.
TEST(ReferenceLayouts, TheFormatDocumentationsWorkedExamplesLoad) {
  std::ifstream file(std::string(THRUSTSPACE_LAYOUTS_DIR) + "/README.md");
  std::stringstream text;
  text << file.rdbuf();
  const std::string doc = text.str();
  std::map<std::string, Layout> examples;
  for (std::size_t at = doc.find("```json\n"); at != std::string::npos;
       at = doc.find("```json\n", at + 1)) {
    const std::size_t begin = at + 8;
    const std::string block = doc.substr(begin, doc.find("```", begin) - begin);
    if (block.find("\"format\"") == std::string::npos) continue;  // a fragment
    if (block.find("\"import\"") != std::string::npos) {
      // The sidecar is the shipped file: compare the block's keys with it.
      const Layout shipped = load_layout(thrustspace::testing::LayoutPath("example-bus.json"));
      const Layout shown = layout_from_json_text(
          std::regex_replace(block, std::regex("example-bus.gltf"),
                             std::string(THRUSTSPACE_LAYOUTS_DIR) + "/example-bus.gltf"),
          "README.md", {});
      EXPECT_EQ(effectiveness_matrix(shown, Space::kWrench),
                effectiveness_matrix(shipped, Space::kWrench));
      EXPECT_EQ(*shown.spacecraft.inertia_kgm2, *shipped.spacecraft.inertia_kgm2);
      examples[shown.name] = shown;
      continue;
    }
    const Layout layout = layout_from_json_text(block, "README.md", {});
    examples[layout.name] = layout;
  }
  ASSERT_EQ(examples.size(), 3u);
  const Layout& four = examples.at("four-columns");
  EXPECT_EQ(four.ids(), (std::vector<std::string>{"A", "B", "C", "D"}));
  EXPECT_FALSE(four.has_force_directions());
  EXPECT_EQ(redundancy(four, Space::kTorque).level, 0);
  const Layout& six = examples.at("six-tangential");
  EXPECT_EQ(six.ids(), (std::vector<std::string>{"1", "2", "3", "4", "5", "6"}));
  EXPECT_TRUE(six.has_force_directions());
  EXPECT_EQ(six.thrusters[5].max_thrust_N, 2.0);
  EXPECT_EQ(six.thrusters[0].max_thrust_N, 1.0);
  EXPECT_EQ(examples.at("example-bus").size(), 8);
}

}  // namespace
}  // namespace thrustspace::geom
