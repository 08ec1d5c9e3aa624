find_package(benchmark 1.7 REQUIRED)
add_executable(ams_bench ams_bench.cpp)
thrustspace_module(ams_bench)
target_link_libraries(ams_bench PRIVATE thrustspace::geom benchmark::benchmark)
add_executable(audit_bench audit_bench.cpp)
thrustspace_module(audit_bench)
target_link_libraries(audit_bench PRIVATE thrustspace::geom thrustspace_test_support
  benchmark::benchmark)
