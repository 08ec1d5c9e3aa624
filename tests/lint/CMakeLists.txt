# Conventions checked as tests.
add_test(NAME lint.no_flags_in_libraries
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P "${CMAKE_CURRENT_SOURCE_DIR}/no_flags_in_libraries.cmake")
set_tests_properties(lint.no_flags_in_libraries PROPERTIES LABELS lint)
