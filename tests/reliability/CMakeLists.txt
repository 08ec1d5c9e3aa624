add_executable(reliability_tests
  layout_optimizer_test.cpp
  event_reliability_test.cpp
  layout_reliability_test.cpp
  mission_sizing_test.cpp
)
thrustspace_module(reliability_tests)
thrustspace_pch(reliability_tests test)
target_link_libraries(reliability_tests PRIVATE
  thrustspace::reliability thrustspace_test_support GTest::gmock GTest::gtest_main)
gtest_discover_tests(reliability_tests DISCOVERY_TIMEOUT 60)
