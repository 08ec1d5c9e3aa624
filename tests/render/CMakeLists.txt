add_executable(render_tests
  plot_test.cpp
  scene3d_test.cpp
)
thrustspace_module(render_tests)
thrustspace_pch(render_tests test)
target_link_libraries(render_tests PRIVATE
  thrustspace::render thrustspace_test_support GTest::gmock GTest::gtest_main)
target_compile_definitions(render_tests PRIVATE
  THRUSTSPACE_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/data/golden")
thrustspace_needs_plugins(render_tests)
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60)
