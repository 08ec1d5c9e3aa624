add_executable(geom_tests
  algebraic_feasibility_test.cpp
  attainable_set_test.cpp
  audit_test.cpp
  covering_test.cpp
  effectiveness_test.cpp
  event_audit_test.cpp
  fast_attainable_set_test.cpp
  json_reader_test.cpp
  layout_json_test.cpp
  layout_test.cpp
  layouts_test.cpp
  mesh_file_test.cpp
  redundancy_test.cpp
  robust_test.cpp
  scene_test.cpp
  formats_test.cpp
  halfspace_volume_test.cpp
)
thrustspace_module(geom_tests)
thrustspace_pch(geom_tests test)
target_link_libraries(geom_tests PRIVATE
  thrustspace::geom thrustspace_test_support assimp::assimp nlohmann_json::nlohmann_json
  GTest::gmock GTest::gtest_main gmp mpfr)
gtest_discover_tests(geom_tests DISCOVERY_TIMEOUT 60)
