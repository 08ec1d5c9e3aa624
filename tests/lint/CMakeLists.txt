# Conventions checked as tests.
add_test(NAME lint.no_flags_in_libraries
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P "${CMAKE_CURRENT_SOURCE_DIR}/no_flags_in_libraries.cmake")
set_tests_properties(lint.no_flags_in_libraries PROPERTIES LABELS lint)
add_test(NAME lint.internal_headers_stay_in_their_module
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P "${CMAKE_CURRENT_SOURCE_DIR}/internal_headers.cmake")
find_program(THRUSTSPACE_CLANG_FORMAT NAMES clang-format-14 clang-format)
add_test(NAME lint.clang_format
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          "-DCLANG_FORMAT=${THRUSTSPACE_CLANG_FORMAT}" -P "${CMAKE_CURRENT_SOURCE_DIR}/clang_format.cmake")
set_tests_properties(lint.internal_headers_stay_in_their_module lint.clang_format PROPERTIES LABELS lint)
