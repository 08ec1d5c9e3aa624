add_executable(alloc_tests
  allocator_test.cpp
  attainable_test.cpp
  box_qp_test.cpp
)
thrustspace_module(alloc_tests)
target_link_libraries(alloc_tests PRIVATE
  thrustspace::alloc thrustspace_test_support CGAL::CGAL GTest::gmock GTest::gtest_main)
gtest_discover_tests(alloc_tests DISCOVERY_TIMEOUT 60)

add_executable(sim_tests
  sim/attitude_test.cpp
  sim/dp_policy_test.cpp
  sim/modulator_test.cpp
  sim/pd_control_test.cpp
  sim/propulsion_mass_test.cpp
  sim/relative_orbit_test.cpp
  sim/scenario_test.cpp
  sim/simulation_test.cpp
  sim/six_dof_test.cpp
)
thrustspace_module(sim_tests)
target_link_libraries(sim_tests PRIVATE
  thrustspace::sim thrustspace_test_support GTest::gmock GTest::gtest_main)
target_compile_definitions(sim_tests PRIVATE
  THRUSTSPACE_TEST_POLICY_CACHE="${CMAKE_BINARY_DIR}/policy-cache"
  THRUSTSPACE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/alloc/sim/scenarios")
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60)
