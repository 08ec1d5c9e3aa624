add_library(thrustspace_fuzz_targets STATIC fuzz_targets.cpp)
thrustspace_module(thrustspace_fuzz_targets)
target_link_libraries(thrustspace_fuzz_targets PUBLIC thrustspace::geom thrustspace::sim)
thrustspace_needs_plugins(thrustspace_fuzz_targets)

# Replays tests/fuzz/regressions/ and the seed layouts in every test run.
add_executable(fuzz_regression_tests fuzz_regression_test.cpp)
thrustspace_module(fuzz_regression_tests)
target_link_libraries(fuzz_regression_tests PRIVATE thrustspace_fuzz_targets thrustspace_test_support
  GTest::gtest_main)
target_compile_definitions(fuzz_regression_tests PRIVATE
  THRUSTSPACE_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  THRUSTSPACE_FORMAT_SEEDS_DIR="${PROJECT_SOURCE_DIR}/tests/data/formats"
  THRUSTSPACE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/alloc/sim/scenarios")
gtest_discover_tests(fuzz_regression_tests DISCOVERY_TIMEOUT 60)

if(THRUSTSPACE_FUZZ)
  foreach(target IN ITEMS layout_json_fuzzer scene_fuzzer scenario_fuzzer fail_expression_fuzzer
                          formats_fuzzer)
    add_executable(${target} ${target}.cpp)
    thrustspace_module(${target})
    target_link_libraries(${target} PRIVATE thrustspace_fuzz_targets)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
