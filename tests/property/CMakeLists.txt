# Cross-checks of independent methods over many seeded random layouts.
add_executable(property_tests cross_check_test.cpp robust_soundness_test.cpp)
thrustspace_module(property_tests)
target_include_directories(property_tests PRIVATE "${GLPK_INCLUDE_DIR}")
target_link_libraries(property_tests PRIVATE thrustspace::geom thrustspace_test_support
  "${GLPK_LIBRARY}" GTest::gtest_main)
gtest_discover_tests(property_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1500 COST 300)
