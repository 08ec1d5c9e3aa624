// The reference layouts: every file in layouts/ loads, and every one is listed for the CLI run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "geom/layout_json.h"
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
  std::vector<std::string> listed = testing::ListedLayouts();
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(on_disk, listed) << "add new layouts to THRUSTSPACE_LAYOUT_FILES in tests/CMakeLists.txt";
}

TEST(ReferenceLayouts, EveryListedFileLoadsWithADescription) {
  for (const std::string& name : testing::ListedLayouts()) {
    SCOPED_TRACE(name);
    const Layout layout = load_layout(testing::LayoutPath(name));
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
  for (const Expect& e : {Expect{"ghobadi2020-config1.json", 18, 0.7},
                          Expect{"ghobadi2020-config2.json", 8, 0.5},
                          Expect{"ghobadi2020-config3.json", 8, 2.8}}) {
    SCOPED_TRACE(e.file);
    const Layout layout = load_layout(testing::LayoutPath(e.file));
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

}  // namespace
}  // namespace thrustspace::geom
