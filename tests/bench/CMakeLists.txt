find_package(benchmark 1.7 REQUIRED)
add_executable(ams_bench ams_bench.cpp)
thrustspace_module(ams_bench)
target_link_libraries(ams_bench PRIVATE thrustspace::geom benchmark::benchmark)
