add_executable(alloc_tests
  allocator_test.cpp
  attainable_test.cpp
  box_qp_test.cpp
)
thrustspace_module(alloc_tests)
target_link_libraries(alloc_tests PRIVATE
  thrustspace::alloc thrustspace_test_support CGAL::CGAL GTest::gmock GTest::gtest_main)
gtest_discover_tests(alloc_tests DISCOVERY_TIMEOUT 60)
