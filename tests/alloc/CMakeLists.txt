add_executable(alloc_tests
  allocator_test.cpp
  attainable_test.cpp
  box_qp_test.cpp
  pure_set_test.cpp
)
thrustspace_module(alloc_tests)
thrustspace_pch(alloc_tests test)
target_link_libraries(alloc_tests PRIVATE
  thrustspace::alloc thrustspace_test_support CGAL::CGAL GTest::gmock GTest::gtest_main)
# pure_set_test checks geom's slices against GLPK directly (an independent LP per direction).
target_include_directories(alloc_tests PRIVATE "${GLPK_INCLUDE_DIR}")
target_link_libraries(alloc_tests PRIVATE "${GLPK_LIBRARY}")
gtest_discover_tests(alloc_tests DISCOVERY_TIMEOUT 60)

# The simulation's parts and scenario files (also under the sanitizers), and its long runs: DP
# policies and whole closed-loop flights (Release suite only, label "long").
function(thrustspace_sim_tests target)
  add_executable(${target} ${ARGN})
  thrustspace_module(${target})
  thrustspace_pch(${target} test)
  target_link_libraries(${target} PRIVATE
    thrustspace::sim thrustspace_test_support GTest::gmock GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    THRUSTSPACE_TEST_POLICY_CACHE="${CMAKE_BINARY_DIR}/policy-cache"
    THRUSTSPACE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/alloc/sim/scenarios"
    THRUSTSPACE_SCENARIO_SEEDS_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz/scenario-seeds")
endfunction()
thrustspace_sim_tests(sim_tests
  sim/attitude_test.cpp
  sim/lyapunov_test.cpp
  sim/modulator_test.cpp
  sim/pd_control_test.cpp
  sim/propulsion_mass_test.cpp
  sim/relative_orbit_test.cpp
  sim/scenario_test.cpp
)
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60)
if(NOT THRUSTSPACE_SANITIZE)
  thrustspace_sim_tests(sim_long_tests
    sim/dp_policy_test.cpp
    sim/failure_sweep_test.cpp
    sim/simulation_test.cpp
    sim/six_dof_test.cpp
  )
  # COST: ctest starts the most expensive tests first (a fresh build has no timing history), so
  # that two cores are not left with one long test at the end.
  gtest_discover_tests(sim_long_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long COST 200)
endif()
