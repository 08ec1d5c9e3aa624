find_package(benchmark 1.7 REQUIRED)
add_executable(ams_bench ams_bench.cpp)
thrustspace_module(ams_bench)
target_link_libraries(ams_bench PRIVATE thrustspace::geom thrustspace_test_support benchmark::benchmark)
add_executable(audit_bench audit_bench.cpp)
thrustspace_module(audit_bench)
target_link_libraries(audit_bench PRIVATE thrustspace::geom thrustspace_test_support
  benchmark::benchmark)
add_executable(reliability_bench reliability_bench.cpp)
thrustspace_module(reliability_bench)
target_link_libraries(reliability_bench PRIVATE thrustspace::reliability thrustspace_test_support benchmark::benchmark)
add_executable(alloc_bench alloc_bench.cpp)
thrustspace_module(alloc_bench)
target_link_libraries(alloc_bench PRIVATE thrustspace::alloc thrustspace_test_support
  benchmark::benchmark)
add_executable(sim_bench sim_bench.cpp)
thrustspace_module(sim_bench)
target_link_libraries(sim_bench PRIVATE thrustspace::sim thrustspace_test_support
  benchmark::benchmark)
add_executable(render_bench render_bench.cpp)
thrustspace_module(render_bench)
target_link_libraries(render_bench PRIVATE thrustspace::render thrustspace_test_support
  benchmark::benchmark)
thrustspace_needs_plugins(render_bench)
add_executable(report_bench report_bench.cpp)
thrustspace_module(report_bench)
target_link_libraries(report_bench PRIVATE thrustspace_test_support benchmark::benchmark)
target_compile_definitions(report_bench PRIVATE THRUSTSPACE_CLI="$<TARGET_FILE:thrustspace>")
add_dependencies(report_bench thrustspace)
add_executable(six_dof_bench six_dof_bench.cpp)
thrustspace_module(six_dof_bench)
target_link_libraries(six_dof_bench PRIVATE thrustspace::sim thrustspace_test_support
  benchmark::benchmark)

# The audit --mpi speed-up script, once on a small layout (no timing asserted; BENCHMARKS.md).
if(THRUSTSPACE_HAS_MPI)
  add_test(NAME bench.mpi_audit_smoke
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/mpi_audit_bench.sh" "$<TARGET_FILE:thrustspace>" 12)
endif()

# The start-up benchmark script, once as a smoke so that it cannot rot (no timing asserted).
add_test(NAME bench.startup_smoke
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/startup_bench.sh" "$<TARGET_FILE:thrustspace>" 1)

# Every benchmark binary runs once in the Release suite as a smoke test, on its cheapest case, so
# that none can rot unnoticed (no timing asserted; BENCHMARKS.md has the real runs). The report and
# the 6-DOF policies take tens of seconds per iteration: those two only list their cases.
foreach(smoke IN ITEMS "ams_bench:BM_ExactAttainableSet/8$" "audit_bench:BM_AuditFullConfig1$"
                       "reliability_bench:BM_CutSetReliability/24$" "alloc_bench:BM_Allocate/pinv$"
                       "sim_bench:BM_Simulate400s/lp_config3" "render_bench:BM_AmsFigure/512$")
  string(REPLACE ":" ";" parts "${smoke}")
  list(GET parts 0 bench)
  list(GET parts 1 filter)
  add_test(NAME bench.${bench}_smoke
    COMMAND ${bench} "--benchmark_filter=${filter}" --benchmark_min_time=0.01)
endforeach()
foreach(bench IN ITEMS report_bench six_dof_bench)
  add_test(NAME bench.${bench}_smoke COMMAND ${bench} --benchmark_list_tests=true)
endforeach()
add_executable(robust_bench robust_bench.cpp)
thrustspace_module(robust_bench)
target_link_libraries(robust_bench PRIVATE thrustspace::geom thrustspace_test_support
  benchmark::benchmark)
